"""The time step (mps/model.py ``_dt``, mps/README.md "Time step"): dt = min(alpha_dt d0 / max|u|, dt_max) with alpha_dt =
``numerics.courant`` (seed eq 12), and dt_max itself never above SURFACE_WAVE_FRACTION of the period of the lattice's
shortest surface wave, T_s = 2 sqrt(pi d0 / g), whatever the Courant number, nor above the celerity bound
c d0 / sqrt(g H0) (``numerics.celerity_courant``, H0 the initial water's height range)."""

from __future__ import annotations

import numpy as np
import pytest

from mps.kernels.kinds import FLUID
from mps.model import SURFACE_WAVE_FRACTION, MPSModel
from mps.options import NearField

D0 = 0.02


def _tank(**numerics) -> NearField:
    return NearField.model_validate({
        "duration_s": 0.01, "particle_spacing_m": D0,
        "domain": {"x_min_m": 0.0, "x_max_m": 0.2, "z_min_m": 0.0, "z_max_m": 0.3},
        "fluid_regions": [{"box_m": [0.0, 0.2, 0.0, 0.1]}],
        "walls": [{"box_m": [-0.1, 0.0, -0.1, 0.3]}, {"box_m": [0.2, 0.3, -0.1, 0.3]},
                  {"box_m": [-0.1, 0.3, -0.1, 0.0]}],
        "numerics": numerics,
    })


def test_default_courant_is_the_measured_one():
    assert _tank().numerics.courant == 0.4


@pytest.mark.parametrize("courant", [0.2, 0.4, 0.5])
def test_courant_sets_dt_for_fast_water(courant):
    m = MPSModel(_tank(courant=courant, dt_max_s=1.0))
    f = np.flatnonzero(m.particles.kind == FLUID)
    m.particles.vx[f[3]] = 2.0
    m.particles.vz[f[7]] = -3.0  # the fastest
    assert m._dt() == pytest.approx(courant * D0 / 3.0, rel=1e-12)


@pytest.mark.parametrize("courant", [0.2, 0.4, 0.5])
def test_surface_wave_bound_does_not_follow_the_courant_number(courant):
    """A huge dt_max is cut to 0.2 T_s (omega dt = 0.4 pi < 2 for the symplectic gravity-pressure update), not to
    alpha_dt T_s: at alpha_dt = 0.4 that would give omega dt = 2.5, unstable."""
    m = MPSModel(_tank(courant=courant, dt_max_s=10.0, celerity_courant=None))
    T_s = 2.0 * np.sqrt(np.pi * D0 / m.opt.fluid.gravity_m_s2)
    assert m.dt_max == pytest.approx(SURFACE_WAVE_FRACTION * T_s, rel=1e-12)
    assert m._dt() == pytest.approx(SURFACE_WAVE_FRACTION * T_s, rel=1e-12)  # water at rest
    assert 2 * np.pi / T_s * m.dt_max < 2.0


def test_celerity_bound_binds_deep_water_only():
    """dt_max <= c d0 / sqrt(g H0): here H0 = 5 rows of 0.02 m = 0.1 m, so 0.5 x 0.02 / sqrt(0.981) = 10.1 ms; a
    scene's smaller dt_max stays; null removes the bound (then the surface-wave bound, 32 ms, is what is left)."""
    g = 9.81
    m = MPSModel(_tank(dt_max_s=10.0))
    assert m.opt.numerics.celerity_courant == 0.5
    assert m.h0 == pytest.approx(0.1, rel=1e-12)
    assert m.dt_max == pytest.approx(0.5 * D0 / np.sqrt(g * 0.1), rel=1e-12)
    assert MPSModel(_tank(dt_max_s=10.0, celerity_courant=0.25)).dt_max == pytest.approx(
        0.25 * D0 / np.sqrt(g * 0.1), rel=1e-12)
    assert MPSModel(_tank(dt_max_s=1.0e-3)).dt_max == 1.0e-3
    T_s = 2.0 * np.sqrt(np.pi * D0 / g)
    assert MPSModel(_tank(dt_max_s=10.0, celerity_courant=None)).dt_max == pytest.approx(
        SURFACE_WAVE_FRACTION * T_s, rel=1e-12)


def test_courant_above_the_tested_range_is_refused():
    with pytest.raises(ValueError, match="courant"):
        _tank(courant=0.6)


def test_run_extremes_reach_probes_attributes():
    """The fastest fluid particle (at the start of a step: what set dt) and the shortest step, each with its time."""
    m = MPSModel(_tank(dt_max_s=1.0e-3))
    assert "min_dt_s" not in m.outputs()["probes.nc"].attrs  # no step yet: nothing to report
    f = np.flatnonzero(m.particles.kind == FLUID)
    m.step()
    m.step()
    m.particles.vz[f[-1]] = 40.0  # a fast particle at the start of step 3 (t = 2 ms): it sets that step
    t3 = m.t
    m.step()
    m.particles.vx[:] = 0.0  # slow again for step 4
    m.particles.vz[:] = 0.0
    m.step()
    a = m.outputs()["probes.nc"].attrs
    assert a["max_fluid_speed_m_s"] == pytest.approx(40.0) and a["max_fluid_speed_time_s"] == pytest.approx(t3)
    assert a["min_dt_s"] == pytest.approx(m.courant * D0 / a["max_fluid_speed_m_s"], rel=1e-12)
    assert a["min_dt_time_s"] == pytest.approx(t3)


def test_tension_floor_is_built_from_the_water_height():
    """pressure.tension_floor (mps/README.md "Spray and tension"): p >= -f rho g H0, H0 the initial water's height range
    (here 5 rows of 0.02 m: 0.1 m); not built with the clamp of negative pressures or when null."""
    m = MPSModel(_tank())
    assert m.p_floor == pytest.approx(-10.0 * 1000.0 * 9.81 * 0.1, rel=1e-9)
    m.step()
    a = m.outputs()["probes.nc"].attrs
    assert a["tension_floor_Pa"] == m.p_floor and a["tension_floor_hits"] == 0
    for pressure in ({"tension_floor": None}, {"clamp_negative": True}):
        opt = _tank().model_copy(update={"pressure": _tank().pressure.model_copy(update=pressure)})
        m = MPSModel(opt)
        assert m.p_floor is None
        m.step()
        assert "tension_floor_hits" not in m.outputs()["probes.nc"].attrs
