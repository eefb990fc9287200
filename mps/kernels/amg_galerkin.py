"""Smoothed-aggregation set-up of the PPE's AMG hierarchy in numba (the V-cycle that uses it is kernels/amg.py).

Per level l (A_0 = the step's PPE matrix; Vanek, Mandel & Brezina 1996, as pyamg's ``smoothed_aggregation_solver``
with B = 1, Jacobi prolongation smoothing, no candidate improvement):

    strength      j ~ i  iff  i != j  and  a_ij^2 >= theta^2 |a_ii a_jj|                       (symmetric strength)
    aggregates    agg(i) in {0 .. n_{l+1} - 1} or -1 (no strong neighbour, e.g. a free-surface row of the PPE,
                  eq 19: it stays out of the coarse space and the smoother solves it); pyamg's
                  ``standard_aggregation`` on that pattern
    tentative     T_ic = B_i / |B_agg(c)|  for agg(i) = c,  B_{l+1, c} = |B_agg(c)| = sqrt(sum_{agg(i)=c} B_i^2)
    prolongator   P = (I - (4/3) / rho(D^-1 A) D^-1 A) T           (one damped-Jacobi sweep over T)
                  P_ic = T_ic - w sum_j (a_ij / a_ii) T_jc,  w = (4/3) / rho
    restriction   R = P^T
    coarse        A_{l+1} = R A_l P                                (Galerkin)

rho(D^-1 A) is the largest eigenvalue of D^-1/2 A D^-1/2 (similar to D^-1 A), estimated by Lanczos from a fixed
start vector (:func:`lanczos_max`); for the MPS Laplacian (eq 17, ~25 neighbours per row) it is ~1.27, far
from the Gershgorin bound 2, so it must be estimated.

Why our own set-up (measured 2026-12-22 on PPE systems captured from the 1 m x 2 m dam break at d0 = 0.01 m,
25 416 unknowns, two threads, alternating runs): 137-143 ms per set-up against 224-263 ms for pyamg's
``smoothed_aggregation_solver`` + ``flatten`` (whose spectral-radius estimate alone took ~60 ms per level and
whose sparse products ran through scipy), with the same CG iterations (16.77 against 16.71 per solve over 200
consecutive systems from t = 0.5 s, rebuilt by the excess rule, 19 set-ups each; 7-8 on a set-up's own step).

Tried and dropped the same day: keeping the aggregates and recomputing P, R and A_{l+1} from every step's
matrix.  It holds the iterations at a fresh set-up's level (7.9 instead of 16.8 per solve): a hierarchy goes
stale within *one* step (7-8 iterations on its own system, 15-18 on the next), and it is the smoothed
prolongator that goes stale -- the Galerkin products alone on the old P (17.5), a fresh P over stale coarse
operators (20.0) or stale P rows masked at the new free surface (23) do not help; unsmoothed aggregation with a
fresh Galerkin product every step needs 29.7.  But the recomputation cost 55-63 ms per solve against the 43 ms
of iterations it saved (125-129 against 91-118 ms per solve): the two sparse products over 25 416 rows
(A P: 3.5 M multiply-adds) are the floor.  A Galerkin product about twice as fast would turn it into a win.

Everything here is deterministic and independent of the thread count: rows are computed by one thread each
in a fixed order, over fixed blocks of rows.  Products are Gustavson's row-by-row algorithm; each result row is
counted first, then filled.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .pcg import _dot

BLOCKS = 16  # fixed row blocks of the parallel loops (scratch arrays per block; not the thread count)


@nb.njit(cache=True, parallel=True)
def strength(ap, ai, ad, theta):
    """Pattern (indptr, indices; int32) of the strong off-diagonal connections |a_ij| >= theta sqrt(|a_ii a_jj|),
    with the diagonal first in each row (the entry pyamg keeps too)."""
    n = ap.shape[0] - 1
    th2 = theta * theta
    diag = np.zeros(n)
    for i in nb.prange(n):
        for q in range(ap[i], ap[i + 1]):
            if ai[q] == i:
                diag[i] = abs(ad[q])
    cnt = np.zeros(n + 1, np.int64)
    for i in nb.prange(n):
        c = 1
        for q in range(ap[i], ap[i + 1]):
            j = ai[q]
            if j != i and ad[q] * ad[q] >= th2 * diag[i] * diag[j]:
                c += 1
        cnt[i + 1] = c
    ptr = np.cumsum(cnt).astype(np.int32)
    idx = np.empty(ptr[n], np.int32)
    for i in nb.prange(n):
        k = ptr[i]
        idx[k] = i
        k += 1
        for q in range(ap[i], ap[i + 1]):
            j = ai[q]
            if j != i and ad[q] * ad[q] >= th2 * diag[i] * diag[j]:
                idx[k] = j
                k += 1
    return ptr, idx


@nb.njit(cache=True)
def tentative(agg, B, nc):
    """T_i = B_i / |B_agg(i)| (0 for agg(i) = -1) and the coarse candidate B_c = |B_agg(c)|."""
    n = agg.shape[0]
    Bc = np.zeros(nc)
    for i in range(n):
        if agg[i] >= 0:
            Bc[agg[i]] += B[i] * B[i]
    for c in range(nc):
        Bc[c] = np.sqrt(Bc[c])
    t = np.zeros(n)
    for i in range(n):
        if agg[i] >= 0:
            t[i] = B[i] / Bc[agg[i]]
    return t, Bc


@nb.njit(cache=True)
def _diag(ap, ai, ad, i):
    for q in range(ap[i], ap[i + 1]):
        if ai[q] == i:
            return ad[q]
    return 0.0


@nb.njit(cache=True, parallel=True)
def _scaled_spmv(ap, ai, ad, s, v, out):
    """out = S A S v with S = diag(s), rows in parallel."""
    n = ap.shape[0] - 1
    for i in nb.prange(n):
        acc = 0.0
        for q in range(ap[i], ap[i + 1]):
            j = ai[q]
            acc += ad[q] * s[j] * v[j]
        out[i] = s[i] * acc


@nb.njit(cache=True)
def lanczos_max(ap, ai, ad, iters):
    """Largest eigenvalue of D^-1/2 A D^-1/2 (= rho(D^-1 A) for SPD A): the largest Ritz value after ``iters``
    steps of the three-term Lanczos recurrence from a fixed pseudo-random start (a Weyl sequence, so no
    generator state is touched; without reorthogonalisation, which only duplicates converged Ritz values).
    A lower bound that converges from below: on a 0.01 m dam-break matrix 1.244 / 1.257 / 1.261 / 1.270 /
    1.279 after 8 / 10 / 12 / 20 / 40 steps (pyamg's estimate 1.273)."""
    n = ap.shape[0] - 1
    s = np.empty(n)  # D^-1/2
    for i in range(n):
        s[i] = 1.0 / np.sqrt(_diag(ap, ai, ad, i))
    m = min(iters, n)
    alpha = np.zeros(m)
    beta = np.zeros(m)
    v = np.empty(n)
    for i in range(n):
        v[i] = ((i + 1) * 0.6180339887498949) % 1.0 - 0.5
    nv = np.sqrt(_dot(v, v))
    for i in range(n):
        v[i] /= nv
    v_old = np.zeros(n)
    w = np.empty(n)
    k_used = m
    for k in range(m):
        _scaled_spmv(ap, ai, ad, s, v, w)
        a = _dot(w, v)
        alpha[k] = a
        bo = beta[k - 1] if k > 0 else 0.0
        for i in range(n):
            w[i] -= a * v[i] + bo * v_old[i]
        b = np.sqrt(_dot(w, w))
        beta[k] = b
        if b < 1e-12:
            k_used = k + 1
            break
        for i in range(n):
            v_old[i] = v[i]
            v[i] = w[i] / b
    Tm = np.zeros((k_used, k_used))
    for k in range(k_used):
        Tm[k, k] = alpha[k]
        if k + 1 < k_used:
            Tm[k, k + 1] = beta[k]
            Tm[k + 1, k] = beta[k]
    return np.linalg.eigvalsh(Tm).max()


@nb.njit(cache=True)
def _p_count(lo, hi, ap, ai, agg, mark, cnt):
    """Entries of rows lo..hi-1 of P: the distinct aggregates of the row's own unknown and its neighbours
    (mark[c] = the last row that met aggregate c)."""
    for i in range(lo, hi):
        c_n = 0
        if agg[i] >= 0:
            mark[agg[i]] = i
            c_n = 1
        for q in range(ap[i], ap[i + 1]):
            c = agg[ai[q]]
            if c >= 0 and mark[c] != i:
                mark[c] = i
                c_n += 1
        cnt[i + 1] = c_n


@nb.njit(cache=True)
def _p_fill(lo, hi, ap, ai, ad, agg, t, w, mark, ptr, idx, dat):
    """Rows lo..hi-1 of P written at ptr[i] (mark[c] = where aggregate c sits in the current row; positions
    grow with the row, so mark[c] < ptr[i] means not in this row)."""
    for i in range(lo, hi):
        s0 = np.int64(ptr[i])
        e = s0
        f = w / _diag(ap, ai, ad, i)
        if agg[i] >= 0:
            mark[agg[i]] = e
            idx[e] = agg[i]
            dat[e] = t[i]
            e += 1
        for q in range(ap[i], ap[i + 1]):
            j = ai[q]
            c = agg[j]
            if c < 0:
                continue
            v = f * ad[q] * t[j]
            if mark[c] < s0:
                mark[c] = e
                idx[e] = c
                dat[e] = -v
                e += 1
            else:
                dat[mark[c]] -= v


@nb.njit(cache=True, parallel=True)
def prolongator(ap, ai, ad, agg, t, w, nc):
    """P = T - w D^-1 A T (module docstring), CSR with int32 indices; in each row the row's own aggregate
    first, then the neighbours' aggregates in the order of the row's entries.  Two passes (count, fill) over
    fixed row blocks: exact storage (an over-allocated result had cost more in first-touch page faults than
    the product itself)."""
    n = ap.shape[0] - 1
    cnt = np.zeros(n + 1, np.int64)
    for blk in nb.prange(BLOCKS):
        _p_count(blk * n // BLOCKS, (blk + 1) * n // BLOCKS, ap, ai, agg, np.full(nc, -1, np.int64), cnt)
    ptr = np.cumsum(cnt).astype(np.int32)
    idx = np.empty(ptr[n], np.int32)
    dat = np.empty(ptr[n])
    for blk in nb.prange(BLOCKS):
        _p_fill(blk * n // BLOCKS, (blk + 1) * n // BLOCKS, ap, ai, ad, agg, t, w, np.full(nc, -1, np.int64),
                ptr, idx, dat)
    return ptr, idx, dat


@nb.njit(cache=True)
def _mm_rows(lo, hi, ap, ai, ad, bp, bi, bd, mark, acc, idx, dat, cnt):
    """Rows lo..hi-1 of C = A B written one after the other into (idx, dat) from 0; cnt[i + 1] = row i's length.
    acc: a dense accumulator over B's columns; mark[j] = the last row that met column j (the first meeting
    sets acc[j], later ones add: no clearing)."""
    e = 0
    for i in range(lo, hi):
        s0 = e
        for q in range(ap[i], ap[i + 1]):
            k = ai[q]
            a = ad[q]
            for r in range(bp[k], bp[k + 1]):
                j = bi[r]
                if mark[j] != i:
                    mark[j] = i
                    idx[e] = j
                    e += 1
                    acc[j] = a * bd[r]
                else:
                    acc[j] += a * bd[r]
        for p in range(s0, e):
            dat[p] = acc[idx[p]]
        cnt[i + 1] = e - s0


@nb.njit(cache=True, parallel=True)
def spgemm(ap, ai, ad, bp, bi, bd, ncols):
    """C = A B (CSR, int32 indices; Gustavson: row i of C accumulates a_ik * row k of B in the order of A's and
    B's entries, each column in the order it first appears).  One pass over fixed row blocks, each into its own
    buffer (sized by the bound sum_k nnz(B_k) per row, of which only the used part is touched), then packed.
    (Measured on a 0.01 m dam-break A P, 3.5 M products, one thread: 31.6 ms for a fill that looked positions up
    through the marks, 14.8 with the dense accumulator, plus 11.6 for a separate counting pass, now gone.)"""
    n = ap.shape[0] - 1
    lo = np.empty(BLOCKS + 1, np.int64)
    for blk in range(BLOCKS + 1):
        lo[blk] = blk * n // BLOCKS
    bound = np.zeros(BLOCKS, np.int64)
    for blk in nb.prange(BLOCKS):
        c = 0
        for i in range(lo[blk], lo[blk + 1]):
            ci = 0
            for q in range(ap[i], ap[i + 1]):
                k = ai[q]
                ci += bp[k + 1] - bp[k]
            c += min(ci, ncols)
        bound[blk] = c
    off = np.zeros(BLOCKS + 1, np.int64)
    for blk in range(BLOCKS):
        off[blk + 1] = off[blk] + bound[blk]
    bidx = np.empty(off[BLOCKS], np.int32)
    bdat = np.empty(off[BLOCKS])
    cnt = np.zeros(n + 1, np.int64)
    for blk in nb.prange(BLOCKS):
        _mm_rows(lo[blk], lo[blk + 1], ap, ai, ad, bp, bi, bd, np.full(ncols, -1, np.int64), np.empty(ncols),
                 bidx[off[blk]:off[blk + 1]], bdat[off[blk]:off[blk + 1]], cnt)
    ptr = np.cumsum(cnt).astype(np.int32)
    idx = np.empty(ptr[n], np.int32)
    dat = np.empty(ptr[n])
    for blk in nb.prange(BLOCKS):
        src = off[blk]
        for p in range(ptr[lo[blk]], ptr[lo[blk + 1]]):
            idx[p] = bidx[src]
            dat[p] = bdat[src]
            src += 1
    return ptr, idx, dat


@nb.njit(cache=True)
def transpose(pp, pi, pd, nc):
    """R = P^T in CSR (int32), each row in increasing column order (a counting sort by column)."""
    n = pp.shape[0] - 1
    rp = np.zeros(nc + 1, np.int32)
    for q in range(pp[n]):
        rp[pi[q] + 1] += 1
    for c in range(nc):
        rp[c + 1] += rp[c]
    pos = rp[:nc].copy()
    ri = np.empty(pp[n], np.int32)
    rd = np.empty(pp[n])
    for i in range(n):
        for q in range(pp[i], pp[i + 1]):
            c = pi[q]
            ri[pos[c]] = i
            rd[pos[c]] = pd[q]
            pos[c] += 1
    return rp, ri, rd
