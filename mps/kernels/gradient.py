"""Pressure gradient (seed eq 13) and its momentum-conserving CMPS form; velocity/position correction
(seed eqs 6, 11)."""

from __future__ import annotations

import numba as nb
import numpy as np

from .kinds import DUMMY, FLUID


@nb.njit(cache=True, parallel=True)
def pressure_min(p, kind, iptr, inbr):
    """p_hat_i = min(p_i, p_j : |r_ij| < r_e, j not dummy)   (Koshizuka & Oka 1996 stabilisation), over the
    interaction list of radius r_e (``neighbours.interaction_list``)."""
    n = iptr.shape[0] - 1
    out = p.copy()
    for i in nb.prange(n):
        m = p[i]
        for k in range(iptr[i], iptr[i + 1]):
            j = inbr[k]
            if kind[j] == DUMMY:
                continue
            if p[j] < m:
                m = p[j]
        out[i] = m
    return out


@nb.njit(cache=True, parallel=True)
def gradient_standard(x, z, p, p_hat, kind, iptr, inbr, iw, dim_over_n0):
    """[grad p]_i = (D/n0) sum_j (p_j - p_hat_i) r_ij / |r_ij|^2 w(|r_ij|)  (seed eq 13, with |r_ij|^2 as
    in Koshizuka & Oka 1996), fluid i, non-dummy j of the interaction list of radius r_e
    (``neighbours.interaction_list``: pairs j, weights w)."""
    n = iptr.shape[0] - 1
    gx = np.zeros(n)
    gz = np.zeros(n)
    for i in nb.prange(n):
        if kind[i] != FLUID:
            continue
        sx = 0.0
        sz = 0.0
        for k in range(iptr[i], iptr[i + 1]):
            j = inbr[k]
            if kind[j] == DUMMY:
                continue
            wij = iw[k]
            if wij > 0.0:
                dx = x[j] - x[i]
                dz = z[j] - z[i]
                r2 = dx * dx + dz * dz
                f = (p[j] - p_hat[i]) / r2 * wij
                sx += f * dx
                sz += f * dz
        gx[i] = dim_over_n0 * sx
        gz[i] = dim_over_n0 * sz
    return gx, gz


@nb.njit(cache=True, parallel=True)
def gradient_antisymmetric(x, z, p, p_hat, kind, iptr, inbr, iw, dim_over_n0):
    """Momentum-conserving pair gradient (the idea of CMPS, Khayyer & Gotoh 2008): the pair coefficient is
    symmetric in i, j, so the pair forces on i and j are equal and opposite:

        [grad p]_i = (D/n0) sum_j (p_i + p_j) r_ij / |r_ij|^2 w(|r_ij|)

    over the interaction list of radius r_e (in a full neighbourhood sum_j r_ij w/|r_ij|^2 = 0, so this is
    eq 13 without p_hat).  ``p_hat`` is unused here; the CMPS stabiliser p_hat_i + p_hat_j as we read it
    cancels the gradient of a linear field (p - p_hat is then the same constant at i and j), so it is not
    applied."""
    n = iptr.shape[0] - 1
    gx = np.zeros(n)
    gz = np.zeros(n)
    for i in nb.prange(n):
        if kind[i] != FLUID:
            continue
        sx = 0.0
        sz = 0.0
        for k in range(iptr[i], iptr[i + 1]):
            j = inbr[k]
            if kind[j] == DUMMY:
                continue
            wij = iw[k]
            if wij > 0.0:
                dx = x[j] - x[i]
                dz = z[j] - z[i]
                r2 = dx * dx + dz * dz
                f = (p[i] + p[j]) / r2 * wij
                sx += f * dx
                sz += f * dz
        gx[i] = dim_over_n0 * sx
        gz[i] = dim_over_n0 * sz
    return gx, gz


@nb.njit(cache=True)
def correct(x, z, vx, vz, gx, gz, kind, dt_over_rho, dt, lag_dt):
    """du** = -(dt/rho) grad p (seed eq 6); r_{k+1} = r* + du** dt + lag_dt u* (seed eq 11 at lag_dt = 0);
    fluid only, in place.  lag_dt = (1 - theta) dt completes the move the predictor left out (explicit.predict),
    so that r_{k+1} = r_k + dt u_{k+1} for every theta."""
    for i in range(x.shape[0]):
        if kind[i] != FLUID:
            continue
        dux = -dt_over_rho * gx[i]
        duz = -dt_over_rho * gz[i]
        x[i] += dux * dt + vx[i] * lag_dt
        z[i] += duz * dt + vz[i] * lag_dt
        vx[i] += dux
        vz[i] += duz
