"""Corrected pressure gradient: seed eq 13 with a corrective matrix (first-order consistent MPS gradient;
the corrective-matrix idea of Randles & Libersky 1996 / Bonet & Lok 1999 in SPH, used in MPS by Khayyer &
Gotoh 2011 and Duan et al.).

Why (benchmarks/mps_standing_wave_study.py): the plain eq-13 operator D/n0 sum_j (...) r_ij w / r^2 is exact for a
linear field only on the full square lattice.  In a standing wave the lattice shears by about k xi ~ 0.1, and the
hydrostatic gradient rho g seen through the sheared neighbourhood gives a horizontal force proportional to the
displacement: a spurious lattice stiffness (the period comes out 8 % short) that also damps the wave; at the free
surface rows the truncated neighbourhood under-estimates the gradient.  The corrective matrix removes both.

The kernel has the signature of ``mps.kernels.gradient.gradient_standard`` (plus the stabiliser weight and the
eigenvalue floor), so the model can select it like the other gradient models.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .kinds import DUMMY, FLUID


@nb.njit(cache=True, parallel=True)
def gradient_corrected(x, z, p, p_hat, kind, iptr, inbr, iw, dim_over_n0, stab, eig_floor):
    """Corrected gradient, fluid i, non-dummy j with 0 < |r_ij| < r_e (the interaction list of radius r_e,
    ``neighbours.interaction_list``: pairs j, weights w):

        [grad p]_i = (1/n0) C_i sum_j (p_j - p_i) r_ij / |r_ij|^2 w(|r_ij|)                 (consistent part)
                   + s (D/n0) sum_j (p_i - p_hat_i) r_ij / |r_ij|^2 w(|r_ij|)              (repulsion, eq 13's)
        M_i = (1/n0) sum_j w(|r_ij|) r_ij r_ij^T / |r_ij|^2 = sum_k lambda_k v_k v_k^T,
        C_i = sum_k v_k v_k^T / max(lambda_k, f / D),

    s = ``stab``, f = ``eig_floor`` (0 < f <= 1), n0 = D / ``dim_over_n0``.  With ``p_hat=None`` the kernel
    takes p_hat_i = min(p_i, p_j: |r_ij| < r_e, j not dummy) in its own pair loop (the same value as
    :func:`mps.kernels.gradient.pressure_min`, without that kernel's extra pass over the pairs).  On the full
    square lattice M_i = I/D, so C_i = D I and the consistent part is seed eq 13 with p_j - p_i; the repulsion vanishes there
    by symmetry, so the whole operator is eq 13 for any s.  Where every eigenvalue of M_i is above f/D (the
    interior, the free-surface rows, a sheared or disordered lattice) the consistent part is exact for linear
    fields.

    Why the repulsion sits outside C_i and the floor (measured, mps/README.md "How the defaults were chosen"): with
    p_j - p_hat_i inside C_i (the first version), a particle could settle half a spacing from a wall (in the gap
    of the wall lattice at a paddle-floor corner: the corrected consistent part balances gravity in any
    configuration, and C_i < D I in the compressed corner weakened eq 13's push) and was then dragged through
    the floor by the moving paddle (cases/harbour.yaml, t = 5.6 s); without a floor, a near-degenerate
    neighbourhood (spray, a jet's tip at the wall) amplified the gradient without bound and a particle left
    through the far wall of cases/dam_break.yaml at t = 0.59 s."""
    n = iptr.shape[0] - 1
    gx = np.zeros(n)
    gz = np.zeros(n)
    dim = 2.0
    n0 = dim / dim_over_n0
    fl = eig_floor / dim
    for i in nb.prange(n):
        if kind[i] != FLUID:
            continue
        sx = 0.0
        sz = 0.0
        ux = 0.0
        uz = 0.0
        mxx = 0.0
        mxz = 0.0
        mzz = 0.0
        pm = p[i]
        for k in range(iptr[i], iptr[i + 1]):
            j = inbr[k]
            if kind[j] == DUMMY:
                continue
            if p[j] < pm:
                pm = p[j]
            wij = iw[k]
            if wij > 0.0:
                dx = x[j] - x[i]
                dz = z[j] - z[i]
                r2 = dx * dx + dz * dz
                a = wij / r2
                f = (p[j] - p[i]) * a
                sx += f * dx
                sz += f * dz
                ux += a * dx
                uz += a * dz
                mxx += a * dx * dx
                mxz += a * dx * dz
                mzz += a * dz * dz
        mxx /= n0
        mxz /= n0
        mzz /= n0
        # eigen-decomposition of the symmetric 2x2 M_i, eigenvalues floored at f/D
        hm = 0.5 * (mxx + mzz)
        hd = np.sqrt(0.25 * (mxx - mzz) ** 2 + mxz * mxz)
        l1 = hm + hd
        vx = 1.0
        vz = 0.0
        if hd > 1.0e-12 * hm:
            ax_ = mxz
            az_ = l1 - mxx
            bx_ = l1 - mzz
            bz_ = mxz
            na = ax_ * ax_ + az_ * az_
            nb_ = bx_ * bx_ + bz_ * bz_
            if na >= nb_:
                vn = np.sqrt(na)
                vx = ax_ / vn
                vz = az_ / vn
            else:
                vn = np.sqrt(nb_)
                vx = bx_ / vn
                vz = bz_ / vn
        c1 = 1.0 / max(l1, fl)
        c2 = 1.0 / max(hm - hd, fl)
        cxx = c1 * vx * vx + c2 * vz * vz
        cxz = (c1 - c2) * vx * vz
        czz = c1 * vz * vz + c2 * vx * vx
        if p_hat is not None:
            pm = p_hat[i]
        rep = stab * dim * (p[i] - pm)
        gx[i] = (cxx * sx + cxz * sz + rep * ux) / n0
        gz[i] = (cxz * sx + czz * sz + rep * uz) / n0
    return gx, gz
