"""Free-surface pressure half a spacing outside the surface particles (``pressure.surface_pressure:
half_spacing``; not in the seed: a variant of its eq 19, selectable, off by default).

The seed's free-surface condition (eq 19) sets p_i = 0 on every particle with n*_i < beta n0: the surface then
runs through the centres of the surface particles.  But a particle stands for a cell of d0^D around its
centre, so the water's surface lies half a spacing outside it (the hydrostatic tank's top row stands d0/2 under
the water line, tests/validation/test_mps_hydrostatic.py), and its pressure is the pressure at depth d0/2:

    p_i = (d0/2) max(0, -n_i . grad p_i)                         (fluid surface particles, n*_i >= s n0)
    p_i = 0                                                     (the other surface particles: wall, spray)

with n_i the outward unit normal, along -sum_{j, r_ij < r_e} (r_j - r_i) (away from the neighbours' centroid), and
grad p_i the pressure gradient of the *last* correction (eqs 11-13; the value is lagged by one step, so the
system stays linear, symmetric and the same matrix as the seed's).  At a still surface that is rho g d0/2; in
free fall (a jet, spray) it is 0; under a wave crest it follows rho (g - a).n.  The max(0, .) keeps it from
pulling (a tension the surface cannot carry); s = ``SPRAY_FRACTION`` (mps/probes.py): spray keeps 0.

The PPE (kernels/ppe.py, symmetric form sum_j a_ij (p_i - p_j) = b_i with a_ij = coef w_ij) takes the surface
values as known: an interior row i gets b_i += coef sum_{j free, j < m} w_ij p_j (the term the seed's p_j = 0
leaves out), a free row b_i = free_diag p_i (its identity row then returns p_i).

Why (mps/README.md "Surface pressure half a spacing out"): with p = 0 at the centres the pressure stage sees the
column d0/2 shorter than it is, and the Laplacian of the rows under the surface, whose neighbourhood the surface
cuts, bends the pressure down there; the wider kernel r_e = 3.5 d0, which scatters long waves half as much
(benchmarks/mps_tank_modes.py), failed the hydrostatic tank by that deficit (p/rho g h 0.972 against the 2 %
target) and passes with this condition (0.981).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .kinds import FLUID


@nb.njit(cache=True, parallel=True)
def surface_values(x, z, kind, free, n_star, iptr, inbr, gpx, gpz, half_d0, n_spray):
    """p_i of the module docstring for the m = free.shape[0] non-dummy particles (stored first): (d0/2)
    max(0, -n_i . (gpx_i, gpz_i)) on fluid surface particles with n*_i >= n_spray, 0 elsewhere.  n_i from the
    interaction list (iptr, inbr) of the density radius; ``half_d0`` = d0/2."""
    m = free.shape[0]
    ps = np.zeros(m)
    for i in nb.prange(m):
        if not free[i] or kind[i] != FLUID or n_star[i] < n_spray:
            continue
        sx = 0.0
        sz = 0.0
        for k in range(iptr[i], iptr[i + 1]):
            j = inbr[k]
            sx += x[i] - x[j]
            sz += z[i] - z[j]
        r = np.sqrt(sx * sx + sz * sz)
        if r > 0.0:
            v = -(sx * gpx[i] + sz * gpz[i]) / r
            if v > 0.0:
                ps[i] = half_d0 * v
    return ps


@nb.njit(cache=True, parallel=True)
def dirichlet_rhs(free, iptr, inbr, iw, coef, free_diag, ps, b):
    """b of the PPE with known surface pressures ps, in place: b_i += coef sum_{j free, j < m} w_ij ps_j on the
    interior rows, b_i = free_diag ps_i on the free rows (m = free.shape[0]; the interaction list of the Laplacian
    radius, as kernels/ppe.assemble takes it)."""
    m = free.shape[0]
    for i in nb.prange(m):
        if free[i]:
            b[i] = free_diag * ps[i]
            continue
        s = 0.0
        for k in range(iptr[i], iptr[i + 1]):
            j = inbr[k]
            if j < m and free[j]:
                s += iw[k] * ps[j]
        b[i] += coef * s
