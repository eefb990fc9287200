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


@nb.njit(cache=True, inline="always")
def row_weights(i, x, z, ptr, nbr, re, w):
    """w[k] = w(|r_j - r_i|) (eq 15) for the k-th listed neighbour j = nbr[ptr[i] + k] of particle i: the same
    value as :func:`weight` (also for NaN input) but without a branch, so that LLVM vectorises the square
    roots and divisions of a whole row.  The pair kernels take their weights from this buffer and keep their
    own sums in list order (so the same bits as with :func:`weight` in the sum loop): a row's sqrt/div chain
    was the latency of those loops.  Measured 2026-12-18 (0.01 m dam break at t = 0.01 s, best of 40, one /
    two threads, ms): number density 4.8 / 3.1 -> 3.3 / 2.3, density + divergence 8.0 / 5.2 -> 5.7 / 3.8,
    corrected gradient 10.6 / 7.6 -> 8.4 / 6.2, viscosity 4.3 / 3.1 -> 3.3 / 2.4.  Not used where it did not
    pay: the PPE assembly and the shift (they skip dummies or out-of-range pairs before the square root: 4.0
    -> 5.8 and 3.7 -> 5.2 ms with it) and the neighbour-list scan (5.8 -> 6.6 ms)."""
    xi = x[i]
    zi = z[i]
    p0 = ptr[i]
    for k in range(ptr[i + 1] - p0):
        j = nbr[p0 + k]
        dx = x[j] - xi
        dz = z[j] - zi
        r = np.sqrt(dx * dx + dz * dz)
        v = re / r - 1.0
        w[k] = v if ~((r >= re) | (r <= 0.0)) else 0.0


@nb.njit(cache=True)
def max_row(ptr, n):
    """The longest row of a CSR list over its first n rows (the size of a :func:`row_weights` buffer)."""
    m = 0
    for i in range(n):
        m = max(m, np.int64(ptr[i + 1]) - np.int64(ptr[i]))
    return m


@nb.njit(cache=True)
def n_chunks(n):
    """Row blocks of a pair kernel's parallel loop: each block allocates one weight buffer (numba's static
    schedule gives each thread a contiguous run of blocks, like ``prange(n)`` does with the rows)."""
    return max(1, min(n, 256))


@nb.njit(cache=True, parallel=True)
def number_density(x, z, ptr, nbr, re):
    """n_i = sum_{j != i} w(|r_j - r_i|)   (seed eq 16), over every listed neighbour of any kind."""
    n = x.shape[0]
    out = np.zeros(n)
    nc = n_chunks(n)
    width = max_row(ptr, n)
    for c in nb.prange(nc):
        w = np.empty(width)
        for i in range(c * n // nc, (c + 1) * n // nc):
            row_weights(i, x, z, ptr, nbr, re, w)
            s = 0.0
            for k in range(ptr[i + 1] - ptr[i]):
                s += w[k]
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
