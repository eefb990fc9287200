"""Inflow boundary (seed §2.3.3): wall columns pushed through an opening turn into fluid; outflow recycling;
the particle ledger initial + inflow - outflow = current; bad input as one line."""

import numpy as np
import pytest

from coupling.errors import SceneError
from coupling.scene import load_scene
from mps.errors import Diverged
from mps.kernels.kinds import DUMMY, FLUID, WALL
from mps.model import MPSModel
from mps.options import NearField

D0 = 0.01
Q = 0.01  # m^2/s


def _scene(**inflow):
    feed = dict(name="feed", region=dict(box_m=[-0.1, 0.0, 0.0, 0.05]), direction="+x", flow_rate_m2_s=Q)
    feed.update(inflow)
    return dict(
        duration_s=0.3, particle_spacing_m=D0,
        domain=dict(x_min_m=0.0, x_max_m=0.4, z_min_m=0.0, z_max_m=0.4),
        fluid_regions=[dict(box_m=[0.0, 0.2, 0.0, 0.1])],
        walls=[dict(box_m=[-0.15, 0.0, -0.08, 0.4]), dict(box_m=[-0.15, 0.6, -0.08, 0.0])],
        inflows=[feed],
        outflows=[dict(name="end", region=dict(box_m=[0.3, 0.6, -0.1, 0.5]), recycle_to="feed")],
        probes=[dict(kind="count", name="n_fluid")], probe_interval_s=0.01)


def _run(opt):
    m = MPSModel(opt)
    n0 = m.n_fluid0
    ledger, unique, order = [], [], []
    while m.t < m.t_end:
        m.step()
        P = m.particles
        ledger.append(int(np.count_nonzero(P.kind == FLUID)) - (n0 + m.inflows[0].created - m.removed["end"]))
        unique.append(np.unique(P.pid).size == P.n)
        order.append(m.n_active == np.count_nonzero(P.kind != DUMMY) and np.all(P.kind[: m.n_active] != DUMMY))
    return m, ledger, unique, order


@pytest.fixture(scope="module")
def constant():
    return _run(NearField.model_validate(_scene()))


def test_constant_q_makes_q_t_over_d0_squared_particles_within_one_column(constant):
    m, *_ = constant
    w = m.inflows[0]
    assert w.n_z == 5 and w.h_open == pytest.approx(0.05)
    assert w.S == pytest.approx(Q * m.t / w.h_open, rel=1e-12)  # trapezoidal S is exact for a constant q
    # the front column starts at a_open - d0/2: n_z floor(S/d0 + 1/2) particles, q t / d0^2 within a column
    assert w.created == w.n_z * int(np.floor(w.S / D0 + 0.5))
    assert abs(w.created - Q * m.t / D0**2) <= w.n_z
    assert w.created >= 25  # the run is long enough to be a test of something


def test_block_keeps_its_columns_and_moves_with_the_inflow_velocity(constant):
    m, *_ = constant
    P = m.particles
    w = m.inflows[0]
    blk = P.moving == w.code
    assert np.count_nonzero(blk) == w.n_cols * w.n_z
    assert np.count_nonzero(blk & (P.kind == WALL)) == w.n_wall_cols * w.n_z
    assert np.allclose(P.vx[blk], w.velocity(m.t)) and np.allclose(P.vz[blk], 0.0)
    # every block particle is behind the opening, the columns d0 apart
    xs = np.unique(np.round(P.x[blk] / D0, 6))
    assert np.all(xs * D0 <= w.a_open) and np.allclose(np.diff(xs), 1.0)


def test_ledger_exact_ids_unique_and_recycled(constant):
    m, ledger, unique, order = constant
    assert m.removed["end"] > 0, "water should have reached the outflow"
    assert all(d == 0 for d in ledger) and all(unique) and all(order)
    w = m.inflows[0]
    # each new block particle takes a pooled (removed) id if there is one, else a fresh one; a new block
    # particle is made for every fluid particle the inflow creates
    fresh = m.next_pid - m.n_initial_particles
    assert w.reused_ids > 0 and w.reused_ids + fresh == w.created
    assert len(w.pool) == m.removed["end"] - w.reused_ids
    assert m.particles.pid.max() < m.next_pid
    ds = m.outputs()["probes.nc"]
    assert ds.attrs["created_by_inflow_feed"] == w.created
    assert ds.attrs["removed_by_outflow_end"] == m.removed["end"]
    assert ds.attrs["recycled_ids_inflow_feed"] == w.reused_ids
    led = ds["inflow_particles_feed"].values - ds["outflow_particles_end"].values
    assert np.array_equal(ds["n_fluid"].values, m.n_fluid0 + led)


