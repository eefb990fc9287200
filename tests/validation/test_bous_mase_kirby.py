"""Mase & Kirby (1992) run 2 (cases/mase_kirby_1992.yaml): irregular waves (fp = 1 Hz, Hm0 = 6.6 cm in 47 cm of
water) shoaling and breaking on a 1:20 beach, against the twelve lab gauges (tests/data/mase_kirby_1992).

The far field is driven by the lab's own offshore record (the 47 cm gauge), so each model gauge carries the lab
gauge's wave train shifted by the travel time.  Per gauge: the shift by cross-correlation (lag 0 ... 30 s, with the
correlation printed: how well the individual waves are reproduced), then over the same stretch of both records
(the model from t = 40 s on, ~740 s): Hm0 = 4 sqrt(m0) (``coupling.formulas.spectral_parameters``, all
frequencies), skewness and asymmetry (``boussinesq.validation.wave_shape``).

Target (no issue sets one; ours: an engineer's "within 10 %" of a measured sea state's height, which is what a toe
Hm0 fed to EurOtop needs; nothing in the model was tuned on this case): Hm0 within 10 % at every gauge, and the RMS
of the relative errors over the eleven gauges shoreward of the input within 10 %.

Measured with the case as it is (dx = 0.02 m, Kennedy breaking; ``pytest -s`` prints the table), 2026-12-24:
    Hm0 error -3.8 % at 47 cm (the gauge whose record drives the source: the record's 2 ... 10 Hz tail, 2 % of its
    variance, and its < 0.2 Hz part, 0.6 %, are not generated, and the 1.2 ... 2 Hz band loses ~10 % of its
    amplitude over the 5 m from the source), -6.7 ... -7.7 % from 35 to 15 cm, then -4.2 / -2.0 / +3.8 % at
    12.5 / 10 / 7.5 cm and +9.9 / +19.2 % at 5 / 2.5 cm (too little dissipation in the inner surf zone):
    RMS 0.086 over the eleven (met), worst 0.192 at 2.5 cm (missed: strict xfail below).  The waves are the lab's
    waves: correlation with the aligned lab record 0.979 at 47 cm, 0.88-0.93 over the shoaling gauges, 0.80 / 0.60 /
    0.42 at 10 / 5 / 2.5 cm, at a lag of 0.05 s (one sample) everywhere: the model's phase speed is right.
    Skewness follows the lab's from 0.14 to 0.64 (within 0.05) and runs high in the surf zone (1.15 against 0.93 at
    5 cm); asymmetry within 0.08 of the lab's down to 7.5 cm, -0.77 / -0.77 at 5 cm.
    Tonelli-Petti breaking instead (``-m long``): the same offshore, less in the inner surf zone (+8.6 / +11.0 % at
    5 / 2.5 cm): RMS 0.073 (met), worst 0.110 at 2.5 cm (missed by 1 %).
    The high-frequency loss is the spatial scheme's, not the limiter's or the time step's: an unlimited third-order
    (kappa = 1/3) reconstruction gave the same heights within 1 % (47 cm -4.6 %, shoaling -6.3 %), and Courant
    0.2 the same as 0.4 to 0.1 %.  It shrinks with dx: at dx = 0.04 m (FUNWAVE-TVD's set-up resolution, 10 cells
    per 2 Hz wavelength) the 47 cm gauge read -22 %, at 0.01 m -1.8 % (120 s runs, source 10 m before the gauge):
    resolve the spectrum's upper tail with >= 20 cells per wavelength.
Resolution (2026-12-24, ``flume-nest sweep cases/mase_kirby_1992.yaml --vary far_field.dx_m=0.04,0.02,0.01
--workers 1`` then ``flume-nest report DIR``; Hm0 of the whole records, not aligned windows), error at 47 / 35 ... 15
/ 10 / 7.5 / 5 / 2.5 cm:
    dx 0.04 m: -17 / -22 ... -26 / -26 / -21 / -19 / -9 %, RMS 0.229, 42 s of wall;
    dx 0.02 m: -3.7 / -6.4 ... -7.8 / -1.9 / +4.1 / +10.2 / +19.6 %, RMS 0.088, 116 s;
    dx 0.01 m: -0.6 / -2.3 ... -2.7 / +5.8 / +13.9 / +20.8 / +29.4 %, RMS 0.119, 391 s.
    So offshore the model converges onto the lab (within 3 % at 0.01 m), and what is left is Kennedy breaking
    dissipating too little in the inner surf zone (Hm0/h > 0.6).  At the case's dx = 0.02 m the numerical damping
    of the shoaling waves partly offsets it, which is why its RMS meets the target: the verdict at 0.02 m is not a
    converged one.  Not tuned here (Kennedy et al. 2000's own parameters are the defaults).
WENO5 (``far_field.reconstruction: weno5``, 2026-12-24, aligned windows as above; the kappa = 1/3 MUSCL above
damps as dx^3 like the default, WENO5 as dx^5: tests/convergence/test_bous_wave_damping.py): at dx = 0.02 m the
converged picture without the 0.01 m grid, in 194 s: -0.1 % at 47 cm, -1.4 ... -2.0 % over the shoaling gauges,
then +3.3 / +6.8 / +14.8 / +21.8 / +29.6 % at 12.5 / 10 / 7.5 / 5 / 2.5 cm with Kennedy breaking: RMS 0.122, worst
0.296 (both missed: the breaking model's error, no longer offset); at dx = 0.04 m RMS 0.116, worst 0.324 (62 s).
With Tonelli-Petti breaking (``-m long`` below) the best of the runs: the same offshore, +6.9 / +12.5 / +10.6 /
+10.2 % at 10 / 7.5 / 5 / 2.5 cm, RMS 0.064 (met), worst 0.125 at 7.5 cm (missed), 172 s.  The case keeps MUSCL and
Kennedy (the harbour's breaking model); for a surf zone, WENO5 with Tonelli-Petti is the measured best.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from boussinesq import validation as V
from boussinesq.model import BoussinesqModel
from boussinesq.options import FarField
from coupling.formulas import spectral_parameters

HERE = Path(__file__).parent
CASE = HERE.parents[1] / "cases" / "mase_kirby_1992.yaml"
DATA = HERE.parent / "data" / "mase_kirby_1992"
DT = 0.05          # s, the lab's sampling (and the case's gauge interval)
T_SKIP = 40.0      # s of the model record left out: ramp and travel
MAX_LAG = 5.0      # s
TARGET = 0.10
#: measured (module docstring), the regression guards' reference: (RMS over the 11 gauges, worst)
MEASURED = {"kennedy": (0.086, 0.192), "tonelli_petti": (0.073, 0.110), "tonelli_petti_weno5": (0.064, 0.125)}
GUARD = 0.02


def run(breaking: dict | None = None, **options) -> list[dict]:
    d = yaml.safe_load(CASE.read_text())["far_field"]
    if breaking is not None:
        d["breaking"] = breaking
    d.update(options)
    d["wavemaker"]["eta_file"] = str(CASE.parent / d["wavemaker"]["eta_file"])
    d.pop("output_interval_s", None)
    with pytest.warns(UserWarning, match="beyond the nwogu validity"):  # the 2 Hz top of the band (case header)
        opt = FarField(**d)
    m = BoussinesqModel.from_options(opt)
    m.run()
    ds = m.outputs()["probes.nc"]
    assert np.allclose(np.diff(ds.time.values), DT, atol=1e-9)
    rows = []
    for g in opt.gauges:
        model = ds.eta.sel(gauge=g.name).values
        lab = np.loadtxt(DATA / f"r2d{g.name[1:]}.dat.gz") / 100.0  # cm -> m
        lag, corr = V.record_lag(model[int(T_SKIP / DT):], lab[int(T_SKIP / DT):], DT, MAX_LAG)
        mw, lw = V.aligned_windows(model, lab, DT, lag, T_SKIP)
        rows.append({"gauge": g.name, "h_cm": int(g.name[1:]) / 10, "lag": lag, "corr": corr, "n": mw.size,
                     "hm0_lab": spectral_parameters(lw, DT).Hm0_m, "hm0": spectral_parameters(mw, DT).Hm0_m,
                     "shape_lab": V.wave_shape(lw), "shape": V.wave_shape(mw)})
    print(f"\nMase-Kirby run 2, breaking {opt.breaking.type} {options or ''}: h[cm]  Hm0 lab  model [cm]  error   skewness lab model"
          "   asymmetry lab model   lag [s]  correlation")
    for r in rows:
        print(f"  {r['h_cm']:5.1f}  {100 * r['hm0_lab']:6.2f} {100 * r['hm0']:6.2f}  {100 * (r['hm0'] / r['hm0_lab'] - 1):+6.1f} %"
              f"   {r['shape_lab'][0]:+.2f} {r['shape'][0]:+.2f}   {r['shape_lab'][1]:+.2f} {r['shape'][1]:+.2f}"
              f"   {r['lag']:5.2f}  {r['corr']:.3f}")
    return rows


def errors(rows) -> np.ndarray:
    return np.array([r["hm0"] / r["hm0_lab"] - 1 for r in rows])


@pytest.fixture(scope="module")
def kennedy():
    return run()


def _scores(rows):
    e = errors(rows)[1:]  # the eleven gauges shoreward of the input
    rms, worst = float(np.sqrt(np.mean(e ** 2))), float(np.abs(errors(rows)).max())
    print(f"Hm0 error: RMS over the 11 gauges {rms:.3f}, worst (all 12) {worst:.3f}")
    return rms, worst


def test_hm0_rms_within_target(kennedy):
    rms, worst = _scores(kennedy)
    assert rms <= TARGET
    assert rms <= MEASURED["kennedy"][0] + GUARD and worst <= MEASURED["kennedy"][1] + GUARD  # regression guard


@pytest.mark.xfail(strict=True, raises=AssertionError, reason="missed: Kennedy breaking over-predicts Hm0 by 19 % at h = 2.5 cm "
                                                             "and 10 % at 5 cm (the inner surf zone; module docstring)")
def test_hm0_every_gauge_within_target(kennedy):
    assert np.abs(errors(kennedy)).max() <= TARGET


def test_waves_are_the_lab_waves(kennedy):
    """The model reproduces the individual waves, not only the statistics: the correlation with the lab record stays
    high to the breaker zone at no lag (the phase speed is right); skewness rises shoreward with the lab's."""
    corr = np.array([r["corr"] for r in kennedy])
    lag = np.array([r["lag"] for r in kennedy])
    sk_lab = np.array([r["shape_lab"][0] for r in kennedy])
    sk = np.array([r["shape"][0] for r in kennedy])
    assert corr[0] > 0.9 and corr[:7].min() > 0.8  # 47 ... 15 cm
    assert np.abs(lag[:7]).max() <= 0.1
    assert np.all(np.abs(sk[:7] - sk_lab[:7]) < 0.2)
    assert sk[8] > sk[0] + 0.4 and sk_lab[8] > sk_lab[0] + 0.4


