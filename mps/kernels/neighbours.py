"""Background-cell neighbour search (seed §2.3.5): O(N) by a grid of cells of a fraction of the list radius.

Particles are counting-sorted by cell (cell-major order, so that neighbours are close in memory), then a CSR
list of every pair closer than ``r_list`` is built in one distance pass (:func:`build_list`).  The list radius
carries a skin beyond the largest r_e so that one list serves while no particle has moved more than half the
skin since it was built (:func:`max_displacement`; the model checks it before each use and builds a new list
when it no longer holds: every step in a fast dam-break front, every ~7 in the CI nest's waves).  From it,
the interaction list of a radius r_e (the pairs within r_e with their weights, :func:`interaction_list` /
:func:`interaction_fill`) is what the pair kernels at one set of positions loop over.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .density import weight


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


@nb.njit(cache=True, inline="always")
def _scan(i, x, z, cell, order, cell_start, ncx, ncz, r2, out, base, cap, re, reach, density):
    """Neighbours of particle i (the (2 reach + 1)^2 cells around its own, row by row, each row's cells in x
    order): the first ``cap`` go to out[base:], all are counted; returns (count, n_i, interacting) with
    n_i = sum_j w(|r_ij|, re) over them in list order (seed eq 16; 0 unless ``density``) and the number of them
    closer than re."""
    s = 0.0
    ki = 0
    re2 = re * re
    c = cell[i]
    cx = c % ncx
    cz = c // ncx
    k = 0
    xi = x[i]
    zi = z[i]
    x_lo = max(cx - reach, 0)
    x_hi = min(cx + reach, ncx - 1)
    for dz in range(-reach, reach + 1):
        jz = cz + dz
        if jz < 0 or jz >= ncz:
            continue
        # the cells of this row are consecutive in cell order: one run of the sorted particles
        for q in range(cell_start[x_lo + ncx * jz], cell_start[x_hi + 1 + ncx * jz]):
            j = order[q]
            if j == i:
                continue
            ddx = x[j] - xi
            ddz = z[j] - zi
            d2 = ddx * ddx + ddz * ddz
            if d2 < r2:
                if k < cap:
                    out[base + k] = j
                k += 1
                if density:
                    s += weight(np.sqrt(d2), re)
                ki += np.int64(d2 < re2)
    return k, s, ki


@nb.njit(cache=True, parallel=True)
def build_list(x, z, cell, order, cell_start, ncx, ncz, r_list, width, n_rows, re, reach=1, density=True):
    """CSR neighbour list: j in nbr[ptr[i]:ptr[i+1]] iff j != i and |r_j - r_i| < r_list, for the first
    ``n_rows`` particles, and their number density n_i = sum_j w(|r_ij|) for radius ``re`` <= r_list (seed
    eq 16; the same sum in the same order as :func:`mps.kernels.density.number_density` over this list, so
    the same bits, without a second pass over the pairs).  Returns (ptr, nbr, n, iptr): iptr, the row pointers
    of the interaction list of radius ``re`` (pairs closer than re, counted in the same pass), is what
    :func:`interaction_fill` needs to build that list in one more pass.  The other particles get empty rows and
    n_i = 0 (the model passes the non-dummy count: dummy particles are neighbours, but nothing is ever computed
    *for* them, and they are ~40 % of the particles of a tank with three dummy layers).  With ``density`` False
    n is all zeros and the pass skips the square root and division per pair (the model's lists for the kernels
    after the correction, which need no number density).

    The cells (of ``cell``) must be at least r_list / ``reach`` wide: the scan covers ``reach`` cells on each
    side.  The model uses reach 2 (cells of r_list / 2: the 5 x 5 cells cover 81 d0^2 of candidates against
    the 3 x 3 larger cells' 117; 0.01 m dam break, one thread: 7.0 ms against 9.8 ms per list).
    ``order``/``cell_start`` come from :func:`counting_sort` of ``cell``; the particle arrays themselves are
    re-sorted by cell only now and then (memory locality), so the list is valid for any order.

    One distance pass: each particle's neighbours go to a row of ``width`` slots (a bound on the count, e.g.
    1.6x the lattice count), then the rows are packed.  If a row overflows (a strongly compressed spot), a
    second pass fills the packed list directly.  Either way the list is the same, in the same order.

    ``ptr`` and ``nbr`` are uint32: numba adds a negative-index wrap-around test to every access through a
    signed index and skips it for unsigned ones, which made the pair loops of every kernel ~2x slower (measured
    on a sparse matrix-vector product of the d0 = 0.01 m dam break: 0.69 ms signed, 0.33 ms unsigned).
    """
    n = x.shape[0]
    r2 = r_list * r_list
    buf = np.empty(n_rows * width, np.uint32)
    cnt = np.zeros(n + 1, np.int64)
    icnt = np.zeros(n + 1, np.int64)
    dens = np.zeros(n)
    for i in nb.prange(n_rows):
        cnt[i + 1], dens[i], icnt[i + 1] = _scan(i, x, z, cell, order, cell_start, ncx, ncz, r2, buf, i * width,
                                                 width, re, reach, density)
    over = False
    for i in range(n):
        if cnt[i + 1] > width:
            over = True
        cnt[i + 1] += cnt[i]
        icnt[i + 1] += icnt[i]
    if cnt[n] >= 2**32:
        raise ValueError("neighbour list too long for uint32 indices")
    ptr = cnt.astype(np.uint32)
    nbr = np.empty(cnt[n], np.uint32)
    if over:
        for i in nb.prange(n_rows):
            _scan(i, x, z, cell, order, cell_start, ncx, ncz, r2, nbr, cnt[i], cnt[i + 1] - cnt[i], re, reach, False)
    else:
        for i in nb.prange(n_rows):
            b = i * width
            for k in range(cnt[i + 1] - cnt[i]):
                nbr[cnt[i] + k] = buf[b + k]
    return ptr, nbr, dens, icnt.astype(np.uint32)


@nb.njit(cache=True, inline="always")
def _interacting_row(i, x, z, ptr, nbr, re, re2, out_j, out_w, q):
    """Row i's pairs closer than re (re2 = re^2), in list order, with their weights (seed eq 15), written to
    out_j[q:], out_w[q:]; returns the slot after the last one written."""
    xi = x[i]
    zi = z[i]
    for k in range(ptr[i], ptr[i + 1]):
        j = nbr[k]
        dx = x[j] - xi
        dz = z[j] - zi
        r2 = dx * dx + dz * dz
        if r2 < re2:
            out_j[q] = j
            out_w[q] = weight(np.sqrt(r2), re)
            q += 1
    return q


@nb.njit(cache=True)
def interaction_list(x, z, ptr, nbr, re):
    """The pairs of a neighbour list that interact at radius ``re``, with their weights (seed eq 15):

        j in inbr[iptr[i]:iptr[i+1]]  iff  j in nbr[ptr[i]:ptr[i+1]] and |r_j - r_i|^2 < re^2,
        iw[k] = w(|r_ij|) = re/|r_ij| - 1   (0 for a coincident pair),

    in the order of the list it comes from: (iptr, inbr, iw).  The neighbour list carries a skin (about half its
    pairs lie beyond r_e) so that it serves for a while; the pair kernels of the stage at one set of positions
    (viscosity, number density and divergence, PPE matrix, pressure gradient) loop over this sub-list and take
    w from it instead of the square root and division per pair.  The weights are :func:`density.weight`'s
    values bit for bit, and the kernels keep their sums in list order, so their results are the same bits as
    over the full list (measured 2026-12-21 on the 0.02 m dam break at t = 0.09 s, one thread: 130 019 of
    272 582 listed pairs interact; corrected gradient 5.7 -> 2.5 ms, viscosity 3.3 -> 1.2 ms on the sub-list
    before w was stored; the kernels had computed each row's weights into a buffer, vectorised, since
    2026-12-18).  Valid while the particles stay where they were when it was built.  (Filling it inside
    :func:`build_list`'s distance pass was tried, same day: 8.0 ms against 5.0 + 2.7 ms for the list and this
    pass, one thread -- not kept.)

    This allocates its scratch buffers; the model keeps them from step to step and calls
    :func:`interaction_list_into`."""
    m = nbr.shape[0]
    return interaction_list_into(x, z, ptr, nbr, re, np.empty(m, np.uint32), np.empty(m, np.float64))


@nb.njit(cache=True, parallel=True)
def interaction_list_into(x, z, ptr, nbr, re, buf_j, buf_w):
    """:func:`interaction_list` in one distance pass: each row's interacting pairs go to the same slots of the
    scratch buffers ``buf_j``, ``buf_w`` (at least as long as ``nbr``) as the row has in the list, are counted,
    and are then packed.  With buffers kept from step to step this beats counting first and filling second
    (2026-12-21, 9 600 particles of a jittered lattice, 269 188 of 360 886 pairs interacting: 5.5 -> 4.1 ms with
    one thread, 3.0-3.5 -> 2.1-2.9 ms with two, the same arrays); with buffers allocated every step it lost (on the
    0.01 m dam break 16.5 against 7.0 ms with two threads: their fresh pages cost more than a second pass)."""
    n = ptr.shape[0] - 1
    re2 = re * re
    cnt = np.zeros(n + 1, np.int64)
    for i in nb.prange(n):
        q = np.int64(ptr[i])
        cnt[i + 1] = _interacting_row(i, x, z, ptr, nbr, re, re2, buf_j, buf_w, q) - q
    for i in range(n):
        cnt[i + 1] += cnt[i]
    inbr = np.empty(cnt[n], np.uint32)
    iw = np.empty(cnt[n], np.float64)
    for i in nb.prange(n):
        q = np.int64(ptr[i])
        o = cnt[i]
        for k in range(cnt[i + 1] - cnt[i]):
            inbr[o + k] = buf_j[q + k]
            iw[o + k] = buf_w[q + k]
    return cnt.astype(np.uint32), inbr, iw


@nb.njit(cache=True, parallel=True)
def interaction_fill(x, z, ptr, nbr, re, iptr):
    """The interaction list of :func:`interaction_list` given its row pointers ``iptr`` (the counts of pairs
    closer than ``re``, summed: :func:`build_list` returns them for its density radius), filled straight into
    the packed rows: (iptr, inbr, iw)."""
    n = ptr.shape[0] - 1
    re2 = re * re
    inbr = np.empty(iptr[n], np.uint32)
    iw = np.empty(iptr[n], np.float64)
    for i in nb.prange(n):
        _interacting_row(i, x, z, ptr, nbr, re, re2, inbr, iw, np.int64(iptr[i]))
    return iptr, inbr, iw


@nb.njit(cache=True)
def max_displacement(x, z, x_built, z_built):
    """max_i |r_i - r_i(built)|: how far the particles moved since the list was built.  The list of radius
    r_list = r_e + skin still holds every pair closer than r_e while 2 max_i |dr_i| <= skin (a pair closer than
    r_e now was closer than r_e + |dr_i| + |dr_j| then)."""
    m = 0.0
    for i in range(x.shape[0]):
        dx = x[i] - x_built[i]
        dz = z[i] - z_built[i]
        d2 = dx * dx + dz * dz
        if d2 > m:
            m = d2
        elif d2 != d2:  # a NaN position: no list holds
            return np.inf
    return np.sqrt(m)


def list_width(r_list_over_d0: float, dim: int = 2) -> int:
    """Slots per particle for :func:`build_list`: 1.6x the neighbour count of the square lattice."""
    m = int(np.ceil(r_list_over_d0)) + 1
    g = np.arange(-m, m + 1)
    if dim == 2:
        r2 = (g[:, None] ** 2 + g[None, :] ** 2).ravel()
    else:
        r2 = (g[:, None, None] ** 2 + g[None, :, None] ** 2 + g[None, None, :] ** 2).ravel()
    return int(np.ceil(1.6 * np.count_nonzero((r2 > 0) & (r2 < r_list_over_d0**2))))
