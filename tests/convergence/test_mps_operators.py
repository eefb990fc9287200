"""Convergence of the MPS operators (seed eqs 13, 15-18) on particle lattices of shrinking spacing.

What the operators honestly achieve (measured with this file, ``pytest -s`` prints the tables):

* perfect square lattice, interior particles: the number density equals ``lattice_constants`` n0 to
  round-off; the gradient (eq 13, with p_hat_i = p_i) and the Laplacian (eq 17, lambda of eq 18) of linear and
  quadratic fields are *exact* (the lattice's symmetry cancels the odd moments, and D/n0, 2D/(n0 lambda) are
  exactly the normalisations of the even ones), so there is no rate to measure; for a smooth field
  (sin 2x cos 3z) both converge at second order (measured 1.99-2.00), asserted >= 1.8;
* jittered lattice with a *fixed* relative jitter (every particle moved by up to 0.1 d0): MPS operators are
  not consistent on irregular particles (e.g. Duan et al. 2019; the moment sum (D/n0) sum e_ij e_ij w is no
  longer the identity).  The gradient error stays at ~4 % of |grad p| whatever the spacing (measured rate
  0.02-0.3, so it does not converge), the Laplacian error *grows* like 1/d0 (measured rate -1.0 to -1.2).
  These rates are asserted as what they are (a characterisation: a consistent correction, e.g. a corrective
  matrix, would make this test fail and should then replace the claim), with error levels bounded;
* jitter shrinking faster than the spacing (amplitude 0.1 d0 * (d0/d0_coarsest)): the gradient converges at
  first order (the inconsistency is proportional to the relative jitter), asserted >= 0.8; the Laplacian does
  not converge (rate ~0), asserted as such.
"""

from __future__ import annotations

import numpy as np
import pytest

from mps.kernels import density as kd
from mps.kernels import gradient as kg
from mps.kernels import neighbours as kn
from mps.kernels import viscosity as kv
from mps.kernels.kinds import FLUID

SIZES = (20, 40, 80)  # particles per side of the unit box
RE = 3.1  # r_e / d0 of the model's defaults (numerics.re_density, re_laplacian)


def _lattice(n, jitter, seed=0):
    d0 = 1.0 / n
    g = (np.arange(n) + 0.5) * d0
    x, z = np.meshgrid(g, g, indexing="ij")
    x, z = x.ravel().copy(), z.ravel().copy()
    if jitter:
        rng = np.random.default_rng(seed)
        x += jitter * d0 * rng.uniform(-1.0, 1.0, x.size)
        z += jitter * d0 * rng.uniform(-1.0, 1.0, z.size)
    return x, z, d0


def _neighbours(x, z, re):
    """The interaction list (iptr, inbr, iw) of radius re, from a neighbour list of radius 1.0001 re."""
    r = 1.0001 * re
    x0, z0 = x.min() - r, z.min() - r
    ncx = int(np.ceil((x.max() + r - x0) / r))
    ncz = int(np.ceil((z.max() + r - z0) / r))
    cell = kn.cell_index(x, z, x0, z0, r, ncx, ncz)
    order, start = kn.counting_sort(cell, ncx * ncz)
    # 128 slots (overflow is handled); iptr: the interaction list's rows, counted in the same pass
    ptr, nbr, _, iptr = kn.build_list(x, z, cell, order, start, ncx, ncz, r, 128, len(x), re)
    return kn.interaction_fill(x, z, ptr, nbr, re, iptr)


FIELDS = {
    # name: (f, df/dx, df/dz, laplacian)
    "linear": (lambda x, z: 2.0 * x - 3.0 * z, lambda x, z: 2.0 + 0 * x, lambda x, z: -3.0 + 0 * x,
               lambda x, z: 0 * x),
    "quadratic": (lambda x, z: x * x + 2.0 * z * z, lambda x, z: 2.0 * x, lambda x, z: 4.0 * z,
                  lambda x, z: 6.0 + 0 * x),
    "smooth": (lambda x, z: np.sin(2 * x) * np.cos(3 * z), lambda x, z: 2 * np.cos(2 * x) * np.cos(3 * z),
               lambda x, z: -3 * np.sin(2 * x) * np.sin(3 * z), lambda x, z: -13 * np.sin(2 * x) * np.cos(3 * z)),
}


