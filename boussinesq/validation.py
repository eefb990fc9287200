"""Comparison of far-field gauge records with laboratory windows (Beji-Battjes / Luth bar, Hansen-Svendsen,
Mase-Kirby).

Scores (issue 3):
* ONE global time offset tau for all gauges together: minimises sum_g sum_j (eta_model(t_j + tau) - eta_lab_j)^2
  over tau in [t_min, t_max] (a coarse scan at dt/20 then a bounded scalar refinement);
* per gauge: normalised RMS error  rms(eta_model - eta_lab) / rms(eta_lab);
* per gauge: harmonic amplitudes 1..3 of the lab window and of the model over the same window (least squares
  fit of mean + sum_n a_n cos(n omega t) + b_n sin(n omega t)).

Irregular waves (Mase & Kirby 1992): a model gauge and the lab gauge at the same depth carry the same wave train
(the wavemaker is driven by the lab's offshore record), shifted by the travel time: :func:`record_lag` finds the
shift by cross-correlation, :func:`aligned_windows` cuts the same stretch of both, and :func:`wave_shape` gives
the skewness and asymmetry of a record.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
from scipy.optimize import minimize_scalar

#: FUNWAVE file name x (model frame, +20 m) -> flume x [m] (PROVENANCE of beji_battjes_luth_bar)
LUTH_GAUGES = {"22m": 2.0, "24m": 4.0, "30.5m": 10.5, "32.5m": 12.5, "33.5m": 13.5, "34.5m": 14.5,
               "35.7m": 15.7, "37.3m": 17.3, "39.0m": 19.0, "41m": 21.0}
LUTH_NUMBER = {2.0: 1, 4.0: 3, 10.5: 4, 12.5: 5, 13.5: 6, 14.5: 7, 15.7: 8, 17.3: 9, 19.0: 10, 21.0: 11}


def load_luth(case_dir: Path) -> dict[float, tuple[np.ndarray, np.ndarray]]:
    """{flume x [m]: (t [s], eta [m])} of one case folder (Exp_<x>m.txt files)."""
    out = {}
    for p in sorted(Path(case_dir).glob("Exp_*m.txt")):
        key = re.match(r"Exp_(.*m)\.txt", p.name).group(1)
        a = np.loadtxt(p)
        out[LUTH_GAUGES[key]] = (a[:, 0], a[:, 1])
    return out


def best_offset(model_t, model_eta: dict, lab: dict, t_range: tuple[float, float], period: float) -> float:
    """The one time offset tau (model time = lab time + tau) that minimises the summed squared error."""
    keys = list(lab)

    def cost(tau):
        s = 0.0
        for k in keys:
            t, e = lab[k]
            s += float(np.sum((np.interp(t + tau, model_t, model_eta[k]) - e) ** 2))
        return s

    scan = np.arange(t_range[0], t_range[1], period / 200.0)
    c = np.array([cost(x) for x in scan])
    j = int(np.argmin(c))
    res = minimize_scalar(cost, bounds=(scan[max(j - 1, 0)], scan[min(j + 1, len(scan) - 1)]), method="bounded",
                          options={"xatol": 1e-6})
    return float(res.x)


def harmonics(t, eta, period, n=3) -> np.ndarray:
    """Amplitudes of harmonics 1..n by least squares on the window."""
    om = 2 * math.pi / period
    cols = [np.ones_like(t)]
    for j in range(1, n + 1):
        cols += [np.cos(j * om * t), np.sin(j * om * t)]
    A = np.stack(cols, axis=1)
    c, *_ = np.linalg.lstsq(A, eta, rcond=None)
    return np.hypot(c[1::2], c[2::2])


def score(model_t, model_eta: dict, lab: dict, t_range, period):
    """tau, {x: nrms}, {x: (lab harmonics, model harmonics)}."""
    tau = best_offset(model_t, model_eta, lab, t_range, period)
    nrms, harm = {}, {}
    for k, (t, e) in lab.items():
        m = np.interp(t + tau, model_t, model_eta[k])
        nrms[k] = float(np.sqrt(np.mean((m - e) ** 2)) / np.sqrt(np.mean(e**2)))
        harm[k] = (harmonics(t, e, period), harmonics(t, m, period))
    return tau, nrms, harm


def record_lag(model: np.ndarray, lab: np.ndarray, dt: float, max_lag_s: float) -> tuple[float, float]:
    """(lag [s], correlation) of the shift |lag| <= max_lag_s that maximises the correlation of model(t + lag)
    with lab(t), both sampled every dt from the same origin (means removed; lag to the sample)."""
    a = np.asarray(model, float) - np.mean(model)
    b = np.asarray(lab, float) - np.mean(lab)
    best = (0.0, -np.inf)
    m = int(round(max_lag_s / dt))
    for k in range(-m, m + 1):
        x, y = (a[k:], b) if k >= 0 else (a, b[-k:])
        n = min(x.size, y.size)
        if n < 16:
            continue
        x, y = x[:n], y[:n]
        r = float(np.dot(x, y) / np.sqrt(np.dot(x, x) * np.dot(y, y)))
        if r > best[1]:
            best = (k * dt, r)
    return best


def aligned_windows(model: np.ndarray, lab: np.ndarray, dt: float, lag_s: float, t_skip_s: float):
    """The model record from t_skip_s on and the lab record over the same stretch of the wave train (lab time =
    model time - lag), both cut to the length they share."""
    k = int(round(lag_s / dt))
    i0 = int(round(t_skip_s / dt))
    j0 = i0 - k
    if j0 < 0:
        raise ValueError("t_skip_s is shorter than the lag")
    if j0 >= len(lab) or i0 >= len(model):
        raise ValueError("t_skip_s leaves no overlap")
    n = min(len(model) - i0, len(lab) - j0)
    return np.asarray(model[i0:i0 + n], float), np.asarray(lab[j0:j0 + n], float)


def wave_shape(eta: np.ndarray) -> tuple[float, float]:
    """(skewness, asymmetry) of an elevation record: <e^3>/<e^2>^(3/2) and the same of its Hilbert transform
    (Kennedy et al. 2000's measures: skewness > 0 for peaked crests, asymmetry < 0 for fronts steeper than backs),
    mean removed."""
    from scipy.signal import hilbert

    e = np.asarray(eta, float) - np.mean(eta)
    m2 = float(np.mean(e * e))
    hx = np.imag(hilbert(e))
    return float(np.mean(e ** 3)) / m2 ** 1.5, float(np.mean(hx ** 3)) / m2 ** 1.5
