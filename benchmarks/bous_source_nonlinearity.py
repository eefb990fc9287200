"""How the far field's linear wave source behaves for nonlinear regular waves (the study behind validate's note on a
regular source's Ursell number, README "The far field").

The Wei-Kirby-Sun source makes a sinusoid.  A finite-height wave in shallow water carries a bound second harmonic,
and where the source switches the wave on it also sends a *free* second harmonic (wavenumber k(2 omega), not 2 k),
so the two beat and the wave height varies along the flume although the first harmonic keeps its target.  Flat bed
(default h = 0.5 m, T = 2 s: kh = 0.77), Nwogu equations, dx = 0.02 m, 37 gauges from 1 m + L/2 to 1 m + 5 L beyond
the source (the layout of tests/validation/test_bous_source_calibration.py); the last six whole periods.  For each
height it prints the crest-to-trough height over the gauges (min, mean, max, over the target), the first
harmonic's amplitude, and a least-squares split of the second harmonic over x into its bound (2 k) and free
(k(2 omega)) parts, against Stokes' second-order bound amplitude; with --cancel-free-harmonic also the calibrated
source's (wavemaker.cancel_free_harmonic, boussinesq/calibration.py).

usage: python benchmarks/bous_source_nonlinearity.py [--heights 0.02 0.04 ...] [--depth 0.5] [--period 2.0]
                                                     [--dx 0.02] [--cancel-free-harmonic]
(about 3 s of wall time per plain run after the compile; a calibration takes 5-6 such runs)
"""

import argparse

import numpy as np

from boussinesq import calibration, dispersion
from boussinesq.model import BoussinesqModel
from boussinesq.options import FarField
from coupling.formulas import wavenumber

DT_PER_PERIOD = 40  # gauge samples per period
N_GAUGES = 37


def _wavelength(h: float, T: float) -> float:
    return 2 * np.pi / dispersion.k_model(2 * np.pi / T, h, "nwogu", 9.81)


def far_field(height_m: float, h: float, T: float, dx: float, calibrated: bool) -> tuple[FarField, np.ndarray]:
    """Flat bed of depth h, source at x = 0, gauges from 1 m + L/2 to 1 m + 5 L (the layout of
    tests/validation/test_bous_source_calibration.py), sponges of 2.5 L at both ends."""
    L = _wavelength(h, T)
    xg = 0.5 * L + (4.5 * L / (N_GAUGES - 1)) * np.arange(N_GAUGES) + 1.0
    end = xg[-1] + 3 * L
    far = FarField(duration_s=xg[-1] / (0.5 * L / T) + 12 * T, x_min_m=-4 * L, x_max_m=end, dx_m=dx, cfl=0.45,
                   equations="nwogu", bathymetry=[[-4 * L, h], [end, h]],
                   wavemaker={"type": "regular", "x_m": 0.0, "period_s": T, "height_m": height_m,
                              "cancel_free_harmonic": calibrated},
                   sponges={"left": {"width_m": 2.5 * L}, "right": {"width_m": 2.5 * L}},
                   gauges=[{"name": f"g{i}", "x_m": float(x)} for i, x in enumerate(xg)],
                   gauge_interval_s=T / DT_PER_PERIOD)
    return far, xg


def measure(height_m: float, h: float, T: float, dx: float, calibrated: bool) -> dict:
    far, xg = far_field(height_m, h, T, dx, calibrated)
    m = BoussinesqModel.from_options(far)
    m.run()
    ds = m.outputs()["probes.nc"]
    t = ds.time.values
    t1 = T * np.floor(t[-1] / T + 1e-9)
    eta = ds.eta.values[:, (t >= t1 - 6 * T - 1e-9) & (t < t1 - 1e-9)]  # six whole periods
    n = eta.shape[1] // 6
    heights = np.ptp(eta[:, :6 * n].reshape(len(xg), 6, n), axis=2).mean(axis=1)
    F = np.fft.rfft(eta, axis=1) * 2.0 / eta.shape[1]
    k1 = float(wavenumber(2 * np.pi / T, h))
    k2 = float(wavenumber(4 * np.pi / T, h))
    A = np.column_stack([np.exp(-2j * k1 * xg), np.exp(-1j * k2 * xg)])  # cos(k x - w t) has FFT phase e^{-i k x}
    (bound, free), *_ = np.linalg.lstsq(A, F[:, 12], rcond=None)
    a = 0.5 * height_m
    s = np.tanh(k1 * h)
    return {"H": height_m, "ursell": calibration.ursell(height_m, 2 * np.pi / T, h, "nwogu", 9.81), "kh": k1 * h,
            "h_min": heights.min() / height_m, "h_mean": heights.mean() / height_m,
            "h_max": heights.max() / height_m, "a1": np.abs(F[:, 6]).mean() / a, "bound": abs(bound) / a,
            "free": abs(free) / a, "stokes": k1 * a * (3 - s ** 2) / (4 * s ** 3),
            "calibration": m.calibration.note() if m.calibration is not None else ""}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--heights", type=float, nargs="+", default=[0.02, 0.04, 0.06, 0.08, 0.1, 0.15, 0.2])
    ap.add_argument("--depth", type=float, default=0.5)
    ap.add_argument("--period", type=float, default=2.0)
    ap.add_argument("--dx", type=float, default=0.02)
    ap.add_argument("--cancel-free-harmonic", action="store_true",
                    help="also run each height with wavemaker.cancel_free_harmonic (boussinesq/calibration.py)")
    args = ap.parse_args()
    for H in args.heights:
        for cal in ((False, True) if args.cancel_free_harmonic else (False,)):
            try:
                r = measure(H, args.depth, args.period, args.dx, cal)
            except ValueError as exc:
                print(f"H={H:g} calibrated={cal}: refused: {exc}")
                continue
            print(f"H={r['H']:g} H/h={r['H'] / args.depth:.2f} kh={r['kh']:.2f} ursell={r['ursell']:.1f} "
                  f"calibrated={cal} height_over_target min={r['h_min']:.3f} mean={r['h_mean']:.3f} "
                  f"max={r['h_max']:.3f} first_harmonic={r['a1']:.3f} second_bound={r['bound']:.3f} "
                  f"(stokes {r['stokes']:.3f}) second_free={r['free']:.3f}"
                  + (f"; {r['calibration']}" if r["calibration"] else ""))


if __name__ == "__main__":
    main()