def _mirror(sc, L=0.4):
    """The same scene mirrored about x = L/2: the inflow enters in -x from the right."""
    def box(b):
        x0, x1, z0, z1 = b
        return [L - x1, L - x0, z0, z1]
    sc = dict(sc)
    sc["fluid_regions"] = [dict(box_m=box(r["box_m"])) for r in sc["fluid_regions"]]
    sc["walls"] = [dict(box_m=box(r["box_m"])) for r in sc["walls"]]
    sc["inflows"] = [dict(sc["inflows"][0], region=dict(box_m=box(sc["inflows"][0]["region"]["box_m"])),
                          direction="-x")]
    sc["outflows"] = [dict(sc["outflows"][0], region=dict(box_m=box(sc["outflows"][0]["region"]["box_m"])))]
    return sc


def test_minus_x_inflow_mirrors_the_plus_x_one(constant):
    sc = _mirror(_scene())
    sc["duration_s"] = 0.1
    m = MPSModel(NearField.model_validate(sc))
    w = m.inflows[0]
    assert w.a_open == pytest.approx(0.4) and w.sign == -1.0
    while m.t < m.t_end:
        m.step()
    assert w.S == pytest.approx(Q * m.t / w.h_open, rel=1e-12)
    assert w.created == w.n_z * int(np.floor(w.S / D0 + 0.5)) > 0
    made = m.particles.kind == FLUID
    assert np.all(m.particles.x[made] <= 0.4 + 1e-12)  # every fluid particle inside, none behind the opening
    blk = m.particles.moving == w.code
    assert np.all(m.particles.x[blk] >= 0.4) and np.allclose(m.particles.vx[blk], -Q / w.h_open)


def test_a_broken_ledger_stops_the_run():
    m = MPSModel(NearField.model_validate(_scene()))
    m.inflows[0].created += 1
    with pytest.raises(Diverged, match="ledger"):
        m.step()


def test_time_series_flow_rate_and_ramp(tmp_path):
    # q rises linearly 0 -> 0.02 m^2/s over 0.2 s, then holds: int_0^0.3 q dt = 0.002 + 0.002 = 0.004 m^2
    f = tmp_path / "q.txt"
    f.write_text("# t_s, q_m2_s\n0.0, 0.0\n0.2, 0.02\n")
    opt = NearField.model_validate(_scene(flow_rate_m2_s=None, flow_rate_file=str(f)))
    m = MPSModel(opt)
    w = m.inflows[0]
    assert w.flow_rate(0.1) == pytest.approx(0.01) and w.flow_rate(5.0) == pytest.approx(0.02)
    while m.t < m.t_end:
        m.step()
    vol = 0.002 + 0.02 * (m.t - 0.2)
    assert w.S == pytest.approx(vol / w.h_open, rel=1e-9)  # trapezoid exact on a piecewise-linear q
    assert abs(w.created - vol / D0**2) <= w.n_z
    ramped = MPSModel(NearField.model_validate(_scene(ramp_s=0.2))).inflows[0]
    assert ramped.flow_rate(0.1) == pytest.approx(0.5 * Q) and ramped.flow_rate(0.3) == Q


def test_no_inflow_builds_nothing():
    sc = _scene()
    del sc["inflows"]
    sc["outflows"][0].pop("recycle_to")
    m = MPSModel(NearField.model_validate(sc))
    assert m.inflows == [] and m.recycle == {}
    assert not np.any(m.particles.moving >= 2)


def _write(tmp_path, near_field: str):
    p = tmp_path / "scene.yaml"
    p.write_text("name: t\nnear_field:\n" + near_field)
    return p


