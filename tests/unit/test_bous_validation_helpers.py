"""The irregular-wave comparison helpers of boussinesq.validation (used by the Mase-Kirby validation)."""

import math

import numpy as np
import pytest

from boussinesq import validation as V


def _train(n=4000, dt=0.05, seed=3):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * dt
    f = rng.uniform(0.5, 1.5, 40)
    ph = rng.uniform(0, 2 * math.pi, 40)
    return t, np.sum(0.01 * np.sin(2 * math.pi * f[:, None] * t[None, :] + ph[:, None]), axis=0)


@pytest.mark.parametrize("shift", [-7, 0, 12])
def test_record_lag_finds_the_shift(shift):
    t, e = _train()
    dt = 0.05
    model = np.roll(e, shift)  # model(t + lag) = lab(t) with lag = shift dt
    lag, r = V.record_lag(model, e, dt, 2.0)
    assert lag == pytest.approx(shift * dt)
    assert r > 0.99
    mw, lw = V.aligned_windows(model, e, dt, lag, 5.0)
    assert mw.size == lw.size and mw.size > 3000
    assert np.allclose(mw[:3000], lw[:3000])


def test_aligned_windows_refuses_a_skip_shorter_than_the_lag():
    _, e = _train()
    with pytest.raises(ValueError, match="shorter than the lag"):
        V.aligned_windows(e, e, 0.05, 1.0, 0.5)


def test_wave_shape_signs():
    t = np.arange(0, 200, 0.01)
    w = 2 * math.pi
    stokes = np.cos(w * t) + 0.2 * np.cos(2 * w * t)  # peaked crests: skewness > 0, symmetric front and back
    sk, asym = V.wave_shape(stokes)
    assert sk > 0.2 and abs(asym) < 1e-3
    pitched = np.cos(w * t) + 0.2 * np.cos(2 * w * t + math.pi / 2)  # a sawtooth-like tilt, front steeper: asym < 0
    assert V.wave_shape(pitched)[1] < -0.2
    assert V.wave_shape(np.sin(w * t)) == pytest.approx((0.0, 0.0), abs=1e-6)
