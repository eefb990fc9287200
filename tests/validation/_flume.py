"""Shared pieces of the MPS wavemaker validations (test_mps_piston_biesel.py, test_mps_absorption.py).

* :func:`piston_stroke` writes a one-layer ``stroke.nc`` in the coupler's contract (README / coupling.stroke):
  X(t) = (S/2) sin(omega t) r(t), V = dX/dt *exactly* (analytic derivative, ramp included), eta_target = the
  linear progressive target elevation at the paddle (H/2) cos(omega t) r(t) with H = S (H/S)_Biesel
  (for X = (S/2) sin(omega t) the progressive wave is eta = (H/2) cos(omega t - k x), in phase with the paddle
  velocity; check: the long-wave limit eta = (h/c) V).
  r(t) is a C1 envelope: cosine ramp up over ``ramp_periods`` periods, optionally a plateau of
  ``plateau_periods`` and a cosine ramp down over ``ramp_periods`` (the paddle then stands at X = 0).
* :func:`flume` builds the near-field options of a flat flume (depth h, spacing d0) with the paddle at x = 0
  and either a 1/``slope`` beach (toe at ``x_toe``) or a vertical wall at ``x_toe``.
* :func:`run` steps an MPSModel to its end and returns the probes, the step count and the wall time.
* :func:`fit_height` least-squares fit of  eta = A cos(omega t) + B sin(omega t) + C  over a window:
  H = 2 sqrt(A^2 + B^2) (the first harmonic; the periodogram of a whole number of periods gives the same).
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass

import numpy as np
import xarray as xr

from coupling.formulas import biesel_piston, wavenumber
from mps.model import MPSModel
from mps.options import NearField

G = 9.81


@dataclass(frozen=True)
class Wave:
    """A linear regular wave fixed by kh and the depth."""

    kh: float
    h: float

    @property
    def k(self) -> float:
        return self.kh / self.h

    @property
    def omega(self) -> float:
        return float(np.sqrt(G * self.k * np.tanh(self.kh)))

    @property
    def T(self) -> float:
        return 2 * np.pi / self.omega

    @property
    def L(self) -> float:
        return 2 * np.pi / self.k

    @property
    def cg(self) -> float:
        return 0.5 * (1 + 2 * self.kh / np.sinh(2 * self.kh)) * self.omega / self.k

    @property
    def HS(self) -> float:
        return float(biesel_piston(self.kh))

    def check(self) -> None:
        assert abs(wavenumber(self.omega, self.h, G) - self.k) < 1e-9 * self.k


def envelope(t, T: float, ramp_periods: float, plateau_periods: float | None):
    """r(t) and dr/dt: cosine ramp up over ramp_periods*T; with a plateau, ramp down after it (then 0)."""
    t = np.asarray(t, float)
    tr = ramp_periods * T
    up = np.clip(t / tr, 0, 1)
    r = 0.5 * (1 - np.cos(np.pi * up))
    dr = np.where((t > 0) & (t < tr), 0.5 * np.pi / tr * np.sin(np.pi * up), 0.0)
    if plateau_periods is not None:
        t1 = tr + plateau_periods * T
        dn = np.clip((t - t1) / tr, 0, 1)
        r = r * 0.5 * (1 + np.cos(np.pi * dn))
        dr = np.where(t <= t1, dr, np.where(t < t1 + tr, -0.5 * np.pi / tr * np.sin(np.pi * dn), 0.0))
    return r, dr


def piston_stroke(path, wave: Wave, S: float, duration_s: float, ramp_periods: float = 2.0,
                  plateau_periods: float | None = None, samples_per_period: int = 200) -> xr.Dataset:
    """Write a one-layer piston stroke.nc (contract of coupling.stroke) and return it."""
    w = wave.omega
    n = int(np.ceil(duration_s / wave.T * samples_per_period)) + 2
    t = np.linspace(0.0, n * wave.T / samples_per_period, n + 1)
    r, dr = envelope(t, wave.T, ramp_periods, plateau_periods)
    X = 0.5 * S * np.sin(w * t) * r
    V = 0.5 * S * (w * np.cos(w * t) * r + np.sin(w * t) * dr)
    eta = 0.5 * S * wave.HS * np.cos(w * t) * r
    ds = xr.Dataset(
        {"z_layer": ("layer", [-0.5 * wave.h], {"units": "m", "long_name": "layer centre above SWL"}),
         "X": (("time", "layer"), X[:, None], {"units": "m", "long_name": "paddle displacement"}),
         "V": (("time", "layer"), V[:, None], {"units": "m s-1", "long_name": "paddle velocity"}),
         "eta_target": ("time", eta, {"units": "m", "long_name": "target elevation at the paddle"})},
        coords={"time": ("time", t, {"units": "s"})},
        attrs={"kind": "piston", "h": wave.h, "x_section": 0.0})
    ds.to_netcdf(path)
    return ds


def flume(wave: Wave, d0: float, duration_s: float, stroke_file, gauges_m, x_toe: float,
          slope: float | None = 10.0, absorption: bool = False, stroke_room_m: float = 0.1,
          probe_interval_s: float | None = None, dt_max_s: float = 1e-3, column_gauges: bool = False) -> NearField:
    """Flat flume, depth h, paddle face at x = 0, then a 1/slope beach from x_toe (or a vertical wall at
    x_toe when ``slope`` is None).  Gauges g0, g1, ... at ``gauges_m`` (surface method); with ``column_gauges``
    also c0, c1, ... at the same x (``method: column``, mps/probes.ColumnGauge)."""
    h = wave.h
    top = 2.0 * h  # walls reach well above the crests
    thick = 6 * d0  # solid thickness > r_e + dummy rows
    back = stroke_room_m
    if slope is None:
        x_end = x_toe
        fluid = [dict(box_m=[0.0, x_end, 0.0, h])]
        walls = [dict(box_m=[-back - thick, x_end + thick, -thick, 0.0]),
                 dict(box_m=[x_end, x_end + thick, 0.0, top])]
    else:
        x_shore = x_toe + slope * h
        x_end = x_toe + slope * (1.4 * h)  # room for the run-up
        fluid = [dict(box_m=[0.0, x_shore, 0.0, h])]
        walls = [dict(box_m=[-back - thick, x_end + thick, -thick, 0.0]),
                 dict(polygon_m=[[x_toe, 0.0], [x_end, 1.4 * h], [x_end + thick, 1.4 * h],
                                 [x_end + thick, 0.0]])]
    opt = dict(
        duration_s=duration_s, particle_spacing_m=d0,
        domain=dict(x_min_m=-back - thick, x_max_m=x_end + thick, z_min_m=-thick, z_max_m=top + h),
        fluid_regions=fluid, walls=walls,
        wavemaker=dict(region=dict(box_m=[-thick, 0.0, 0.0, top]), still_water_level_m=h,
                       max_back_m=back, max_forward_m=back, stroke_file=str(stroke_file),
                       absorption=absorption),
        numerics=dict(dt_max_s=dt_max_s),
        # spray thrown above the walls (MPS particles jetting up a vertical wall) leaves through an outflow
        # instead of escaping the domain and stopping the run; the count is in probes.nc attrs
        outflows=[dict(name="spray", region=dict(box_m=[-back - thick, x_end + thick, top, top + h]))],
        probes=[dict(kind="gauge", name=f"g{j}", x_m=float(x), still_water_level_m=h)
                for j, x in enumerate(gauges_m)]
        + [dict(kind="gauge", name=f"c{j}", x_m=float(x), still_water_level_m=h, method="column")
           for j, x in enumerate(gauges_m) if column_gauges],
        probe_interval_s=probe_interval_s or wave.T / 40)
    return NearField.model_validate(opt)


def run(opt: NearField):
    """Step the model to its end; (probes dataset, steps, wall seconds, model)."""
    t0 = _time.perf_counter()
    m = MPSModel(opt)
    while m.t < m.t_end - 1e-12:
        m.step()
    return m.probes_dataset(), m.step_count, _time.perf_counter() - t0, m


def fit_height(t, eta, omega: float, t0: float, t1: float) -> float:
    """First-harmonic height 2 sqrt(A^2 + B^2) of eta = A cos wt + B sin wt + C fitted over t0 <= t < t1."""
    t = np.asarray(t, float)
    m = (t >= t0) & (t < t1)
    if m.sum() < 8:
        raise ValueError(f"fit window {t0:.3f} … {t1:.3f} s holds {m.sum()} samples")
    A = np.stack([np.cos(omega * t[m]), np.sin(omega * t[m]), np.ones(m.sum())], axis=1)
    c, *_ = np.linalg.lstsq(A, np.asarray(eta, float)[m], rcond=None)
    return float(2 * np.hypot(c[0], c[1]))
