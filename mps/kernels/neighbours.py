"""Background-cell neighbour search (seed §2.3.5): O(N) by a grid of cells of the list radius.

Particles are counting-sorted by cell (cell-major order, so that neighbours are close in memory), then a CSR
list of every pair closer than ``r_list`` is built in two passes (count, fill).  The list radius carries a
skin beyond the largest r_e so that one list serves the whole step while particles move less than half the
skin (the Courant limit of seed eq 12 with alpha_dt <= 0.25 guarantees it; the model checks it).
"""

from __future__ import annotations

import numba as nb
import numpy as np


@nb.njit(cache=True)
def cell_index(x, z, x0, z0, h, ncx, ncz):
    """c_i = floor((x_i - x0)/h) + ncx * floor((z_i - z0)/h), clipped to the grid."""
    n = x.shape[0]
    cell = np.empty(n, np.int64)
    for i in range(n):
        ix = int((x[i] - x0) / h)
        iz = int((z[i] - z0) / h)
        ix = min(max(ix, 0), ncx - 1)
        iz = min(max(iz, 0), ncz - 1)
        cell[i] = ix + ncx * iz
    return cell


@nb.njit(cache=True)
def counting_sort(cell, ncell):
    """Stable counting sort by cell: returns (order, cell_start) with particles of cell c at
    order[cell_start[c]:cell_start[c+1]]."""
    n = cell.shape[0]
    count = np.zeros(ncell + 1, np.int64)
    for i in range(n):
        count[cell[i] + 1] += 1
    for c in range(ncell):
        count[c + 1] += count[c]
    start = count.astype(np.uint32)  # unsigned: see build_list
    order = np.empty(n, np.uint32)
    fill = count[:-1].copy()
    for i in range(n):
        c = cell[i]
        order[fill[c]] = i
        fill[c] += 1
    return order, start


@nb.njit(cache=True, parallel=True)
def build_list(x, z, cell, order, cell_start, ncx, ncz, r_list):
    """CSR neighbour list: j in nbr[ptr[i]:ptr[i+1]] iff j != i and |r_j - r_i| < r_list.

    ``order``/``cell_start`` come from :func:`counting_sort` of ``cell``; the particle arrays themselves are
    re-sorted by cell only now and then (memory locality), so the list is valid for any order.

    ``ptr`` and ``nbr`` are uint32: numba adds a negative-index wrap-around test to every access through a
    signed index and skips it for unsigned ones, which made the pair loops of every kernel ~2x slower (measured
    on a sparse matrix-vector product of the d0 = 0.01 m dam break: 0.69 ms signed, 0.33 ms unsigned).
    """
    n = x.shape[0]
    r2 = r_list * r_list
    cnt = np.zeros(n + 1, np.int64)
    for i in nb.prange(n):
        c = cell[i]
        cx = c % ncx
        cz = c // ncx
        k = 0
        for dz in range(-1, 2):
            jz = cz + dz
            if jz < 0 or jz >= ncz:
                continue
            for dx in range(-1, 2):
                jx = cx + dx
                if jx < 0 or jx >= ncx:
                    continue
                cc = jx + ncx * jz
                for q in range(cell_start[cc], cell_start[cc + 1]):
                    j = order[q]
                    if j == i:
                        continue
                    ddx = x[j] - x[i]
                    ddz = z[j] - z[i]
                    if ddx * ddx + ddz * ddz < r2:
                        k += 1
        cnt[i + 1] = k
    tot = np.cumsum(cnt)
    if tot[n] >= 2**32:
        raise ValueError("neighbour list too long for uint32 indices")
    ptr = tot.astype(np.uint32)
    nbr = np.empty(tot[n], np.uint32)
    for i in nb.prange(n):
        c = cell[i]
        cx = c % ncx
        cz = c // ncx
        k = ptr[i]
        for dz in range(-1, 2):
            jz = cz + dz
            if jz < 0 or jz >= ncz:
                continue
            for dx in range(-1, 2):
                jx = cx + dx
                if jx < 0 or jx >= ncx:
                    continue
                cc = jx + ncx * jz
                for q in range(cell_start[cc], cell_start[cc + 1]):
                    j = order[q]
                    if j == i:
                        continue
                    ddx = x[j] - x[i]
                    ddz = z[j] - z[i]
                    if ddx * ddx + ddz * ddz < r2:
                        nbr[k] = j
                        k += 1
    return ptr, nbr
