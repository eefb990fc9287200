"""The calibrated regular source (wavemaker.cancel_free_harmonic, boussinesq/calibration.py): what the scene check
refuses, and the harmonic split the calibration measures with (on a synthetic record with known parts)."""

import math
import types

import numpy as np
import pytest
import xarray as xr
from pydantic import ValidationError

from boussinesq import calibration, dispersion
from boussinesq.options import FarField


def far(h_at_source=0.5, period_s=2.0, equations="nwogu", dx_m=0.02, bathymetry=None, **wm):
    return FarField(duration_s=10.0, x_min_m=-30.0, x_max_m=40.0, dx_m=dx_m, equations=equations,
                    bathymetry=bathymetry or [[-30.0, h_at_source], [40.0, h_at_source]],
                    wavemaker=dict(type="regular", x_m=0.0, period_s=period_s, height_m=0.05,
                                   cancel_free_harmonic=True, **wm),
                    sponges=dict(left=dict(width_m=8.0), right=dict(width_m=8.0)))


def test_a_flat_dispersive_scene_is_accepted():
    assert far().wavemaker.cancel_free_harmonic


@pytest.mark.parametrize("kw, msg", [
    (dict(equations="nswe"), "wavemaker.cancel_free_harmonic: needs dispersive equations"),
    # kh = 0.16: the free and bound harmonics beat over ~120 wavelengths
    (dict(h_at_source=0.1, period_s=5.0, dx_m=0.05), "too shallow to tell them apart"),
    (dict(dx_m=0.3), "gives the second harmonic"),
    (dict(bathymetry=[[-30.0, 0.8], [-5.0, 0.8], [5.0, 0.4], [40.0, 0.4]]), "the depth under the source"),
])
def test_what_a_calibration_cannot_do_is_refused(kw, msg):
    with pytest.raises(ValidationError, match=msg):
        far(**kw)


def test_only_a_regular_source_takes_it():
    with pytest.raises(ValidationError, match="cancel_free_harmonic"):
        FarField(duration_s=10.0, x_min_m=-30.0, x_max_m=40.0, dx_m=0.02, bathymetry=[[-30.0, 0.5], [40.0, 0.5]],
                 wavemaker=dict(type="jonswap", x_m=0.0, tp_s=2.0, hs_m=0.05, cancel_free_harmonic=True))


def test_measure_splits_each_harmonic_into_its_bound_and_free_parts():
    """A synthetic record: first harmonic A, second = bound B (2 k1) + free C2 (k(2w)), third = bound + free C3,
    over the calibration's own gauges and window: measure returns A, C2, C3 and the crest-to-trough height."""
    h, T, g, eqs = 0.5, 2.0, 9.81, "nwogu"
    om = 2 * math.pi / T
    k1, k2, k3 = (dispersion.k_model(j * om, h, eqs, g) for j in (1, 2, 3))
    xg = np.linspace(3.0, 20.0, 60)
    t = np.arange(0.0, 40.0 + 1e-9, T / 40)
    A, B, C2, B3, C3 = 0.05 * np.exp(0.3j), 0.01 * np.exp(-0.2j), 0.013 * np.exp(1.1j), 0.002, 0.004 * np.exp(-2.0j)
    ph = om * t[None, :]
    x = xg[:, None]
    eta = (np.real(A * np.exp(1j * (ph - k1 * x))) + np.real(B * np.exp(1j * (2 * ph - 2 * k1 * x)))
           + np.real(C2 * np.exp(1j * (2 * ph - k2 * x))) + np.real(B3 * np.exp(1j * (3 * ph - 3 * k1 * x)))
           + np.real(C3 * np.exp(1j * (3 * ph - k3 * x))))
    ds = xr.Dataset({"eta": (("gauge", "time"), eta)}, coords={"time": t, "x": ("gauge", xg)})
    model = types.SimpleNamespace(outputs=lambda: {"probes.nc": ds})
    Z, height = calibration.measure(model, xg, om, h, eqs, g, 3)
    np.testing.assert_allclose(Z, [A, C2, C3], atol=1e-10)
    last = eta[:, -6 * 40 - 1:-1]  # the six whole periods before t = 40 s
    assert height == pytest.approx(np.ptp(last.reshape(len(xg), 6, 40), axis=2).mean(), rel=1e-12)


def test_the_beat_length_in_wavelengths():
    om = 2 * math.pi / 2.0
    k1 = dispersion.k_model(om, 0.5, "nwogu", 9.81)
    k2 = dispersion.k_model(2 * om, 0.5, "nwogu", 9.81)
    assert calibration.beat_wavelengths(om, 0.5, "nwogu", 9.81) == pytest.approx(k1 / abs(2 * k1 - k2))
    assert 1.0 < calibration.beat_wavelengths(om, 0.5, "nwogu", 9.81) < 2.0  # kh = 0.75: 1.5


def test_validate_and_a_sweeps_members_do_not_calibrate(tmp_path, monkeypatch, capsys):
    """The calibration's flat-bed runs take seconds to minutes: validate and a sweep's member checks build the
    model plain (each sweep member had been calibrated twice, at its check and in its run); run calibrates."""
    import yaml

    from boussinesq import calibration as cal
    from coupling.cli import main, pre_run_checks
    from coupling.scene import load_scene

    calls = []
    monkeypatch.setattr(cal, "calibrate_regular", lambda far: calls.append(far) or (_ for _ in ()).throw(
        RuntimeError("calibrated")))
    scene = dict(name="c", far_field=dict(duration_s=1.0, x_min_m=-30.0, x_max_m=40.0, dx_m=0.05,
                                          bathymetry=[[-30.0, 0.5], [40.0, 0.5]],
                                          wavemaker=dict(type="regular", x_m=0.0, period_s=2.0, height_m=0.05,
                                                         cancel_free_harmonic=True),
                                          sponges=dict(left=dict(width_m=8.0), right=dict(width_m=8.0))))
    p = tmp_path / "c.yaml"
    p.write_text(yaml.safe_dump(scene))
    assert main(["validate", str(p)]) == 0
    s, _ = load_scene(str(p))
    model, _, _ = pre_run_checks(s, str(p), calibrate=False)
    assert calls == [] and model.calibration is None
    with pytest.raises(RuntimeError, match="calibrated"):  # the run's own build calibrates
        pre_run_checks(s, str(p))
    assert len(calls) == 1


def test_a_calibration_run_that_diverges_is_refused_not_a_crash(monkeypatch):
    """A Diverged (a RuntimeError) from a flat-bed run had escaped the ValueError paths as a traceback about a run
    the user never asked for."""
    from boussinesq.errors import Diverged
    from boussinesq.model import BoussinesqModel

    def blow_up(self, t_end=None):
        raise Diverged("far field: non-finite eta at t = 1.0 s")

    monkeypatch.setattr(BoussinesqModel, "run", blow_up)
    with pytest.raises(ValueError, match="wavemaker.cancel_free_harmonic: the calibration's flat-bed run with the "
                                         "plain source diverged"):
        calibration.calibrate_regular(far())
