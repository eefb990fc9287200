"""Viscous term by the MPS Laplacian model (seed eqs 17-18)."""

from __future__ import annotations

import numba as nb
import numpy as np

from .density import max_row, n_chunks, row_weights
from .kinds import FLUID


@nb.njit(cache=True, parallel=True)
def laplacian_vector(x, z, vx, vz, kind, ptr, nbr, re, coef):
    """[lap u]_i = (2 D / (n0 lambda)) sum_j (u_j - u_i) w(|r_ij|)   (seed eq 17), for fluid i only;
    ``coef`` = 2 D/(n0 lambda) of the Laplacian radius.  Wall and dummy neighbours carry the wall velocity
    (no-slip).  Returns (lap vx, lap vz); zero for non-fluid particles."""
    n = x.shape[0]
    lu = np.zeros(n)
    lw = np.zeros(n)
    nc = n_chunks(n)
    width = max_row(ptr, n)
    for c in nb.prange(nc):
        w = np.empty(width)
        for i in range(c * n // nc, (c + 1) * n // nc):
            if kind[i] != FLUID:
                continue
            su = 0.0
            sw = 0.0
            row_weights(i, x, z, ptr, nbr, re, w)
            p0 = ptr[i]
            for k in range(ptr[i + 1] - p0):
                j = nbr[p0 + k]
                wij = w[k]
                su += (vx[j] - vx[i]) * wij
                sw += (vz[j] - vz[i]) * wij
            lu[i] = coef * su
            lw[i] = coef * sw
    return lu, lw