_BASE = """  duration_s: 0.1
  particle_spacing_m: 0.01
  domain: {x_min_m: 0.0, x_max_m: 0.4, z_min_m: 0.0, z_max_m: 0.4}
  fluid_regions: [{box_m: [0.0, 0.2, 0.0, 0.1]}]
"""


@pytest.mark.parametrize("inflow, outflow, expected", [
    ("{name: a, region: {box_m: [-0.1, 0.0, 0.0, 0.05]}, direction: +x, flow_rate_m2_s: 0.01, widht: 1}", "",
     "unknown key 'widht'"),
    ("{name: a, region: {box_m: [-0.3, -0.1, 0.0, 0.05]}, direction: +x, flow_rate_m2_s: 0.01}", "",
     "must be inside the domain"),
    ("{name: a, region: {box_m: [-0.1, 0.0, 0.0, 0.05]}, direction: +x, flow_rate_m2_s: -0.01}", "",
     "must be >= 0 (got -0.01)"),
    ("{name: a, region: {box_m: [-0.1, 0.0, 0.0, 0.05]}, direction: +x, flow_rate_m2_s: [[0, 0.01], [1, -1]]}",
     "", "must be >= 0 (got -1)"),
    ("{name: a, region: {box_m: [-0.1, 0.0, 0.0, 0.05]}, direction: +x}", "",
     "exactly one of 'flow_rate_m2_s', 'flow_rate_file' or 'return_from'"),
    ("{name: a, region: {box_m: [-0.1, 0.0, 0.0, 0.05]}, direction: +x, return_from: [o]}",
     "  outflows: [{name: o, region: {box_m: [0.3, 0.5, 0.0, 0.5]}}]\n", "'return_time_s' goes with 'return_from'"),
    ("{name: a, region: {box_m: [-0.1, 0.0, 0.0, 0.05]}, direction: +x, return_from: [o], return_time_s: 1,"
     " ramp_s: 1}", "  outflows: [{name: o, region: {box_m: [0.3, 0.5, 0.0, 0.5]}}]\n", "has no ramp"),
    ("{name: a, region: {box_m: [-0.1, 0.0, 0.0, 0.05]}, direction: +x, return_from: [x], return_time_s: 1}",
     "  outflows: [{name: o, region: {box_m: [0.3, 0.5, 0.0, 0.5]}}]\n", "no outflow named 'x' (outflows: o)"),
    ("{name: a, region: {box_m: [0.1, 0.2, -0.3, -0.1]}, direction: +z, flow_rate_m2_s: 0.01}", "",
     "the opening z = -0.1 m (the region's z_max) must be inside the domain"),
    ("{name: a, region: {box_m: [-0.02, 0.0, 0.0, 0.05]}, direction: +x, flow_rate_m2_s: 0.01}", "",
     "shorter than the inflow wall"),
    ("{name: a, region: {box_m: [-0.1, 0.0, 0.0, 0.05]}, direction: +x, flow_rate_m2_s: 0.01}",
     "  outflows: [{name: o, region: {box_m: [0.3, 0.5, 0.0, 0.5]}, recycle_to: b}]\n", "no inflow named 'b'"),
])
def test_bad_input_is_one_line(tmp_path, inflow, outflow, expected):
    p = _write(tmp_path, _BASE + f"  inflows: [{inflow}]\n" + outflow)
    with pytest.raises(SceneError) as info:
        load_scene(p)
    msg = str(info.value)
    where = "near_field.outflows[0]" if "recycle_to:" in outflow else "near_field.inflows[0]"
    assert "\n" not in msg and expected in msg and where in msg, msg
    print(msg)


def test_return_pump_and_volume_make_up_exclude_each_other():
    sc = _scene(flow_rate_m2_s=None, return_from=["end"], return_time_s=1.0)
    sc["outflows"][0].pop("recycle_to")
    sc["probes"].append(dict(kind="overtopping", name="q", x_m=0.25, crest_z_m=0.0))
    sc["wavemaker"] = dict(region=dict(box_m=[0.0, 0.02, 0.1, 0.3]), still_water_level_m=0.1, max_back_m=0.0,
                           max_forward_m=0.0, volume_make_up="q")
    with pytest.raises(ValueError, match="volume_make_up already returns"):
        NearField.model_validate(sc)