@pytest.fixture(scope="module")
def tonelli_petti():
    return run({"type": "tonelli_petti"})


@pytest.mark.long
def test_tonelli_petti_breaking_rms(tonelli_petti):
    rms, worst = _scores(tonelli_petti)
    assert rms <= TARGET
    assert rms <= MEASURED["tonelli_petti"][0] + GUARD and worst <= MEASURED["tonelli_petti"][1] + GUARD


@pytest.mark.long
def test_tonelli_petti_breaking_every_gauge(tonelli_petti):
    """Met since 2026-12-25 (a strict xfail before: +11 % at h = 2.5 cm): with the time-series source's sponge tuned
    to the record's peak period instead of 1 / f_min_hz (boussinesq.options.TimeSeriesWaves.peak_period), RMS 0.074,
    worst 0.099 -- on the 10 % edge (``python -m pytest -m long -n0 -s tests/validation/test_bous_mase_kirby.py -k
    tonelli_petti_breaking``)."""
    assert np.abs(errors(tonelli_petti)).max() <= TARGET


@pytest.mark.long
def test_tonelli_petti_weno5_rms():
    """WENO5 face states with Tonelli-Petti breaking (module docstring): RMS within the target, at its measured
    level; every gauge within 10 % is not met (worst +12.5 % at 7.5 cm)."""
    rms, worst = _scores(run({"type": "tonelli_petti"}, reconstruction="weno5"))
    assert rms <= TARGET
    ref = MEASURED["tonelli_petti_weno5"]
    assert rms <= ref[0] + GUARD and worst <= ref[1] + GUARD