def _errors(n, jitter, field, re_over_d0=RE):
    """Relative RMS errors (gradient, Laplacian) over the interior particles (further than r_e + jitter from
    the box edges: the middle 0.4 x 0.4 of the unit box).  A zero exact Laplacian is scored absolutely."""
    x, z, d0 = _lattice(n, jitter)
    re = re_over_d0 * d0
    il = _neighbours(x, z, re)
    n0, lam = kd.lattice_constants(re_over_d0, 2)
    kind = np.full(x.size, FLUID, np.int64)
    f, fx, fz, lap = FIELDS[field]
    p = f(x, z)
    gx, gz = kg.gradient_standard(x, z, p, p.copy(), kind, *il, 2.0 / n0)
    lu, _ = kv.laplacian_vector(p, np.zeros_like(p), kind, *il, 4.0 / (n0 * lam * d0**2))
    inner = (x > 0.3) & (x < 0.7) & (z > 0.3) & (z < 0.7)
    ex, ez, el = fx(x, z)[inner], fz(x, z)[inner], lap(x, z)[inner]
    eg = np.sqrt(np.mean((gx[inner] - ex) ** 2 + (gz[inner] - ez) ** 2) / np.mean(ex**2 + ez**2))
    scale = np.sqrt(np.mean(el**2))
    elap = np.sqrt(np.mean((lu[inner] - el) ** 2)) / (scale if scale > 0 else 1.0)
    return eg, elap


def _rates(errs):
    e = np.asarray(errs)
    return np.log2(e[:-1] / e[1:])  # spacing halves each time


@pytest.mark.parametrize("re_over_d0", [2.1, 3.1, 4.0])
def test_number_density_of_perfect_lattice_is_n0(re_over_d0):
    for n in SIZES:
        x, z, d0 = _lattice(n, 0.0)
        iptr, _, iw = _neighbours(x, z, re_over_d0 * d0)
        nd = kd.number_density(iptr, iw)
        n0, _ = kd.lattice_constants(re_over_d0, 2)
        inner = (x > 0.3) & (x < 0.7) & (z > 0.3) & (z < 0.7)
        assert inner.sum() > 10
        np.testing.assert_allclose(nd[inner], n0, rtol=1e-12, atol=0)
        # and the edge particles really see fewer neighbours (the test is not vacuous)
        assert nd[0] < 0.5 * n0


@pytest.mark.parametrize("field", ["linear", "quadratic"])
def test_operators_exact_for_polynomials_on_perfect_lattice(field):
    for n in SIZES:
        eg, el = _errors(n, 0.0, field)
        # round-off only; the Laplacian divides by lambda d0^2, so its round-off grows like 1/d0^2
        assert eg < 1e-13, (n, eg)
        assert el < 1e-15 * n**2 * 100, (n, el)


def test_smooth_field_second_order_on_perfect_lattice():
    res = [_errors(n, 0.0, "smooth") for n in SIZES]
    eg, el = zip(*res)
    rg, rl = _rates(eg), _rates(el)
    print(f"\nperfect lattice, smooth field: grad err {np.array(eg)} rates {rg}; lap err {np.array(el)} rates {rl}")
    assert np.all(rg >= 1.8) and np.all(rl >= 1.8)
    assert eg[-1] < 1e-3 and el[-1] < 1e-3


@pytest.mark.parametrize("field", ["linear", "quadratic", "smooth"])
def test_fixed_jitter_operators_inconsistent(field):
    """Jitter 0.1 d0 at every spacing: gradient error level ~4 %, not converging; Laplacian diverging ~1/d0."""
    res = [_errors(n, 0.1, field) for n in SIZES]
    eg, el = zip(*res)
    rg, rl = _rates(eg), _rates(el)
    print(f"\njitter 0.1 d0, {field}: grad err {np.array(eg)} rates {rg}; lap err {np.array(el)} rates {rl}")
    # gradient: bounded error (measured 0.043-0.053), no convergence (measured rates -0.05 ... 0.29)
    assert max(eg) < 0.07
    assert np.all(np.abs(rg) < 0.5)
    # Laplacian: error grows like 1/d0 (measured rates -1.01 ... -1.19)
    assert np.all((rl < -0.8) & (rl > -1.4))


def test_shrinking_jitter_gradient_first_order():
    """Jitter amplitude 0.1 d0 (d0 / d0_coarsest): gradient converges at first order, Laplacian does not."""
    for field in ("linear", "quadratic", "smooth"):
        res = [_errors(n, 0.1 * SIZES[0] / n, field) for n in SIZES]
        eg, el = zip(*res)
        rg, rl = _rates(eg), _rates(el)
        print(f"\njitter 0.1 d0 (d0/d0_coarsest), {field}: grad err {np.array(eg)} rates {rg}; "
              f"lap err {np.array(el)} rates {rl}")
        assert np.all(rg >= 0.8), (field, rg)
        assert np.all(np.abs(rl) < 0.4), (field, rl)
