"""Broad-crested weir fed by an MPS inflow boundary (cases/weir.yaml): critical-flow discharge and the exact
particle ledger (issue 4, "Must show": "steady flow over a broad-crested weir gives the critical-flow discharge
q = (2/3)^(3/2) sqrt(g) H^(3/2) within 10 %; the ledger is exact to the particle").

Set-up (see the case's header): an inflow (q_in = 0.0191 m^2/s through a 0.075 m opening at the bottom of the
upstream end wall) feeds a 0.35 m reservoir; a solid box weir P = 0.05 m high with a 0.20 m crest (>= 3 H);
the water falls freely off the crest into an outflow that recycles its particles to the inflow.  d0 = 5 mm:
H / d0 ~ 11.

Measured, after the start-up (t >= T_STEADY):

* q: slope of a least-squares line through the cumulative volume of the overtopping counter at mid-crest
  (``crest_mid``; ``brink`` at the crest's end is printed as a check);
* h: mean elevation above the crest of the gauge ``head``, 0.20 m = 4 H upstream of the weir face;
* the TOTAL head H = h + V^2 / (2 g), V = q / (h + P) the mean approach velocity at the gauge (continuity).
  The critical-flow formula is an energy statement (E = 3/2 y_c on the crest, E = upstream total head above the
  crest), so it is compared with the total head; the static-head ratio is printed as well (V^2/2g ~ 0.03 h here,
  so using h instead of H raises q/q_formula by ~5 %).

Target: |q / q_formula(H) - 1| <= 0.10.  NOT MET: measured (``pytest -s`` prints it) q = 0.0193 m^2/s (inflow
0.0191), h = 0.0535 m, V = 0.187 m/s, H = 0.0553 m, q / q_c(H) = 0.871 (q / q_c(h) = 0.915; the gauge at 3 H
gives 0.886).  The water on the crest is thinner than the ideal y_c = 2/3 H (0.031 m at mid-crest against
0.037 m): the flow separates at the box's sharp upstream corner, which the ideal law ignores (laboratory
rectangular-profile weirs with a sharp upstream edge also discharge ~15 % less than the ideal law in this H/L
range, from memory of Bos, Discharge Measurement Structures, Cd ~ 0.85 -- not checked here).  Not a resolution
effect: the same case at d0 = 3.33 mm (H/d0 = 17, 3 900 fluid particles, 4 700 steps, 17 min) gives
q / q_c(H) = 0.866 (q = 0.0196 m^2/s, h = 0.0542 m, H = 0.0560 m).  The target test is
``xfail(strict=True)``; the regression guard holds the measured ratio within GUARD_MARGIN; the ledger is exact.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from coupling.scene import load_scene
from mps.kernels.kinds import FLUID
from mps.model import MPSModel

HERE = Path(__file__).resolve().parent
CASE = HERE.parents[1] / "cases" / "weir.yaml"
T_STEADY = 1.0     # s: start-up (release of the initial water, reservoir level settling) excluded
CREST_Z = 0.05     # m, crest face on the lattice
WEIR_FACE_X = 0.35
TARGET = 0.10
MEASURED_RATIO = 0.885  # d0 = 5 mm, corrected-gradient default 2026-12-16 (0.886 first form, 0.871 antisymmetric)
GUARD_MARGIN = 0.03


def critical_flow_q(H: float, g: float) -> float:
    """q = (2/3)^(3/2) sqrt(g) H^(3/2): ideal critical flow over a broad crest, H the upstream total head."""
    return (2.0 / 3.0) ** 1.5 * np.sqrt(g) * H**1.5


@pytest.fixture(scope="module")
def weir():
    scene, _ = load_scene(CASE)
    nf = scene.near_field.model_copy(update={"snapshot_interval_s": None})
    m = MPSModel(nf)
    g = nf.fluid.gravity_m_s2
    P = CREST_Z - 0.0
    ledger_ok, ids_ok = True, True
    while m.t < m.t_end:
        m.step()  # the model itself raises Diverged on a broken ledger; checked here again from outside
        Pp = m.particles
        n = int(np.count_nonzero(Pp.kind == FLUID))
        ledger_ok &= n == m.n_fluid0 + m.inflow_count() - sum(m.removed.values())
        if m.step_count % 50 == 0:
            ids_ok &= np.unique(Pp.pid).size == Pp.n
    ds = m.outputs()["probes.nc"]
    t = ds.time.values
    w = t >= T_STEADY
    q = float(np.polyfit(t[w], ds["crest_mid"].values[w], 1)[0])
    q_brink = float(np.polyfit(t[w], ds["brink"].values[w], 1)[0])
    h = float(ds["head"].values[w].mean())
    V = q / (h + P)
    H = h + V**2 / (2 * g)
    q_in = float(nf.inflows[0].flow_rate_series()[1][0])
    r = dict(q=q, q_brink=q_brink, q_in=q_in, h=h, V=V, H=H, ratio=q / critical_flow_q(H, g),
             ratio_static=q / critical_flow_q(h, g), h_std=float(ds["head"].values[w].std()),
             n_in=m.inflow_count(), n_out=sum(m.removed.values()), n0=m.n_fluid0, steps=m.step_count,
             reused=m.inflows[0].reused_ids, ledger_ok=ledger_ok, ids_ok=ids_ok, ds=ds, model=m)
    print(f"\nweir ({m.step_count} steps, t >= {T_STEADY} s): q = {q:.5f} m2/s at mid-crest ({q_brink:.5f} at the "
          f"brink, inflow {q_in:.5f}); h = {h:.4f} m (std {r['h_std']:.4f}) 4 H upstream, V = {V:.3f} m/s, "
          f"H = h + V^2/2g = {H:.4f} m, H/d0 = {H / nf.particle_spacing_m:.1f}; q / q_c(H) = {r['ratio']:.3f}, "
          f"q / q_c(h) = {r['ratio_static']:.3f}; ledger: {m.n_fluid0} + {r['n_in']} in - {r['n_out']} out = "
          f"{m.n_fluid0 + r['n_in'] - r['n_out']}, {r['reused']} recycled ids")
    return r


def test_ledger_is_exact_to_the_particle(weir):
    assert weir["ledger_ok"] and weir["ids_ok"]
    # most of the initial water went through (in 2.5 s at q = 0.019 m^2/s, ~1 700 particles each way)
    assert weir["n_in"] > 0.8 * weir["n0"] and weir["n_out"] > 0.8 * weir["n0"]
    assert weir["reused"] > 0
    ds = weir["ds"]
    outs = sum(ds[v].values for v in ds.data_vars if v.startswith("outflow_particles_"))
    assert np.array_equal(ds["n_fluid"].values, weir["n0"] + ds["inflow_particles_feed"].values - outs)


def test_flow_is_steady_in_the_window(weir):
    # what enters leaves: the crest discharge matches the inflow, the crest and the brink agree
    assert weir["q"] == pytest.approx(weir["q_in"], rel=0.05)
    assert weir["q_brink"] == pytest.approx(weir["q"], rel=0.05)


@pytest.mark.xfail(strict=True, reason="issue 4 target |q/q_c(H) - 1| <= 0.10 missed at d0 = 5 mm: q = 0.0197 m2/s, "
                   "h = 0.0536 m at 4 H, H = h + V^2/2g = 0.0554 m, q/q_c(H) = 0.885 (0.931 with the static h; "
                   "0.871 with the antisymmetric gradient); "
                   "flow separation at the box's sharp upstream corner")
def test_critical_flow_discharge_within_10_percent(weir):
    assert abs(weir["ratio"] - 1.0) <= TARGET, weir["ratio"]


def test_discharge_regression_guard(weir):
    assert abs(weir["ratio"] - MEASURED_RATIO) <= GUARD_MARGIN, weir["ratio"]
