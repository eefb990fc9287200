"""What the near-field probes read in a still tank and next to walls (mps/probes.Pressure, mps/probes.ColumnGauge):
the pressure probe's least-squares linear fit over the fluid particles in its disc (exact for a linear field, so a
probe on a wall face reads the fluid's pressure extrapolated to the face), zero in the air, its refusal of a radius
below d0, and the column gauge's partition of unity restored next to a face."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from mps.kernels.kinds import FLUID, WALL
from mps.model import MPSModel
from mps.options import NearField, PressureProbe
from mps.probes import Pressure, water

D0 = 0.02
H = 0.3
W = 0.3
RHO_G = 1000.0 * 9.81
Z35, Z55 = 3.5 * D0, 5.5 * D0  # interior probes: their discs (r_e = 3.1 d0) stay 0.4 d0 above the bed face


def _tank(probes, duration=0.01):
    """The still tank of tests/unit/test_mps_wall_force.py, h/d0 = 15, 0.3 m wide, walls on both sides and below."""
    return NearField.model_validate({
        "duration_s": duration, "particle_spacing_m": D0,
        "domain": {"x_min_m": 0.0, "x_max_m": W, "z_min_m": 0.0, "z_max_m": 0.4},
        "fluid_regions": [{"box_m": [0.0, W, 0.0, H]}],
        "walls": [{"box_m": [-0.1, 0.0, -0.1, 0.4]}, {"box_m": [W, W + 0.1, -0.1, 0.4]},
                  {"box_m": [-0.1, W + 0.1, -0.1, 0.0]}],
        "probes": probes, "probe_interval_s": 0.005})


def _p(name, x, z, **kw):
    return {"kind": "pressure", "name": name, "x_m": x, "z_m": z, **kw}


@pytest.fixture(scope="module")
def still():
    """The still tank run for 1 s (about 1 000 steps, a few seconds) and its probe records after 0.5 s."""
    m = MPSModel(_tank([_p("bed", 0.15, 0.0), _p("p35", 0.15, Z35), _p("p55", 0.15, Z55),
                        _p("mid", 0.15, 0.5 * H)], duration=1.0))
    while m.t < m.t_end:
        m.step()
    return m, m.probes_dataset().sel(time=slice(0.5, None))


def test_bed_probe_reads_the_fluid_field_extrapolated_to_the_bed(still):
    _, ds = still
    bed, p35, p55 = (ds[v].values for v in ("bed", "p35", "p55"))
    assert bed.size > 90
    ext = p35 + (p35 - p55) * Z35 / (Z55 - Z35)  # the interior field continued linearly to z = 0
    # measured: before (fluid and surface-wall particles averaged) -0.36 rho g d0, now +0.08 rho g d0 (the bottom
    # fluid row carries a little more than the interior line continued)
    assert abs(np.mean(bed - ext)) < 0.1 * RHO_G * D0
    # the top row holds p = 0 (the free-surface condition) at z = h - d0/2 and still water has dp/dz = -rho g, so the
    # discrete column carries rho g (h - d0/2) at the bed (cases/hydrostatic_tank.yaml); the particles' own pressures
    # in the interior sit 0.1-0.2 rho g d0 off that line (row means), hence the tolerance.  Measured: before -0.54
    # rho g d0 (2738 Pa), now +0.004 rho g d0 (2845.6 Pa for 2844.9); rho g h = 2943 Pa
    assert abs(np.mean(bed) - RHO_G * (H - 0.5 * D0)) < 0.25 * RHO_G * D0


def test_probe_above_the_water_reads_zero(still):
    m, ds = still
    P = m.particles
    top = float(P.z[water(m)].max())
    air = Pressure(PressureProbe(kind="pressure", name="air", x_m=0.15, z_m=top + 1.5 * D0), m)
    assert air.sample(m) == 0.0  # before: 41 Pa (the disc of 3.1 d0 reached the top rows)
    # mid-depth: hydrostatic rho g (h - d0/2 - z) = 1373 Pa; the particles themselves carry about 2 % less there in
    # this coarse tank (row means of p over 0.5-1 s: 6.85 rho g d0 for 7.0), which is the model's and not the
    # probe's, hence 3 % (measured 1348 Pa, -1.8 %)
    mid = np.mean(ds["mid"].values)
    assert mid == pytest.approx(RHO_G * (H - 0.5 * D0 - 0.5 * H), rel=0.03)
    # ... and the fit leaves a probe inside the water where the plain mean over its (wall-free) disc put it
    sel = water(m) & ((P.x - 0.15) ** 2 + (P.z - 0.5 * H) ** 2 <= m.re_n ** 2)
    assert m.probes[3].sample(m) == pytest.approx(P.p[sel].mean(), rel=0.01)


def _hand_set(field, wall_field=lambda x, z: 0.0 * x):
    """The tank at t = 0 with the pressure field(x, z) on its fluid particles and wall_field on the others."""
    m = MPSModel(_tank([]))
    P = m.particles
    P.p[:] = np.where(P.kind == FLUID, field(P.x, P.z), wall_field(P.x, P.z))
    return m


def _lin(x, z):
    return 3000.0 - RHO_G * z + 500.0 * x  # a linear field with a horizontal part


@pytest.mark.parametrize("x, z", [(0.15, 0.0), (0.3, 0.15), (0.0, 0.1), (0.3, 0.0), (0.0, 0.0), (0.1537, 0.0),
                                  (0.15, 0.15), (0.1234, 0.2222), (0.15, H - 0.5 * D0 + 0.9 * D0)])
def test_linear_field_is_read_exactly_on_faces_and_corners(x, z):
    # the wall particles carry another field (here the fluid's plus 700 Pa), which the probe must not see
    m = _hand_set(_lin, lambda xx, zz: _lin(xx, zz) + 700.0)
    pr = Pressure(PressureProbe(kind="pressure", name="p", x_m=x, z_m=z), m)
    assert pr.sample(m) == pytest.approx(_lin(x, z), rel=1e-9)
    assert "least-squares" in pr.comment


def test_probe_just_above_the_top_row():
    """Above the top particle: 0 beyond d0 (air); within d0 the fit, but not a negative one (the hydrostatic fit
    continued past the p = 0 row is no suction: the still-water line read -153 Pa on average without this)."""
    m = _hand_set(lambda x, z: RHO_G * (H - z))
    top = float(m.particles.z[m.particles.kind == FLUID].max())
    far = Pressure(PressureProbe(kind="pressure", name="a", x_m=0.15, z_m=top + 1.001 * D0), m)
    near = Pressure(PressureProbe(kind="pressure", name="b", x_m=0.15, z_m=top + 0.999 * D0), m)
    assert far.sample(m) == 0.0
    assert near.sample(m) == 0.0  # the fit is rho g (h - top - 0.999 d0) < 0 there
    m = _hand_set(lambda x, z: RHO_G * (H + 2 * D0 - z))  # a positive field above the top row is read as it is
    near = Pressure(PressureProbe(kind="pressure", name="b", x_m=0.15, z_m=top + 0.999 * D0), m)
    assert near.sample(m) == pytest.approx(RHO_G * (H + 2 * D0 - top - 0.999 * D0), rel=1e-9)


def test_suction_inside_the_water_is_kept():
    m = _hand_set(lambda x, z: -500.0 + 0.0 * z)
    pr = Pressure(PressureProbe(kind="pressure", name="s", x_m=0.15, z_m=0.1), m)
    assert pr.sample(m) == pytest.approx(-500.0, rel=1e-9)


def _fake(xs, zs, ps):
    """A model of a few fluid particles in one cluster of at least SPRAY_CLUSTER, at full number density (no spray)."""
    xs, zs = np.asarray(xs, float), np.asarray(zs, float)
    P = SimpleNamespace(x=xs, z=zs, p=np.asarray(ps, float), kind=np.full(xs.size, FLUID), n=xs.size)
    return SimpleNamespace(particles=P, d0=D0, re_n=3.1 * D0, n_now=np.ones(xs.size), n0=1.0, step_count=0)


def _read(m, x, z, radius=None):
    return Pressure(PressureProbe(kind="pressure", name="p", x_m=x, z_m=z, radius_m=radius), m).sample(m)


def test_degenerate_fit_falls_back_to_the_mean():
    # one row of particles: collinear, the vertical gradient is unknown; the plain mean of the disc
    xs = 0.1 + D0 * np.arange(8)
    p = 100.0 + 10.0 * np.arange(8)
    inside = np.abs(xs - 0.13) <= 3.1 * D0
    assert _read(_fake(xs, np.full(8, 0.01), p), 0.13, 0.0) == pytest.approx(p[inside].mean(), rel=1e-12)
    # a sliver: one of five a hundredth of d0 off the row, the fit would amplify its noise thousands of times
    m = _fake(0.08 + D0 * np.arange(5), [0.01, 0.01, 0.01, 0.01, 0.0102], [1.0, 2.0, 9.0, 4.0, 4.0])
    assert _read(m, 0.12, 0.0) == pytest.approx(4.0, rel=1e-12)
    # two particles in a disc of d0 at the edge of a 3 x 3 block: the mean
    gx, gz = np.meshgrid(0.1 + D0 * np.arange(3), 0.01 + D0 * np.arange(3), indexing="ij")
    m = _fake(gx.ravel(), gz.ravel(), np.arange(9.0))  # p = 0, 1, 2 up the first column
    assert _read(m, 0.1 - 0.5 * D0, 0.02, radius=D0) == pytest.approx(0.5, rel=1e-12)


def test_radius_below_d0_is_refused():
    """The scene refuses it (test below); a model given such a probe all the same refuses it by name."""
    good = _tank([{"kind": "count", "name": "n"}, _p("small", 0.15, 0.2, radius_m=D0)])
    bad = good.model_copy(update={"probes": [good.probes[0], good.probes[1].model_copy(update={"radius_m": 0.5 * D0})]})
    with pytest.raises(ValueError, match=r"probes\[1\] \(small\): radius_m = 0.01 m is below the particle spacing "
                                         r"d0 = 0.02 m: the sensor would see no particle at times"):
        MPSModel(bad)
    m = MPSModel(good)  # d0 itself is accepted
    assert m.probes[1].radius == D0


@pytest.mark.parametrize("x", [W - 0.5 * D0, W - 0.25 * D0, 0.5 * D0, 0.25 * D0, 0.5 * W, W - 1.3 * D0])
def test_column_gauge_by_a_face_reads_a_level_drop_of_d0(x):
    """The probe review's case: the top fluid row turned to wall, the level is d0 lower everywhere."""
    m = MPSModel(_tank([{"kind": "gauge", "name": "c", "x_m": x, "still_water_level_m": H, "method": "column"}]))
    assert m.probes[0].sample(m) == pytest.approx(0.0, abs=1e-12)
    P = m.particles
    P.kind[(P.kind == FLUID) & (P.z > H - D0)] = WALL
    m.step_count += 1  # a new state for the water() cache
    # before: -0.833 d0 at 0.5 d0 from the face, -0.682 d0 at 0.25 d0
    assert m.probes[0].sample(m) / D0 == pytest.approx(-1.0, abs=0.01)


