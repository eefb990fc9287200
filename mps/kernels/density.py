"""Weight function (seed eq 15) and particle number density (seed eq 16)."""

from __future__ import annotations

import numba as nb
import numpy as np


@nb.njit(cache=True, inline="always")
def weight(r, re):
    """w(r) = r_e/r - 1 for 0 < r <= r_e, else 0   (seed eq 15)."""
    if r >= re or r <= 0.0:
        return 0.0
    return re / r - 1.0


@nb.njit(cache=True, parallel=True)
def number_density(iptr, iw):
    """n_i = sum_{j != i} w(|r_j - r_i|)   (seed eq 16), over the interaction list of radius r_e
    (``neighbours.interaction_list``: every neighbour kind), in list order."""
    n = iptr.shape[0] - 1
    out = np.zeros(n)
    for i in nb.prange(n):
        s = 0.0
        for k in range(iptr[i], iptr[i + 1]):
            s += iw[k]
        out[i] = s
    return out


def lattice_constants(re_over_d0: float, dim: int = 2) -> tuple[float, float]:
    """n0 and lambda (seed eqs 16, 18) of an interior particle of the perfect square lattice, in units of
    d0 = 1: n0 = sum_j w(|r_j|), lambda = sum_j |r_j|^2 w / sum_j w (lambda scales with d0^2)."""
    m = int(np.ceil(re_over_d0)) + 1
    g = np.arange(-m, m + 1, dtype=np.float64)
    if dim == 2:
        xx, zz = np.meshgrid(g, g, indexing="ij")
        r = np.sqrt(xx**2 + zz**2).ravel()
    else:
        a, b, c = np.meshgrid(g, g, g, indexing="ij")
        r = np.sqrt(a**2 + b**2 + c**2).ravel()
    r = r[(r > 0) & (r < re_over_d0)]
    w = re_over_d0 / r - 1.0
    return float(w.sum()), float((r**2 * w).sum() / w.sum())
