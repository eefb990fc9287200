"""The column gauge (mps/probes.ColumnGauge, ``method: column``): its B-spline is a partition of unity, it reads
the water column's volume exactly on a lattice, and it refuses a strip that is dry at t = 0."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from mps.kernels.kinds import FLUID, WALL
from mps.model import MPSModel
from mps.options import NearField
from mps.probes import ColumnGauge, Gauge, bspline3, build_probes

D0 = 0.01


def test_bspline_partition_of_unity():
    s = np.random.default_rng(3).uniform(-3, 3, 200)
    total = sum(bspline3(s + k) for k in range(-5, 6))
    assert np.allclose(total, 1.0, atol=1e-14)
    assert bspline3(np.array([2.0, -2.0, 2.5]))[...].max() == 0.0 and bspline3(np.array([0.0]))[0] == pytest.approx(2 / 3)


def _lattice(top_of_column):
    """Fluid lattice over x in [0, 0.4) whose column i reaches top_of_column(x_i) (rows of D0 from z = 0)."""
    xs, zs = [], []
    for x in np.arange(0.5 * D0, 0.4, D0):
        for z in np.arange(0.5 * D0, top_of_column(x), D0):
            xs.append(x)
            zs.append(z)
    xs, zs = np.array(xs), np.array(zs)
    kind = np.full(xs.size, FLUID)
    # a wall row under the fluid: not counted
    xw = np.arange(0.5 * D0, 0.4, D0)
    P = SimpleNamespace(x=np.r_[xs, xw], z=np.r_[zs, np.full(xw.size, -0.5 * D0)],
                        kind=np.r_[kind, np.full(xw.size, WALL)])
    P.n = P.x.size
    n = np.full(P.x.size, 1.0)
    return SimpleNamespace(particles=P, d0=D0, n_now=n, n0=1.0, step_count=0,
                           opt=SimpleNamespace(domain=SimpleNamespace(z_min_m=-0.05)))


@pytest.mark.parametrize("x", [0.2, 0.2037, 0.1951])
def test_column_reads_volume_of_lattice_exactly(x):
    opt = NearField.model_validate({
        "duration_s": 1.0, "particle_spacing_m": D0,
        "domain": {"x_min_m": 0.0, "x_max_m": 0.4, "z_min_m": -0.05, "z_max_m": 0.3},
        "fluid_regions": [{"box_m": [0.0, 0.4, 0.0, 0.1]}],
        "probes": [{"kind": "gauge", "name": "g", "x_m": x, "still_water_level_m": 0.1, "method": "column"}]})
    still = _lattice(lambda _: 0.1 - 1e-9)
    g = ColumnGauge(opt.probes[0], still, 0)
    assert g.eta0 == pytest.approx(0.0, abs=1e-12)  # top row at 0.095 + d0/2 = SWL
    assert g.sample(still) == pytest.approx(0.0, abs=1e-12)
    # three more rows over a plateau reaching 3 d0 beyond the spline's support: +3 d0 exactly
    hump = _lattice(lambda xx: 0.13 - 1e-9 if abs(xx - x) < 0.05 else 0.1 - 1e-9)
    assert g.sample(hump) == pytest.approx(3 * D0, rel=1e-12)
    # one column missing under the gauge's nearest lattice column: minus its weight times the column's volume
    xc = (np.floor(x / D0) + 0.5) * D0
    gap = _lattice(lambda xx: -1.0 if abs(xx - xc) < 1e-9 else 0.1 - 1e-9)
    assert g.sample(gap) == pytest.approx(-float(bspline3(np.array([(xc - x) / D0]))[0]) * 0.1, rel=1e-9)
    # the surface gauge does not see the missing column (its neighbours reach the top): the two measure differently
    assert Gauge(opt.probes[0], gap).sample(gap) == pytest.approx(0.0, abs=1e-12)


def _tank(method, x_m=0.15):
    return NearField.model_validate({
        "duration_s": 0.01, "particle_spacing_m": 0.02,
        "domain": {"x_min_m": 0.0, "x_max_m": 0.6, "z_min_m": 0.0, "z_max_m": 0.4},
        "fluid_regions": [{"box_m": [0.0, 0.3, 0.0, 0.2]}],
        "walls": [{"box_m": [-0.1, 0.0, -0.1, 0.4]}, {"box_m": [0.6, 0.7, -0.1, 0.4]},
                  {"box_m": [-0.1, 0.7, -0.1, 0.0]}],
        "probes": [{"kind": "count", "name": "n"},
                   {"kind": "gauge", "name": "eta", "x_m": x_m, "still_water_level_m": 0.2, "method": method}]})


def test_model_builds_column_gauge_and_refuses_dry_strip():
    m = MPSModel(_tank("column"))
    assert isinstance(m.probes[1], ColumnGauge) and m.probes[1].sample(m) == pytest.approx(0.0, abs=1e-12)
    assert isinstance(build_probes(_tank("surface").probes, m)[1], Gauge)
    with pytest.raises(ValueError, match=r"probes\[1\] \(eta\): a column gauge needs water under x = 0.5 m"):
        MPSModel(_tank("column", x_m=0.5))


def test_unknown_method_rejected():
    with pytest.raises(Exception, match="method"):
        _tank("volume")
