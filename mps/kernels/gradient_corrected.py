"""Corrected pressure gradient: seed eq 13 with a corrective matrix (first-order consistent MPS gradient;
the corrective-matrix idea of Randles & Libersky 1996 / Bonet & Lok 1999 in SPH, used in MPS by Khayyer &
Gotoh 2011 and Duan et al.).

Why (benchmarks/mps_standing_wave_study.py): the plain eq-13 operator D/n0 sum_j (...) r_ij w / r^2 is exact for a
linear field only on the full square lattice.  In a standing wave the lattice shears by about k xi ~ 0.1, and the
hydrostatic gradient rho g seen through the sheared neighbourhood gives a horizontal force proportional to the
displacement: a spurious lattice stiffness (the period comes out 8 % short) that also damps the wave; at the free
surface rows the truncated neighbourhood under-estimates the gradient.  The corrective matrix removes both.

The kernel has the signature of ``mps.kernels.gradient.gradient_standard`` (plus an optional stabiliser weight),
so the model can select it like the other gradient models.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .density import weight
from .kinds import DUMMY, FLUID

DEGENERATE = 1.0e-6  # det M <= DEGENERATE * tr(M)^2: the neighbourhood does not span the plane


@nb.njit(cache=True, parallel=True)
def gradient_corrected(x, z, p, p_hat, kind, ptr, nbr, re, dim_over_n0, stab=1.0):
    """Corrected gradient, fluid i, non-dummy j with 0 < |r_ij| < r_e:

        [grad p]_i = (1/n0) C_i sum_j (p_j - p_i + s (p_i - p_hat_i)) r_ij / |r_ij|^2 w(|r_ij|),
        C_i = M_i^-1,  M_i = (1/n0) sum_j w(|r_ij|) r_ij r_ij^T / |r_ij|^2,

    with s = ``stab`` (s = 1: p_j - p_hat_i as in seed eq 13; s = 0: no Koshizuka stabiliser) and n0 = D /
    ``dim_over_n0``.  On the full square lattice M_i = I/D, so C_i = D I and this is eq 13 exactly; on any
    neighbourhood that spans the plane the s = 0 part is exact for linear fields.  A degenerate neighbourhood
    (det M_i <= 1e-6 tr(M_i)^2: a lone pair, a particle with no neighbour) keeps C_i = D I (eq 13)."""
    n = x.shape[0]
    gx = np.zeros(n)
    gz = np.zeros(n)
    dim = 2.0
    n0 = dim / dim_over_n0
    for i in nb.prange(n):
        if kind[i] != FLUID:
            continue
        sx = 0.0
        sz = 0.0
        mxx = 0.0
        mxz = 0.0
        mzz = 0.0
        base = p[i] - stab * (p[i] - p_hat[i])  # p_j - base = p_j - p_i + s (p_i - p_hat_i)
        for k in range(ptr[i], ptr[i + 1]):
            j = nbr[k]
            if kind[j] == DUMMY:
                continue
            dx = x[j] - x[i]
            dz = z[j] - z[i]
            r2 = dx * dx + dz * dz
            wij = weight(np.sqrt(r2), re)
            if wij > 0.0:
                a = wij / r2
                f = (p[j] - base) * a
                sx += f * dx
                sz += f * dz
                mxx += a * dx * dx
                mxz += a * dx * dz
                mzz += a * dz * dz
        mxx /= n0
        mxz /= n0
        mzz /= n0
        det = mxx * mzz - mxz * mxz
        tr = mxx + mzz
        if det > DEGENERATE * tr * tr:
            cxx = mzz / det
            cxz = -mxz / det
            czz = mxx / det
        else:
            cxx = dim
            cxz = 0.0
            czz = dim
        gx[i] = (cxx * sx + cxz * sz) / n0
        gz[i] = (cxz * sx + czz * sz) / n0
    return gx, gz
