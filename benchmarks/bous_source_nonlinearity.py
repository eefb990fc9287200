"""How the far field's linear wave source behaves for nonlinear regular waves (the study behind validate's note on a
regular source's Ursell number, README "The far field").

The Wei-Kirby-Sun source makes a sinusoid.  A finite-height wave in shallow water carries a bound second harmonic,
and where the source switches the wave on it also sends a *free* second harmonic (wavenumber k(2 omega), not 2 k),
so the two beat and the wave height varies along the flume although the first harmonic keeps its target.  Flat bed
h = 0.5 m, T = 2 s (kh = 0.75), Nwogu equations, dx = 0.02 m, 37 gauges every 0.5 m from 2 to 20 m beyond the
source; six periods from t = 28 s.  For each height it prints the crest-to-trough height over the gauges (min,
mean, max, over the target), the first harmonic's amplitude, and a least-squares split of the second harmonic over
x into its bound (2 k) and free (k(2 omega)) parts, against Stokes' second-order bound amplitude.

usage: python benchmarks/bous_source_nonlinearity.py [--heights 0.02 0.04 0.06 0.08 0.1 0.15 0.2]
(about 3 s of wall time per height after the compile)
"""

import argparse

import numpy as np

from boussinesq.model import BoussinesqModel
from boussinesq.options import FarField
from coupling.formulas import wavelength, wavenumber

H_DEPTH, PERIOD, DT_GAUGE = 0.5, 2.0, 0.02
X_GAUGES = 2.0 + 0.5 * np.arange(37)


def far_field(height_m: float) -> FarField:
    return FarField(duration_s=40.0, x_min_m=-30.0, x_max_m=40.0, dx_m=0.02, cfl=0.45, equations="nwogu",
                    bathymetry=[[-30.0, H_DEPTH], [40.0, H_DEPTH]],
                    wavemaker={"type": "regular", "x_m": 0.0, "period_s": PERIOD, "height_m": height_m},
                    sponges={"left": {"width_m": 8.0}, "right": {"width_m": 8.0}},
                    gauges=[{"name": f"g{i}", "x_m": float(x)} for i, x in enumerate(X_GAUGES)],
                    gauge_interval_s=DT_GAUGE)


def measure(height_m: float) -> dict:
    m = BoussinesqModel.from_options(far_field(height_m))
    m.run()
    ds = m.outputs()["probes.nc"]
    t = ds.time.values
    sel = (t >= 28.0) & (t < 40.0 - 1e-9)  # six whole periods
    eta, tt = ds.eta.values[:, sel], t[sel]
    heights = np.array([np.mean([np.ptp(e[(tt >= tt[0] + PERIOD * k) & (tt < tt[0] + PERIOD * (k + 1))])
                                 for k in range(6)]) for e in eta])
    F = np.fft.rfft(eta, axis=1) * 2.0 / eta.shape[1]
    f = np.fft.rfftfreq(eta.shape[1], DT_GAUGE)
    a1 = F[:, np.argmin(abs(f - 1.0 / PERIOD))]
    a2 = F[:, np.argmin(abs(f - 2.0 / PERIOD))]
    k1 = float(wavenumber(2 * np.pi / PERIOD, H_DEPTH))
    k2 = float(wavenumber(4 * np.pi / PERIOD, H_DEPTH))
    x = ds.x.values
    A = np.column_stack([np.exp(-2j * k1 * x), np.exp(-1j * k2 * x)])  # cos(k x - w t) has FFT phase e^{-i k x}
    (bound, free), *_ = np.linalg.lstsq(A, a2, rcond=None)
    a = 0.5 * height_m
    s = np.tanh(k1 * H_DEPTH)
    return {"H": height_m, "ursell": height_m * wavelength(PERIOD, H_DEPTH) ** 2 / H_DEPTH ** 3,
            "h_min": heights.min() / height_m, "h_mean": heights.mean() / height_m,
            "h_max": heights.max() / height_m, "a1": np.abs(a1).mean() / a, "bound": abs(bound) / a,
            "free": abs(free) / a, "stokes": k1 * a * (3 - s ** 2) / (4 * s ** 3)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--heights", type=float, nargs="+", default=[0.02, 0.04, 0.06, 0.08, 0.1, 0.15, 0.2])
    args = ap.parse_args()
    for H in args.heights:
        r = measure(H)
        print(f"H={r['H']:g} H/h={r['H'] / H_DEPTH:.2f} ursell={r['ursell']:.1f} height_over_target min={r['h_min']:.3f} "
              f"mean={r['h_mean']:.3f} max={r['h_max']:.3f} first_harmonic={r['a1']:.3f} "
              f"second_bound={r['bound']:.3f} (stokes {r['stokes']:.3f}) second_free={r['free']:.3f}")


if __name__ == "__main__":
    main()
