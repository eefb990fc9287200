"""The calibrated regular source (far_field.wavemaker.cancel_free_harmonic, boussinesq/calibration.py) makes a wave
of steady height along a flat flume where the plain linear source's height beats.

Flat bed h = 0.5 m, T = 2 s (kh = 0.77), H = 0.1 m (Ursell 13), Nwogu, dx = 0.02 m; 37 gauges from 0.5 to 5
wavelengths beyond the source, six whole periods.  Measured (2026-12-25): plain 0.942-1.156 of H (mean 1.097),
calibrated 0.991-1.012 (mean 1.002) after 5 flat-bed runs.  The plain source's beat is asserted too, so that the
test shows the calibration doing the work.  ~40 s on one core (the calibration's five runs)."""

import math
import warnings

import numpy as np
import pytest

from boussinesq import dispersion
from boussinesq.model import BoussinesqModel
from boussinesq.options import FarField

H_DEPTH, PERIOD = 0.5, 2.0
#: calibrated: every gauge's height within this share of H (measured 0.8 %), the mean within MEAN_TOL (0.2 %)
STEADY_TOL = 0.025
MEAN_TOL = 0.01
#: plain: the height's spread along the flume at least this (measured 0.214 of H)
PLAIN_SPREAD = 0.12


def _heights(height_m: float, calibrated: bool):
    L = 2 * math.pi / dispersion.k_model(2 * math.pi / PERIOD, H_DEPTH, "nwogu", 9.81)
    xg = 0.5 * L + (4.5 * L / 36) * np.arange(37) + 1.0
    end = xg[-1] + 3 * L
    far = FarField(duration_s=xg[-1] / (0.5 * L / PERIOD) + 12 * PERIOD, x_min_m=-4 * L, x_max_m=end, dx_m=0.02,
                   cfl=0.45, equations="nwogu", bathymetry=[[-4 * L, H_DEPTH], [end, H_DEPTH]],
                   wavemaker={"type": "regular", "x_m": 0.0, "period_s": PERIOD, "height_m": height_m,
                              "cancel_free_harmonic": calibrated},
                   sponges={"left": {"width_m": 2.5 * L}, "right": {"width_m": 2.5 * L}},
                   gauges=[{"name": f"g{i}", "x_m": float(x)} for i, x in enumerate(xg)],
                   gauge_interval_s=PERIOD / 40)
    m = BoussinesqModel.from_options(far)
    m.run()
    ds = m.outputs()["probes.nc"]
    t = ds.time.values
    t1 = PERIOD * np.floor(t[-1] / PERIOD + 1e-9)
    e = ds.eta.values[:, (t >= t1 - 6 * PERIOD - 1e-9) & (t < t1 - 1e-9)]
    n = e.shape[1] // 6
    return np.ptp(e[:, :6 * n].reshape(len(xg), 6, n), axis=2).mean(axis=1) / height_m, ds.attrs


def test_the_plain_source_beats_and_the_calibrated_one_holds_its_height():
    plain, attrs = _heights(0.1, False)
    print(f"\nplain source: height / H {plain.min():.3f}-{plain.max():.3f}, mean {plain.mean():.3f}")
    assert plain.max() - plain.min() > PLAIN_SPREAD
    assert "source_calibration" not in attrs
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a calibration that did not converge warns: not here
        cal, attrs = _heights(0.1, True)
    print(f"calibrated: height / H {cal.min():.3f}-{cal.max():.3f}, mean {cal.mean():.3f}; {attrs['source_calibration']}")
    assert np.all(np.abs(cal - 1.0) < STEADY_TOL)
    assert abs(cal.mean() - 1.0) < MEAN_TOL
    assert attrs["source_calibration"].startswith("calibrated in ") and "(converged)" in attrs["source_calibration"]


@pytest.mark.long
def test_a_wave_too_nonlinear_for_the_calibration_is_refused():
    """H = 0.2 m (Ursell 26): the best of six runs left a free harmonic of 0.05 H/2 and the height 0.85 H."""
    with pytest.raises(ValueError, match="wavemaker.cancel_free_harmonic: the calibration did not converge"):
        _heights(0.2, True)