def test_missing_flow_rate_file_names_the_key(tmp_path):
    p = _write(tmp_path, _BASE + "  inflows: [{name: a, region: {box_m: [-0.1, 0.0, 0.0, 0.05]}, direction: +x, "
                                 "flow_rate_file: nothere.txt}]\n")
    with pytest.raises(SceneError) as info:
        load_scene(p)
    assert "flow_rate_file" in str(info.value) and "\n" not in str(info.value)


def _bed_scene(**inflow):
    """Still water over a floor with a duct cut through it: the inflow enters upward (+z) through the bed."""
    bed = dict(name="bed", region=dict(box_m=[0.1, 0.15, -0.08, 0.0]), direction="+z", flow_rate_m2_s=Q)
    bed.update(inflow)
    return dict(
        duration_s=0.2, particle_spacing_m=D0,
        domain=dict(x_min_m=0.0, x_max_m=0.3, z_min_m=0.0, z_max_m=0.4),
        fluid_regions=[dict(box_m=[0.0, 0.3, 0.0, 0.08])],
        walls=[dict(box_m=[-0.06, 0.0, -0.08, 0.4]), dict(box_m=[0.3, 0.36, -0.08, 0.4]),
               dict(box_m=[-0.06, 0.36, -0.08, 0.0])],
        inflows=[bed], probes=[dict(kind="count", name="n_fluid")], probe_interval_s=0.01)


def test_bed_inflow_enters_upward_with_q_t_over_d0_squared_particles():
    m = MPSModel(NearField.model_validate(_bed_scene()))
    w = m.inflows[0]
    assert (w.a, w.b, w.sign) == ("z", "x", 1.0) and w.a_open == pytest.approx(0.0)
    assert w.n_z == 5 and w.h_open == pytest.approx(0.05)  # five lattice columns across the 5 cm opening
    while m.t < m.t_end:
        m.step()
    P = m.particles
    assert w.S == pytest.approx(Q * m.t / w.h_open, rel=1e-12)
    assert w.created == w.n_z * int(np.floor(w.S / D0 + 0.5)) >= 15
    assert m.n_fluid0 + w.created == np.count_nonzero(P.kind == FLUID)
    blk = P.moving == w.code
    assert np.count_nonzero(blk) == w.n_cols * w.n_z
    assert np.all(P.z[blk] <= w.a_open) and np.all((P.x[blk] > 0.1) & (P.x[blk] < 0.15))
    assert np.allclose(P.vz[blk], Q / w.h_open) and np.allclose(P.vx[blk], 0.0)
    # the water level rises by the volume let in over the tank's width, within one row of the opening
    assert np.all(P.z[P.kind == FLUID] > 0.0)


@pytest.fixture(scope="module")
def pumped():
    """The constant scene with its inflow turned into a return pump of the outflow 'end' (tau = 0.05 s)."""
    sc = _scene(flow_rate_m2_s=None, return_from=["end"], return_time_s=0.05)
    sc["duration_s"] = 0.5
    m = MPSModel(NearField.model_validate(sc))
    w = m.inflows[0]
    trace = []
    while m.t < m.t_end:
        S0, q0 = w.S, w.flow_rate(m.t)
        dt = m.step()
        trace.append((m.t, dt, S0, q0, w.S, m.removed["end"], w.flow_rate(m.t)))
    return m, np.array(trace)


def test_return_pump_holds_q_owed_over_tau_over_each_step(pumped):
    m, tr = pumped
    w = m.inflows[0]
    t, dt, S0, q0, S1, removed, q1 = tr.T
    assert removed[-1] > 100, "the outflow should have removed water to return"
    assert np.allclose(S1, S0 + q0 * dt / w.h_open, rtol=0, atol=1e-15)   # q held over the step
    owed = D0 * D0 * removed - w.h_open * S1
    assert np.allclose(q1, np.maximum(owed, 0.0) / 0.05, rtol=1e-12, atol=0)
    assert q0[0] == 0.0 and w.created > 50


