"""Deep, violent water at fine spacing (``-m long``, ~3 min on two threads): the 1 m x 2 m dam break of
``benchmarks/mps_dam_break.py`` at d0 = 5 mm (80 000 fluid particles, H0 = 400 d0) through its first 0.35 s.

Before the celerity bound dt <= 0.5 d0 / sqrt(g H0) (``numerics.celerity_courant``, mps/README.md "Time step: the
celerity bound"; 0.56 ms here) the run took dt = dt_max = 1 ms and then 0.9-0.7 ms while the column was still
slow, and it was wrecked by t = 0.32 s (2026-12-24: ~3 000 interior particles taken for free surface as the water
spread inside, pressures alternating by +-5e4 Pa from step to step, the tension floor hit 76 789 times by
t = 0.306 s, close pairs packed to n/n0 1.65, then a particle at 1 220 m/s through the left wall at t = 0.319 s).
At dt_max 0.73 ms it diverged at t = 0.275 s; at 0.6 and 0.5 ms it ran clean (no tension-floor hit, n/n0 <= 1.05).

What this test holds, measured with the bound (2026-12-24): through 0.35 s with no tension-floor hit, the
particles no closer than n/n0 = 1.2 (clean runs: <= 1.05; the wrecked ones passed 1.2 about 0.1 s before they
diverged), the fastest fluid particle below 8 m/s (clean: 6.3 m/s by 0.45 s; Martin & Moyce's front moves at
~2 sqrt(g H0) = 8.9 m/s at most), and every particle kept.
"""

from __future__ import annotations

import numpy as np
import pytest

from mps.kernels.kinds import FLUID
from mps.model import MPSModel
from mps.options import NearField

D0, L, HEIGHT, TANK, TOP = 0.005, 1.0, 2.0, 4.0, 5.0
T_END = 0.35


def _scene() -> NearField:
    return NearField.model_validate({
        "duration_s": T_END,
        "particle_spacing_m": D0,
        "domain": {"x_min_m": 0.0, "x_max_m": TANK, "z_min_m": 0.0, "z_max_m": TOP},
        "fluid_regions": [{"box_m": [0.0, L, 0.0, HEIGHT]}],
        "walls": [{"box_m": [-0.2, 0.0, -0.2, TOP]}, {"box_m": [TANK, TANK + 0.2, -0.2, TOP]},
                  {"box_m": [-0.2, TANK + 0.2, -0.2, 0.0]}, {"box_m": [-0.2, TANK + 0.2, TOP, TOP + 0.2]}],
        "probe_interval_s": 0.05,
    })


@pytest.fixture(scope="module")
def deep_run():
    m = MPSModel(_scene())
    packing = 0.0
    while m.t < m.t_end:
        m.step()  # a divergence raises Diverged: the test fails with its message
        fl = m.particles.kind[: m.n_active] == FLUID
        packing = max(packing, float(m.n_now[: m.n_active][fl].max() / m.n0))
    print(f"\ndeep dam break d0 = {D0} m to t = {m.t:.3f} s: {m.step_count} steps, dt_max {m.dt_max * 1e3:.3f} ms, "
          f"tension floor hits {m.tension_floor_hits}, largest n/n0 {packing:.3f}, fastest fluid particle "
          f"{m.max_speed:.2f} m/s at t = {m.max_speed_t:.3f} s")
    return m, packing


@pytest.mark.long
def test_celerity_bound_sets_the_early_step(deep_run):
    m, _ = deep_run
    assert m.dt_max == pytest.approx(0.5 * D0 / np.sqrt(9.81 * HEIGHT), rel=1e-12)


@pytest.mark.long
def test_deep_dam_break_stays_clean(deep_run):
    m, packing = deep_run
    assert m.t >= T_END - 1e-12
    assert m.tension_floor_hits == 0
    assert packing < 1.2
    assert m.max_speed < 8.0
    assert m.fluid_count() == m.n_fluid0
