"""Recording and CF netCDF datasets of the far field: farfield.nc, probes.nc, sections.nc.

Sampling: every stream has a fixed interval; a sample at time t_s inside a step (t, t + dt] is the linear
interpolation in time of the states before and after the step (and linear in x between cell centres).
Sections: ``section_interval_s`` (default T/40 of the shortest wavemaker period, or 0.02 s without a
wavemaker); gauges: ``gauge_interval_s`` (default = the section interval); farfield.nc: ``output_interval_s``.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from .kernels.fv import NG


def _attrs(units, long_name, standard_name=None, **kw):
    a = {"units": units, "long_name": long_name}
    if standard_name:
        a["standard_name"] = standard_name
    a.update(kw)
    return a


class _Probes:
    """Values (eta, u_a, u_xx, (h u)_xx, U) at fixed x by linear interpolation between cell centres."""

    def __init__(self, model, xs):
        gr = model.grid
        self.model = model
        loc = [gr.locate(x) for x in xs]
        self.i = np.array([l[0] for l in loc], dtype=np.int64)
        self.w = np.array([l[1] for l in loc])
        self.x = np.asarray(xs, dtype=float)
        i = self.i
        self.h = (1 - self.w) * gr.h[i] + self.w * gr.h[i + 1]

    def values(self, eta, u):
        m = self.model
        gr = m.grid
        i, w, dx = self.i, self.w, gr.dx
        hu = gr.h * u

        def at(j):
            uxx = (u[j + 1] - 2 * u[j] + u[j - 1]) / dx**2
            huxx = (hu[j + 1] - 2 * hu[j] + hu[j - 1]) / dx**2
            return eta[j], u[j], uxx, huxx

        a = at(i)
        b = at(i + 1)
        e, ua, sxx, txx = [(1 - w) * p + w * q for p, q in zip(a, b)]
        if m.dispersive:
            z = gr.za_ratio * self.h
            hh = self.h
            if m.fnl:  # Shi et al. (2012) eq. 4
                U = ua + (0.5 * z**2 - (hh**2 - hh * e + e**2) / 6) * sxx + (z + 0.5 * (hh - e)) * txx
            else:
                U = ua + (0.5 * z**2 - hh**2 / 6) * sxx + (z + 0.5 * hh) * txx
            if m.masked:  # breaking or shoreline cells carry u = P/H (nswe): depth-uniform, already U
                nswe = (m.brk[i - NG] > 0) | (m.brk[i + 1 - NG] > 0)
                U = np.where(nswe, ua, U)
                sxx = np.where(nswe, 0.0, sxx)
                txx = np.where(nswe, 0.0, txx)
        else:
            U = ua
            sxx = np.zeros_like(sxx)
            txx = np.zeros_like(txx)
        return np.stack([e, ua, sxx, txx, U])


class _Stream:
    def __init__(self, interval, fn):
        self.dt = float(interval)
        self.k = 0
        self.fn = fn
        self.times = []
        self.data = []

    def sample(self, t_old, dt, old, new):
        t_new = t_old + dt
        while self.k * self.dt <= t_new + 1e-9 * self.dt:
            ts = self.k * self.dt
            w = min(max((ts - t_old) / dt, 0.0), 1.0)
            a = self.fn(*old)
            b = self.fn(*new)
            self.times.append(ts)
            self.data.append((1 - w) * a + w * b)
            self.k += 1


def section_interval(opt) -> float:
    """The sections.nc sampling interval [s] of far-field options ``opt``: ``section_interval_s``, else T/40 of the
    shortest wavemaker period, else 0.02 s.  Samples fall at k times it, up to duration_s: the record may end up to
    one interval before the run (coupling.pipeline.check_nest asks the nest's window to fit that)."""
    per = opt.periods()
    return opt.section_interval_s or (min(per) / 40 if per else 0.02)


class Recorder:
    def __init__(self, model):
        self.m = model
        opt = model.opt
        sec_dt = section_interval(opt)
        gau_dt = opt.gauge_interval_s or sec_dt
        self.streams = {}
        if opt.gauges:
            self.gp = _Probes(model, [g.x_m for g in opt.gauges])
            self.streams["gauges"] = _Stream(gau_dt, self.gp.values)
        if opt.sections:
            self.sp = _Probes(model, [s.x_m for s in opt.sections])
            self.streams["sections"] = _Stream(sec_dt, self.sp.values)
        if opt.output_interval_s:
            self.streams["farfield"] = _Stream(opt.output_interval_s, self._field)
        self.section_interval = sec_dt
        self.gauge_interval = gau_dt

    def _field(self, eta, u):
        return np.stack([eta[NG:-NG].copy(), self.m.depth_averaged_velocity(u, eta)])

    def sample(self, t_old, dt):
        m = self.m
        old = (m._e_old, m._u_old)
        new = (m.eta, m.u)
        for s in self.streams.values():
            if s.k * s.dt <= t_old + dt + 1e-9 * s.dt:
                s.sample(t_old, dt, old, new)

    def datasets(self) -> dict[str, xr.Dataset]:
        m, opt = self.m, self.m.opt
        out = {}
        common = {"equations": opt.equations, "z_alpha_over_h": m.grid.za_ratio,
                  "dx_m": m.grid.dx, "featureType": "timeSeries"}
        if getattr(m, "calibration", None) is not None:  # a cancel_free_harmonic source: what its calibration did
            common["source_calibration"] = m.calibration.note()
        t_attrs = _attrs("s", "time since start of the simulation", comment="elapsed model time; CF 4.4 time axes need a reference date ('seconds since ...'), which a simulation has not")
        if "gauges" in self.streams:
            s = self.streams["gauges"]
            d = np.array(s.data) if s.data else np.zeros((0, 5, len(opt.gauges)))
            names = [g.name for g in opt.gauges]
            out["probes.nc"] = xr.Dataset(
                {
                    "x": ("gauge", self.gp.x, _attrs("m", "gauge position along the transect")),
                    "h": ("gauge", self.gp.h, _attrs("m", "still-water depth",
                                                     "sea_floor_depth_below_mean_sea_level")),
                    "eta": (("gauge", "time"), d[:, 0, :].T,
                            _attrs("m", "free-surface elevation above still-water level",
                                   "sea_surface_height_above_mean_sea_level")),
                    "U": (("gauge", "time"), d[:, 4, :].T,
                          _attrs("m s-1", "depth-averaged velocity", "barotropic_sea_water_x_velocity")),
                },
                coords={"gauge": ("gauge", names, {"long_name": "gauge name", "cf_role": "timeseries_id"}),
                        "time": ("time", np.array(s.times), t_attrs)},
                attrs={**common, "sampling": f"every {s.dt:g} s, linear interpolation in time between steps"},
            )
        if "sections" in self.streams:
            s = self.streams["sections"]
            d = np.array(s.data) if s.data else np.zeros((0, 5, len(opt.sections)))
            names = [q.name for q in opt.sections]
            h = self.sp.h
            za = m.grid.za_ratio * h if m.dispersive else -h / math.sqrt(3.0)
            out["sections.nc"] = xr.Dataset(
                {
                    "x": ("section", self.sp.x, _attrs("m", "section position along the transect")),
                    "h": ("section", h, _attrs("m", "still-water depth", "sea_floor_depth_below_mean_sea_level")),
                    "z_alpha": ("section", za, _attrs("m", "reference level of u_alpha (negative below SWL)")),
                    "eta": (("section", "time"), d[:, 0, :].T,
                            _attrs("m", "free-surface elevation above still-water level",
                                   "sea_surface_height_above_mean_sea_level")),
                    "U": (("section", "time"), d[:, 4, :].T,
                          _attrs("m s-1", "depth-averaged velocity", "barotropic_sea_water_x_velocity")),
                    "u_alpha": (("section", "time"), d[:, 1, :].T,
                                _attrs("m s-1", "horizontal velocity at z = z_alpha")),
                    "dSdx": (("section", "time"), d[:, 2, :].T,
                             _attrs("m-1 s-1", "d2u_alpha/dx2 (S = du_alpha/dx)")),
                    "dTdx": (("section", "time"), d[:, 3, :].T,
                             _attrs("s-1", "d2(h u_alpha)/dx2 (T = d(h u_alpha)/dx)")),
                },
                coords={"section": ("section", names, {"long_name": "section name", "cf_role": "timeseries_id"}),
                        "time": ("time", np.array(s.times), t_attrs)},
                attrs={**common, "sampling": f"every {s.dt:g} s (section_interval_s), linear interpolation in "
                       "time between far-field steps",
                       "velocity_profile": "u(z) = u_alpha + (z_alpha^2/2 - z^2/2) dSdx + (z_alpha - z) dTdx "
                       "(Nwogu 1993 eq. 2.9); nswe: u(z) = U"},
            )
        if "farfield" in self.streams:
            s = self.streams["farfield"]
            d = np.array(s.data) if s.data else np.zeros((0, 2, m.grid.nx))
            out["farfield.nc"] = xr.Dataset(
                {
                    "h": ("x", m.grid.h[NG:-NG], _attrs("m", "still-water depth",
                                                        "sea_floor_depth_below_mean_sea_level")),
                    "eta": (("time", "x"), d[:, 0, :], _attrs("m", "free-surface elevation above still-water "
                                                              "level", "sea_surface_height_above_mean_sea_level")),
                    "U": (("time", "x"), d[:, 1, :], _attrs("m s-1", "depth-averaged velocity",
                                                            "barotropic_sea_water_x_velocity")),
                },
                coords={"x": ("x", m.grid.x, _attrs("m", "cell-centre position along the transect", axis="X")),
                        "time": ("time", np.array(s.times), t_attrs)},
                attrs={k: v for k, v in common.items() if k != "featureType"},
            )
        return out