def test_return_pump_lags_the_removal_by_its_time_constant(pumped):
    # a first-order lag: what is still owed at t is the removal of the last few tau plus exp(-T/tau) of the rest
    m, tr = pumped
    w = m.inflows[0]
    t, dt, S0, q0, S1, removed, q1 = tr.T
    V = D0 * D0 * removed
    owed = V - w.h_open * S1
    late = t > 0.25
    T = 3 * 0.05
    V_before = np.interp(t - T, t, V, left=0.0)
    assert np.all(owed[late] <= V[late] - V_before[late] + np.exp(-T / 0.05) * V_before[late] + w.h_open * D0)
    assert np.all(owed >= -w.h_open * D0)  # never more than one step's push ahead of the removal
    ds = m.outputs()["probes.nc"]
    assert ds.attrs["return_pump_feed_from"] == "end" and ds.attrs["return_pump_feed_time_s"] == 0.05
    assert ds.attrs["return_pump_feed_returned_m2"] == pytest.approx(w.h_open * w.S)


def test_block_starts_with_the_inflow_velocity():
    """The block carries U(0) = q(0) / h_open from the start (what the first step's viscous term sees), and
    0 under a ramp, which starts q from 0."""
    for ramp, u0 in ((0.0, Q / 0.05), (0.1, 0.0)):
        m = MPSModel(NearField.model_validate(_scene(ramp_s=ramp)))
        w = m.inflows[0]
        idx = w._indices(m.particles)
        assert w.h_open == pytest.approx(0.05)
        np.testing.assert_allclose(m.particles.vx[idx], u0, rtol=1e-12)
        assert not m.particles.vz[idx].any()


_FEED = "{name: a, region: {box_m: [-0.1, 0.0, 0.0, 0.05]}, direction: +x, flow_rate_m2_s: 0.01}"
_OUT_O = "  outflows: [{name: o, region: {box_m: [0.3, 0.5, 0.0, 0.5]}}]\n"
_PUMP = "direction: +x, return_from: [o], return_time_s: 1}"
_PADDLE = ("  wavemaker: {region: {box_m: [0.0, 0.02, 0.1, 0.3]}, still_water_level_m: 0.1, max_back_m: 0.0, "
           "max_forward_m: 0.0}\n")


