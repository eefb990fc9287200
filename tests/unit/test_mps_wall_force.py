"""Wall-force probe (mps/probes.WallForce, options.WallForceProbe): F = d0 sum_j p_j over the wall's first
particle column behind the face, on hand-set pressure fields, and its input checks."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

from mps.kernels.kinds import WALL
from mps.model import MPSModel
from mps.options import NearField

D0 = 0.02
RHO_G = 1000.0 * 9.81


def _tank(*probes):
    return NearField.model_validate({
        "duration_s": 0.01, "particle_spacing_m": D0,
        "domain": {"x_min_m": 0.0, "x_max_m": 0.6, "z_min_m": 0.0, "z_max_m": 0.4},
        "fluid_regions": [{"box_m": [0.0, 0.6, 0.0, 0.2]}],
        "walls": [{"box_m": [-0.1, 0.0, -0.1, 0.4]}, {"box_m": [0.6, 0.7, -0.1, 0.4]},
                  {"box_m": [-0.1, 0.7, -0.1, 0.0]}],
        "probes": list(probes), "probe_interval_s": 0.001})


def _force(x_m, side, z0=0.0, z1=0.4):
    return {"kind": "wall_force", "name": "F", "x_m": x_m, "z_min_m": z0, "z_max_m": z1, "water_side": side}


@pytest.mark.parametrize("x_face, side, x_col", [(0.6, "-x", 0.61), (0.0, "+x", -0.01)])
def test_hydrostatic_field_gives_rho_g_h2_over_2(x_face, side, x_col):
    m = MPSModel(_tank(_force(x_face, side)))
    P = m.particles
    h = 0.2
    P.p[:] = np.where(P.z < h, RHO_G * (h - P.z), 0.0)  # on every particle: only the face column may count
    pr = m.probes[0]
    assert pr.x_col == pytest.approx(x_col)
    # the column's centres sit at (k + 1/2) d0: the midpoint rule, exact for the linear profile
    assert pr.sample(m) == pytest.approx(RHO_G * h * h / 2.0, rel=1e-12)
    # the same sum written out: wall particles of that column in the z range, dummies and deeper rows left out
    col = (P.kind == WALL) & (np.abs(P.x - x_col) < 1e-9) & (P.z >= 0.0) & (P.z <= 0.4)
    assert col.sum() == 20
    assert pr.sample(m) == pytest.approx(D0 * P.p[col].sum(), rel=1e-12)


def test_z_range_cuts_the_column():
    m = MPSModel(_tank(_force(0.6, "-x", 0.04, 0.16)))
    m.particles.p[:] = 1.0
    # centres (k + 1/2) d0 inside 0.04 ... 0.16 m: 0.05, 0.07, ..., 0.15
    assert m.probes[0].sample(m) == pytest.approx(6 * D0)


def test_face_without_wall_is_refused():
    with pytest.raises(ValueError, match=r"probes\[0\] \(F\): no wall particle within 1.5 d0 behind the face "
                                         r"x = 0.3 m"):
        MPSModel(_tank(_force(0.3, "-x")))
    # the right wall seen from the wrong side: its particles lie on the water side of the face
    with pytest.raises(ValueError, match="no wall particle"):
        MPSModel(_tank(_force(0.6, "+x")))


def test_moving_wall_is_refused():
    d = _tank(_force(0.0, "+x")).model_dump(mode="json", exclude_unset=True)
    d["walls"] = d["walls"][1:]  # the left wall becomes a paddle
    d["wavemaker"] = {"region": {"box_m": [-0.1, 0.0, 0.0, 0.4]}, "still_water_level_m": 0.2, "max_back_m": 0.05,
                      "max_forward_m": 0.05}
    with pytest.raises(ValueError, match=r"probes\[0\] \(F\): the wall behind the face x = 0.0 m moves"):
        MPSModel(NearField.model_validate(d))


@pytest.mark.parametrize("z0, z1, match", [(0.2, 0.1, "z_max_m = 0.1 must be above z_min_m = 0.2"),
                                           (0.0, 0.5, r"probes\[0\].z_max_m = 0.5 must be inside the domain")])
def test_bad_range_rejected(z0, z1, match):
    with pytest.raises(ValidationError, match=match):
        _tank(_force(0.6, "-x", z0, z1))


def test_recorded_in_probes_dataset():
    m = MPSModel(_tank(_force(0.6, "-x")))
    for _ in range(3):
        m.step()
    ds = m.probes_dataset()
    assert ds.F.attrs["units"] == "N m-1" and ds.F.attrs["water_side"] == "-x"
    # the column's heights, for the report's still-water reading (coupling.report.wall_force_design)
    z = np.asarray(ds.F.attrs["column_z_m"])
    assert ds.F.attrs["particle_spacing_m"] == m.d0 and z.size >= 2
    assert np.allclose(np.diff(z), m.d0) and z[0] >= ds.F.attrs["z_min_m"] and z[-1] <= ds.F.attrs["z_max_m"]
    assert np.all(np.isfinite(ds.F.values)) and ds.F.values[-1] > 0.0


def test_wall_moment_of_a_hydrostatic_field():
    """wall_moment (mps/probes.WallMoment): M = d0 sum_j p_j (z_j - z_axis) over the wall_force column."""
    mom = {"kind": "wall_moment", "name": "M", "x_m": 0.6, "z_min_m": 0.0, "z_max_m": 0.4, "water_side": "-x"}
    m = MPSModel(_tank(_force(0.6, "-x"), mom, {**mom, "name": "M5", "about_z_m": 0.05}))
    P = m.particles
    h = 0.2
    P.p[:] = np.where(P.z < h, RHO_G * (h - P.z), 0.0)
    F, M, M5 = (pr.sample(m) for pr in m.probes)
    zk = (np.arange(10) + 0.5) * D0  # the column's wet centres
    assert M == pytest.approx(D0 * np.sum(RHO_G * (h - zk) * zk), rel=1e-12)
    assert M == pytest.approx(RHO_G * h ** 3 / 6.0, rel=0.01)  # the midpoint rule of the linear profile's moment
    assert M5 == pytest.approx(M - 0.05 * F, rel=1e-12)  # the axis moved up by 5 cm
    assert m.probes[1].units == "N m m-1" and m.probes[2].attrs["about_z_m"] == 0.05
    assert m.probes[1].attrs["about_z_m"] == 0.0  # default: z_min_m
    with pytest.raises(ValidationError, match=r"probes\[1\].about_z_m = 0.5 must be inside the domain"):
        _tank(_force(0.6, "-x"), {**mom, "about_z_m": 0.5})
