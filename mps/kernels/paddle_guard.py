"""Paddle guard: no fluid inside the moving wall of the wavemaker (a safety of the moving-wall boundary of seed
§2.3.3 / §4.1, the companion of kernels/wall_guard.py).

Why: the paddle slides over the bed, its lowest row d0/2 above the bed face like the fluid's, so between the
paddle's bottom row and the bed's top row there is a seam one spacing high in which the solid neighbours of a
wall particle cancel (kernels/wall_guard.wall_normals: zero normal, nothing guarded).  A fluid particle at the
foot of the face can sink into that seam and slide under the retreating paddle, then out behind it, where the
run stops with an escaped particle (measured: cases/goda_vertical_wall.yaml at dt_max 2 / 3.9 / 4 ms lost one
at t = 8.5 / 3.9 / 3.0 s; the corner particle was in the seam by t = 0.4 s).

The paddle is described by its lattice rows r = 0 ... R-1 (centres z_r = z_0 + r d0): per row the current x of
its face column F_r and of its back column B_r and the row's velocity V_r.  A fluid particle i at height z_i
belongs to row r_i = clip(round((z_i - z_0) / d0), 0, R-1) (below the bottom row: the bottom row, which is the
seam) and is left alone above the top row.  If it lies inside the slab, B_r - d0/2 < x_i < F_r (past the face
column's centre line, which the wall guard and the pressure keep fluid in front of), it is put back on the
nearer face of the slab, in front if x_i >= (F_r + B_r) / 2:

    x_i = F_r + d0/2,   u_i = max(u_i, V_r)          (front; behind: x_i = B_r - d0/2, u_i = min(u_i, V_r))

(d0/2 in front of the face column's centres is where the wall face lies, kernels/wall_guard.py).  A particle in
ordinary contact with the paddle (at ~d0 from the face column) is never moved.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .kinds import FLUID


@nb.njit(cache=True)
def paddle_guard(x, vx, z, kind, face, back, v_row, z0, d0):
    """Apply the guard of the module docstring in place; returns the number of fluid particles it moved.
    ``face``, ``back``, ``v_row``: F_r, B_r, V_r per paddle row; ``z0``: the bottom row's centre height."""
    n = x.shape[0]
    rows = face.shape[0]
    moved = 0
    for i in range(n):
        if kind[i] != FLUID:
            continue
        r = int(np.floor((z[i] - z0) / d0 + 0.5))
        if r >= rows:
            continue
        if r < 0:
            r = 0
        if x[i] >= face[r] or x[i] <= back[r] - 0.5 * d0:
            continue
        if x[i] >= 0.5 * (face[r] + back[r]):
            x[i] = face[r] + 0.5 * d0
            if vx[i] < v_row[r]:
                vx[i] = v_row[r]
        else:
            x[i] = back[r] - 0.5 * d0
            if vx[i] > v_row[r]:
                vx[i] = v_row[r]
        moved += 1
    return moved