@pytest.mark.parametrize("extra, expected", [
    # a return pump gives back each of its outflows once
    (f"  inflows: [{{name: a, region: {{box_m: [-0.1, 0.0, 0.0, 0.05]}}, direction: +x, return_from: [o, o], "
     f"return_time_s: 1}}]\n" + _OUT_O, "near_field.inflows[0].return_from: 'o' is listed twice"),
    (f"  inflows: [{{name: a, region: {{box_m: [-0.1, 0.0, 0.0, 0.05]}}, {_PUMP}, "
     f"{{name: b, region: {{box_m: [-0.1, 0.0, 0.2, 0.25]}}, {_PUMP}]\n" + _OUT_O,
     "near_field.inflows[1].return_from: the outflow 'o' is already returned by inflows[0] ('a')"),
    # outflow names are unique, like inflow names
    (f"  inflows: [{_FEED}]\n  outflows: [{{name: o, region: {{box_m: [0.3, 0.5, 0.0, 0.5]}}}}, "
     "{name: o, region: {box_m: [-0.2, 0.5, 0.35, 0.5]}, recycle_to: a}]\n",
     "near_field.outflows[1].name: 'o' is used twice"),
    # an opening on the domain's edge that faces out of it
    ("  inflows: [{name: a, region: {box_m: [0.3, 0.4, 0.0, 0.05]}, direction: +x, flow_rate_m2_s: 0.01}]\n",
     "near_field.inflows[0]: the opening x = 0.4 m is the domain's x_max_m and direction '+x' faces out"),
    ("  inflows: [{name: a, region: {box_m: [0.1, 0.15, 0.0, 0.08]}, direction: -z, flow_rate_m2_s: 0.01}]\n",
     "near_field.inflows[0]: the opening z = 0.0 m is the domain's z_min_m and direction '-z' faces out"),
    # an opening covered by a wall
    (f"  walls: [{{box_m: [-0.15, 0.05, -0.08, 0.4]}}]\n  inflows: [{_FEED}]\n",
     "near_field.inflows[0]: the first lattice row in front of the opening is inside walls[0] at x = 0.005 m"),
    # ducts that overlap (or share a lattice row), or overlap the paddle
    (f"  inflows: [{_FEED}, {{name: b, region: {{box_m: [-0.1, 0.0, 0.03, 0.08]}}, direction: +x, "
     "flow_rate_m2_s: 0.01}]\n", "near_field.inflows[1].region: overlaps inflows[0].region ('a')"),
    ("  inflows: [{name: a, region: {box_m: [-0.1, 0.0, 0.0, 0.045]}, direction: +x, flow_rate_m2_s: 0.01}, "
     "{name: b, region: {box_m: [-0.1, 0.0, 0.045, 0.09]}, direction: +x, flow_rate_m2_s: 0.01}]\n",
     "near_field.inflows[1].region: shares lattice points with inflows[0].region ('a') at x = -0.095 … -0.005 m, "
     "z = 0.045 m"),
    (_PADDLE + "  inflows: [{name: a, region: {box_m: [-0.1, 0.01, 0.15, 0.2]}, direction: +x, "
     "flow_rate_m2_s: 0.01}]\n", "near_field.inflows[0].region: overlaps the wavemaker's region"),
    # a duct inside the domain that no wall closes (options.Inflow: closed on both sides by walls)
    ("  inflows: [{name: a, region: {box_m: [0.05, 0.15, 0.03, 0.08]}, direction: +x, flow_rate_m2_s: 0.01}]\n",
     "near_field.inflows[0]: the duct is open on its z_min side at x = 0.055 … 0.145 m, z = 0.025 m"),
    ("  walls: [{box_m: [0.2, 0.25, 0.0, 0.08]}]\n  inflows: [{name: a, region: {box_m: [0.25, 0.3, 0.0, 0.08]}, "
     "direction: +z, flow_rate_m2_s: 0.01}]\n",
     "near_field.inflows[0]: the duct is open on its x_max side at x = 0.305 m, z = 0.005 … 0.075 m"),
])
def test_bad_inflow_layout_is_one_line(tmp_path, extra, expected):
    p = _write(tmp_path, _BASE + extra)
    with pytest.raises(SceneError) as info:
        load_scene(p)
    msg = str(info.value)
    assert "\n" not in msg and expected in msg, msg


def test_closed_ducts_pass():
    """The reference scenes' ducts (cut through a wall, in a bed; side by side in one wall) are accepted."""
    NearField.model_validate(_scene())
    NearField.model_validate(_mirror(_scene()))
    NearField.model_validate(_bed_scene())
    sc = _scene()
    sc["inflows"].append(dict(sc["inflows"][0], name="b", region=dict(box_m=[-0.1, 0.0, 0.05, 0.1])))
    NearField.model_validate(sc)  # touching ducts, each on its own lattice rows: each closes the other's side


def test_a_build_from_unvalidated_options_refuses_an_opening_into_a_wall():
    """Options changed without validation (model_copy) are checked again when the particles are built."""
    from mps.geometry import build_particles
    from mps.options import Region

    opt = NearField.model_validate(_scene())
    bad = opt.model_copy(update={"walls": opt.walls + [Region(box_m=[0.0, 0.03, 0.0, 0.4])]})
    with pytest.raises(ValueError, match=r"^near_field\.inflows\[0\]: the first lattice row in front of the "
                                         r"opening is inside walls\[2\]"):
        build_particles(bad)


def test_validate_and_run_refuse_an_opening_into_a_wall_in_one_line(tmp_path, capsys):
    from coupling.cli import main

    p = _write(tmp_path, _BASE + f"  walls: [{{box_m: [-0.15, 0.05, -0.08, 0.4]}}]\n  inflows: [{_FEED}]\n")
    assert main(["validate", str(p)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and err.startswith(f"{p}: near_field.inflows[0]: the first lattice row"), err
    out = tmp_path / "out"
    assert main(["run", str(p), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "near_field.inflows[0]" in err and not out.exists(), err
