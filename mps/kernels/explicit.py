"""Explicit stage (seed eqs 3-4): u* = u + dt (nu lap u + g), r* = r + dt u*, and the particle collision
model of Koshizuka & Oka (1996)."""

from __future__ import annotations

import numba as nb
import numpy as np

from .kinds import DUMMY, FLUID


@nb.njit(cache=True)
def max_speed(vx, vz, kind):
    """max |u_i| over the fluid particles, for the Courant condition (seed eq 12): sqrt(max(u^2 + w^2)), the
    same value as numpy's; 0 without fluid, NaN if a fluid velocity is NaN."""
    m = 0.0
    for i in range(vx.shape[0]):
        if kind[i] != FLUID:
            continue
        s = vx[i] * vx[i] + vz[i] * vz[i]
        if s != s:
            return np.nan
        if s > m:
            m = s
    return np.sqrt(m)


@nb.njit(cache=True)
def predict(x, z, vx, vz, ax, az, kind, dt, theta_dt):
    """u* = u + a dt, r* = r + theta dt u* for fluid particles (seed eqs 3-4 at theta = 1), in place; ``a`` is the
    sum of the explicit accelerations (viscosity, gravity).  ``theta_dt`` = theta dt places the pressure stage:
    theta = 1 is the seed's (the PPE at the predicted positions), theta = 0 keeps r^k (see gradient.correct)."""
    for i in range(x.shape[0]):
        if kind[i] != FLUID:
            continue
        vx[i] += ax[i] * dt
        vz[i] += az[i] * dt
        x[i] += vx[i] * theta_dt
        z[i] += vz[i] * theta_dt


@nb.njit(cache=True, parallel=True)
def collision(x, z, vx, vz, kind, ptr, nbr, dist, restitution, dt):
    """For fluid i and any non-dummy j closer than ``dist`` and approaching (v_ij . e_ij < 0), remove
    (1 + e) m_j/(m_i + m_j) of the approach velocity (m_j/(m_i+m_j) = 1/2 between fluid particles, 1 against
    a wall), and shift r_i by the velocity change times dt.  Velocity changes are gathered first (rows in
    parallel, each written by its own thread), applied after, so the result does not depend on particle order
    or thread count.  Returns the number of fluid particles it changed: one pass can leave a pair approaching
    (a particle pushed off one partner into another, which it was not approaching before), so the model repeats
    the pass while it changes anything (``model.COLLISION_PASSES``)."""
    n = x.shape[0]
    dvx = np.zeros(n)
    dvz = np.zeros(n)
    d2 = dist * dist
    for i in nb.prange(n):
        if kind[i] != FLUID:
            continue
        for k in range(ptr[i], ptr[i + 1]):
            j = nbr[k]
            if kind[j] == DUMMY:
                continue
            dx = x[j] - x[i]
            dz = z[j] - z[i]
            r2 = dx * dx + dz * dz
            if r2 >= d2 or r2 <= 0.0:
                continue
            r = np.sqrt(r2)
            ex = dx / r
            ez = dz / r
            approach = (vx[i] - vx[j]) * ex + (vz[i] - vz[j]) * ez
            if approach <= 0.0:
                continue
            share = 0.5 if kind[j] == FLUID else 1.0
            f = (1.0 + restitution) * share * approach
            dvx[i] -= f * ex
            dvz[i] -= f * ez
    changed = 0
    for i in range(n):
        if dvx[i] != 0.0 or dvz[i] != 0.0:
            vx[i] += dvx[i]
            vz[i] += dvz[i]
            x[i] += dvx[i] * dt
            z[i] += dvz[i] * dt
            changed += 1
    return changed
