"""Viscous term by the MPS Laplacian model (seed eqs 17-18)."""

from __future__ import annotations

import numba as nb
import numpy as np

from .kinds import FLUID


@nb.njit(cache=True, parallel=True)
def laplacian_vector(vx, vz, kind, iptr, inbr, iw, coef):
    """[lap u]_i = (2 D / (n0 lambda)) sum_j (u_j - u_i) w(|r_ij|)   (seed eq 17), for fluid i only, over the
    interaction list of the Laplacian radius (``neighbours.interaction_list``: pairs j, weights w);
    ``coef`` = 2 D/(n0 lambda) of that radius.  Wall and dummy neighbours carry the wall velocity (no-slip).
    Returns (lap vx, lap vz); zero for non-fluid particles."""
    n = iptr.shape[0] - 1
    lu = np.zeros(n)
    lw = np.zeros(n)
    for i in nb.prange(n):
        if kind[i] != FLUID:
            continue
        su = 0.0
        sw = 0.0
        for k in range(iptr[i], iptr[i + 1]):
            j = inbr[k]
            wij = iw[k]
            su += (vx[j] - vx[i]) * wij
            sw += (vz[j] - vz[i]) * wij
        lu[i] = coef * su
        lw[i] = coef * sw
    return lu, lw
