"""The smoothed-aggregation set-up kernels (mps/kernels/amg_galerkin.py) against their scipy / pyamg twins, and
the hierarchy they build (mps/linsolve.hierarchy) against pyamg's."""

from __future__ import annotations

import numpy as np
import pyamg
import pytest
import scipy.sparse as sp
from pyamg.aggregation.aggregate import standard_aggregation
from pyamg.aggregation.tentative import fit_candidates
from pyamg.strength import symmetric_strength_of_connection

from mps.kernels import amg
from mps.kernels import amg_galerkin as ga
from mps.linsolve import _u, hierarchy, unsigned


def _csr(A):
    A = sp.csr_matrix(A)
    A.sort_indices()
    A.indptr, A.indices = A.indptr.astype(np.int32), A.indices.astype(np.int32)
    amg.diagonal_first(A.indptr, A.indices, A.data)
    return A


def _mps_like(n_side=24, seed=3):
    """An MPS-Laplacian-like SPD matrix: jittered lattice, weights r_e/r - 1 within r_e = 3.1 spacings, top row
    Dirichlet (a single diagonal entry, as the PPE's free-surface rows, eq 19, with their columns dropped)."""
    rng = np.random.default_rng(seed)
    g = np.stack(np.meshgrid(np.arange(n_side), np.arange(n_side)), -1).reshape(-1, 2).astype(float)
    g += 0.15 * rng.standard_normal(g.shape)
    d = np.linalg.norm(g[:, None] - g[None], axis=-1)
    W = np.where((d > 0) & (d < 3.1), 3.1 / np.maximum(d, 1e-12) - 1, 0.0)
    free = g[:, 1] > n_side - 1.5
    W[free] = 0
    W[:, free] = 0
    L = np.diag(W.sum(1) + 0.5 * (g[:, 1] < 0.5)) - W  # a little Robin-like weight at the bottom keeps it SPD
    L[free, free] = 10.0
    return _csr(L)


MATRICES = {"poisson": lambda: _csr(pyamg.gallery.poisson((30, 40), format="csr")), "mps": _mps_like}


def _agg_of(A, theta):
    cp, ci = ga.strength(*unsigned(A), theta)
    C = sp.csr_matrix((np.ones(ci.shape[0]), ci, cp), shape=A.shape)
    return C, standard_aggregation(C)[0].tocsr()


@pytest.mark.parametrize("name", sorted(MATRICES))
@pytest.mark.parametrize("theta", [0.0, 0.05, 0.25])
def test_strength_gives_pyamgs_aggregates(name, theta):
    A = MATRICES[name]()
    C, agg = _agg_of(A, theta)
    ref = standard_aggregation(symmetric_strength_of_connection(A, theta=theta))[0].tocsr()
    assert agg.shape == ref.shape and np.array_equal(agg.indptr, ref.indptr) and np.array_equal(agg.indices,
                                                                                                ref.indices)
    assert np.all(C.indices[C.indptr[:-1]] == np.arange(A.shape[0]))  # diagonal first


@pytest.mark.parametrize("name", sorted(MATRICES))
def test_tentative_prolongator_transpose_and_products_equal_scipy(name):
    A = MATRICES[name]()
    n = A.shape[0]
    _, aggop = _agg_of(A, 0.05)
    nc = aggop.shape[1]
    agg = np.full(n, -1, np.int64)
    agg[np.repeat(np.arange(n), np.diff(aggop.indptr))] = aggop.indices
    B = np.random.default_rng(4).uniform(0.5, 2.0, n)  # a non-constant candidate exercises the scaling
    t, Bc = ga.tentative(agg, B, nc)
    T_ref, Bc_ref = fit_candidates(aggop, B[:, None])
    T_ref = sp.csr_matrix(T_ref)
    assert np.allclose(Bc, Bc_ref.ravel(), rtol=1e-14)
    T = sp.csr_matrix((t[agg >= 0], (np.arange(n)[agg >= 0], agg[agg >= 0])), shape=(n, nc))
    assert abs(T - T_ref).max() < 1e-14
    w = 0.9
    P = ga.prolongator(*unsigned(A), agg, t, w, nc)
    Ps = sp.csr_matrix((P[2], P[1], P[0]), shape=(n, nc))
    P_ref = T - w * sp.diags(1.0 / A.diagonal()) @ A @ T
    assert abs(Ps - P_ref).max() < 1e-13
    for i in np.flatnonzero(agg >= 0)[:50]:  # the row's own aggregate first
        assert P[1][P[0][i]] == agg[i]
    R = ga.transpose(*_u(P), nc)
    Rs = sp.csr_matrix((R[2], R[1], R[0]), shape=(nc, n))
    assert abs(Rs - Ps.T).max() == 0
    assert all(np.all(np.diff(R[1][R[0][c]:R[0][c + 1]]) > 0) for c in range(nc))
    AP = ga.spgemm(*unsigned(A), *_u(P), nc)
    APs = sp.csr_matrix((AP[2], AP[1], AP[0]), shape=(n, nc))
    assert abs(APs - A @ Ps).max() < 1e-12 * abs(A @ Ps).max()
    assert np.all(np.diff(AP[0]) == np.diff((A @ Ps).tocsr().indptr))  # no duplicate columns in a row
    Ac = ga.spgemm(*_u(R), *_u(AP), nc)
    Acs = sp.csr_matrix((Ac[2], Ac[1], Ac[0]), shape=(nc, nc))
    ref = (Ps.T @ A @ Ps).toarray()
    assert np.abs(Acs.toarray() - ref).max() < 1e-12 * np.abs(ref).max()


def test_lanczos_bounds_the_largest_eigenvalue_from_below_and_converges():
    A = _mps_like(16)
    d = A.diagonal()
    lam = np.linalg.eigvalsh((A.toarray() / np.sqrt(d)[:, None]) / np.sqrt(d)[None, :]).max()
    est = [ga.lanczos_max(*unsigned(A), k) for k in (5, 12, 40)]
    assert est[0] <= est[1] + 1e-12 and est[1] <= est[2] + 1e-12 and est[2] <= lam * (1 + 1e-12)
    assert est[1] > 0.97 * lam and est[2] > 0.999 * lam


@pytest.mark.parametrize("name", sorted(MATRICES))
def test_hierarchy_preconditions_as_well_as_pyamgs(name):
    """Same levels as pyamg's smoothed_aggregation_solver (B = 1, Jacobi smoothing, no candidate improvement) and
    CG iterations within one of it (the spectral-radius estimates differ a little)."""
    A = MATRICES[name]()
    fl = hierarchy(*unsigned(A), 0.05)
    ml = pyamg.smoothed_aggregation_solver(A.copy(), symmetry="symmetric", max_coarse=500 if A.shape[0] > 500 else 10,
                                           improve_candidates=None, strength=("symmetric", {"theta": 0.05}))
    ref = amg.flatten([(lv.A, getattr(lv, "P", None), getattr(lv, "R", None)) for lv in ml.levels])
    assert np.array_equal(fl[0][:, amg.N], ref[0][:, amg.N])
    b = np.random.default_rng(2).standard_normal(A.shape[0])
    its = []
    for f in (fl, ref):
        x = np.zeros_like(b)
        it, res = amg.pcg_amg(*unsigned(A), b, x, 1e-9, 200, *f)
        assert res <= 1e-9
        its.append(it)
    assert abs(its[0] - its[1]) <= 1, its