def test_column_gauge_refuses_a_dry_strip_beside_water():
    """x 1.5 d0 beyond the water's edge (no wall there): fluid within 2 d0 (D(0) > 0) but none within d0, so the
    surface gauge has no eta(0) to start from."""
    opt = NearField.model_validate({
        "duration_s": 0.01, "particle_spacing_m": D0,
        "domain": {"x_min_m": 0.0, "x_max_m": 0.6, "z_min_m": 0.0, "z_max_m": 0.4},
        "fluid_regions": [{"box_m": [0.0, 0.3, 0.0, 0.2]}],
        "walls": [{"box_m": [-0.1, 0.0, -0.1, 0.4]}, {"box_m": [0.6, 0.7, -0.1, 0.4]},
                  {"box_m": [-0.1, 0.7, -0.1, 0.0]}],
        "probes": [{"kind": "gauge", "name": "eta", "x_m": 0.32, "still_water_level_m": 0.2, "method": "column"}]})
    with pytest.raises(ValueError, match=r"probes\[0\] \(eta\): a column gauge needs water under x = 0.32 m at t = 0"):
        MPSModel(opt)


def test_validate_refuses_a_sensor_smaller_than_the_spacing():
    from pydantic import ValidationError

    with pytest.raises(ValidationError, match=r"probes\[0\]\.radius_m = 0\.01 m is below particle_spacing_m"):
        _tank([_p("tiny", 0.15, 0.1, radius_m=0.5 * D0)])


def test_probes_nc_says_where_each_gauge_and_pressure_probe_is():
    m = MPSModel(_tank([_p("bed", 0.15, 0.0),
                        {"kind": "gauge", "name": "g", "x_m": 0.1, "still_water_level_m": H},
                        {"kind": "gauge", "name": "c", "x_m": 0.12, "still_water_level_m": H, "method": "column"}]))
    m.step()
    ds = m.probes_dataset()
    assert ds["bed"].attrs["x_m"] == 0.15 and ds["bed"].attrs["z_m"] == 0.0 and ds["bed"].attrs["radius_m"] == m.re_n
    assert ds["g"].attrs["x_m"] == 0.1 and ds["g"].attrs["still_water_level_m"] == H
    assert ds["c"].attrs["x_m"] == 0.12 and ds["c"].attrs["still_water_level_m"] == H
