"""From a far-field coupling section to the near-field wall stroke history (``stroke.nc``).

Seed §4.1: the particle model makes waves by moving a wall, so the nest needs at least the depth
and the depth-averaged velocity at the section (a rigid *piston*); a more faithful boundary bends
the wall with the vertical velocity profile (a *flexible* wall, "造波壁を撓らせる").

Pipeline of :func:`build_stroke` (each step documented where it is implemented):

1. check the section file (section name, variables, time overlap) -- one ``ValueError`` each;
2. wall-layer velocities on the section's own time samples:
   * piston: V_k(t) = U(t) for every layer.  Plain U, not U h/(h+eta): the far field's U is the
     velocity averaged over the *instantaneous* depth h + eta, so its flux is Q = (h + eta) U, and a
     vertical paddle moving at V pushes V (h + eta_wall) through the wall.  With eta at the wall
     equal to eta at the section (which is what the nest imposes) V = U matches the flux exactly;
     U h/(h+eta) would match it only to first order and under-drive the crests.
     Optionally (``piston_correction='biesel'``, after step 3 on the uniform grid) U is filtered per
     frequency by the gain kh / F(kh) (:func:`biesel_gain`): a flux-matched piston makes only
     F(kh)/kh of the target height (evanescent modes take the rest of its flux), the corrected one
     the whole of it in linear theory;
   * flexible: V_k(t) = u(z_k, t), Nwogu's (1993) profile rebuilt from u_alpha, dS/dx, dT/dx
     (contract of ``sections.nc``), evaluated at min(z_k, eta(t)): a layer above the
     instantaneous surface takes the velocity *at the surface*, i.e. the limit of the top wet
     layer -- continuous in time, unlike copying the top wet layer's own velocity, which jumps
     by du/dz * d0 whenever the surface crosses a layer centre;
3. cubic-spline resampling (scipy ``make_interp_spline``, k = 3) of V_k and eta to the stroke grid
   (uniform, ``dt``), on the stroke window extended by a margin for the drift filter;
4. optional smoothing over z: centred running mean of ``smoothing`` layers
   (``scipy.ndimage.uniform_filter1d``, mode 'nearest');
5. optional drift correction: zero-phase 2nd-order Butterworth high-pass
   (``scipy.signal.sosfiltfilt``, even padding over 3 T_d) with cut-off period T_d applied to V_k
   and to eta_target (default T_d = 8 Tp): removes the mean mass flux and infragravity motion
   slower than T_d, so X stays bounded (the wall would otherwise walk by  mean(U) * duration).
   Gain at period T: 1/(1 + (T/T_d)^4) (0.99976 at T_d = 8 T), no phase shift.  The filter runs on
   the stroke window extended by up to T_d of far-field record on each side; with no record
   beyond the window its edge error grows (a few % of the wave velocity within ~T_d of the ends
   for a regular wave), so give the far field T_d of spare record after the window (the nest pipeline
   passes T_d = coupling.pipeline.drift_period, 8 x the scene's wave period, and refuses a far field
   that stops short of it);
6. ramp r(t) on V_k and eta_target (cosine or tanh, ``ramp``);
7. X_k = cumulative trapezoid of V_k from X = 0 at t = 0.

The MPS wavemaker interpolates X, V linearly in time; wall particles above the top layer follow the
top layer.  ``check_stroke_fits`` compares the stroke with the room the near field gives the wall,
``check_stroke_flat_bed`` / ``check_stroke_back_room`` with the bed in front of / behind the paddle.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr
from scipy.interpolate import make_interp_spline
from scipy.ndimage import uniform_filter1d
from scipy.signal import butter, sosfiltfilt

from coupling.formulas import spectral_parameters, wavenumber, G

__all__ = [
    "REQUIRED_VARIABLES",
    "biesel_gain",
    "biesel_filter",
    "build_stroke",
    "check_stroke_fits",
    "check_stroke_back_room",
    "ramp",
    "linear_section",
    "wall_layers",
]

REQUIRED_VARIABLES = {
    "piston": ("x", "h", "eta", "U"),
    "flexible": ("x", "h", "eta", "z_alpha", "u_alpha", "dSdx", "dTdx"),
}
DEFAULT_DRIFT_PERIODS = 8.0  # T_d = 8 Tp
DEFAULT_SAMPLES_PER_PEAK_PERIOD = 200  # dt = Tp / 200
#: a nest window may end this fraction of a sample past the section record's last sample (the record stops up to one
#: interval short of the far field's end; coupling.pipeline.check_nest asks the same before any run)
RECORD_END_SAMPLES = 0.5
BIESEL_KH_MAX = np.pi  # the Biesel gain is held at its kh = pi value (1.61) above: deep water, short waves


# ------------------------------------------------------------------ helpers
def biesel_gain(omega, h: float, kh_max: float = BIESEL_KH_MAX, g: float = G):
    """Gain kh / F(kh) of the Biesel-corrected piston at angular frequency omega [rad/s], depth h [m].

    F(kh) = 2 (cosh 2kh - 1)/(sinh 2kh + 2kh) is Biesel's (1951) piston transfer function H/S; a piston
    moving with the depth-averaged velocity U of a progressive Airy wave (flux matching, stroke
    S = H/(kh)) makes H F(kh)/(kh) (``coupling.formulas.piston_flux_matching_ratio``), so multiplying its
    velocity by kh/F(kh) makes H.  k from the linear dispersion relation at h; 1 at omega = 0 (shallow
    limit F -> kh), 1.06 at kh = 1.39 (the CI nest), 1.19 at kh = 2; above ``kh_max`` the gain is held at
    its kh_max value, so the short-wave noise of a section is not amplified without bound (deep water:
    kh / 2)."""
    from coupling.formulas import piston_flux_matching_ratio

    omega = np.abs(np.asarray(omega, dtype=float))
    kh = np.minimum(np.asarray(wavenumber(omega, h, g), dtype=float) * h, kh_max)
    with np.errstate(divide="ignore", invalid="ignore"):
        gain = np.where(kh > 1e-8, 1.0 / piston_flux_matching_ratio(np.maximum(kh, 1e-8)), 1.0)
    return gain


def biesel_filter(V, dt: float, h: float, kh_max: float = BIESEL_KH_MAX):
    """V (time on axis 0, uniform step dt) filtered by :func:`biesel_gain` in the frequency domain: real
    FFT of V minus its mean, zero-padded to twice its length (no wrap-around between the ends), times the
    gain, inverse FFT, mean added back (gain 1 at omega = 0).  Zero phase."""
    V = np.asarray(V, dtype=float)
    n = V.shape[0]
    mean = V.mean(axis=0, keepdims=True)
    nfft = 2 * n
    spec = np.fft.rfft(V - mean, n=nfft, axis=0)
    omega = 2 * np.pi * np.fft.rfftfreq(nfft, d=dt)
    gain = biesel_gain(omega, h, kh_max)
    spec *= gain.reshape((-1,) + (1,) * (V.ndim - 1))
    return np.fft.irfft(spec, n=nfft, axis=0)[:n] + mean


def ramp(t, ramp_s: float, shape: str = "cosine"):
    """Ramp factor r(t) on the wall velocity, t [s] from the near-field start.

    cosine: r = (1 - cos(pi t / ramp_s)) / 2 for 0 <= t < ramp_s, 1 after (C1-continuous);
    tanh:   r = tanh(3 t / ramp_s) (0.995 at ramp_s).  ramp_s = 0: r = 1.
    """
    t = np.asarray(t, dtype=float)
    if ramp_s <= 0:
        return np.ones_like(t)
    if shape == "cosine":
        return np.where(t < ramp_s, 0.5 * (1.0 - np.cos(np.pi * np.clip(t, 0, None) / ramp_s)), 1.0)
    if shape == "tanh":
        return np.tanh(3.0 * np.clip(t, 0, None) / ramp_s)
    raise ValueError(f"ramp shape must be 'cosine' or 'tanh', not {shape!r}")


def _time_seconds(ds: xr.Dataset) -> np.ndarray:
    t = ds["time"].values
    if np.issubdtype(t.dtype, np.timedelta64):
        return t.astype("timedelta64[ns]").astype(np.float64) * 1e-9
    if np.issubdtype(t.dtype, np.datetime64):
        return (t - t[0]).astype("timedelta64[ns]").astype(np.float64) * 1e-9
    return np.asarray(t, dtype=np.float64)


def _nwogu_profile(z, eta, z_alpha, h, u_alpha, dSdx, dTdx):
    """Nwogu (1993) velocity profile u(z,t), z relative to SWL, clipped at the surface.

    u(z) = u_a + (z_a^2/2 - z^2/2) dS/dx + (z_a - z) dT/dx,  S = du_a/dx, T = d(h u_a)/dx,
    evaluated at zc = min(z, eta(t)) (and not below the bed -h).  Arrays: eta, u_alpha, dSdx,
    dTdx of shape (time,), z of shape (layer,); returns (time, layer).

    Private twin of ``boussinesq.section.velocity_profile`` (same formula, same clipping) used when
    the far-field package does not provide it; the tests check the two agree when both exist.
    """
    z = np.asarray(z, dtype=float)[None, :]
    zc = np.minimum(z, np.asarray(eta, dtype=float)[:, None])
    zc = np.maximum(zc, -h)
    return (u_alpha[:, None] + (0.5 * z_alpha ** 2 - 0.5 * zc ** 2) * dSdx[:, None]
            + (z_alpha - zc) * dTdx[:, None])


def _profile_function():
    try:  # the far field's own rebuild, when it exists (same contract)
        from boussinesq.section import velocity_profile  # type: ignore
    except ImportError:
        return None
    return velocity_profile


def _check_section(ds: xr.Dataset, section: str, kind: str) -> xr.Dataset:
    if kind not in REQUIRED_VARIABLES:
        raise ValueError(f"wavemaker kind must be 'piston' or 'flexible', not {kind!r}")
    if "section" not in ds.coords and "section" not in ds.dims:
        raise ValueError("far-field file has no 'section' dimension: not a sections.nc file")
    names = [str(s) for s in np.atleast_1d(ds["section"].values)]
    if section not in names:
        raise ValueError(f"section '{section}' is not in the far-field file (it has: {', '.join(names) or 'none'})")
    missing = [v for v in REQUIRED_VARIABLES[kind] if v not in ds.variables]
    if "time" not in ds.variables:
        missing.insert(0, "time")
    if missing:
        raise ValueError(f"far-field section file lacks variable(s) {', '.join(missing)} "
                         f"needed by a {kind} wavemaker")
    return ds.sel(section=section)


def wall_layers(z_bottom: float, z_top: float, spacing: float) -> np.ndarray:
    """Layer centres [m, relative to SWL, bottom -> top] of a wall from z_bottom to z_top,
    one ``spacing`` thick each (the near field's particle rows)."""
    if spacing <= 0 or z_top <= z_bottom:
        raise ValueError("wall_layers: need spacing > 0 and z_top > z_bottom")
    n = max(1, int(np.floor((z_top - z_bottom) / spacing + 1e-9)))
    return z_bottom + (np.arange(n) + 0.5) * spacing


# ------------------------------------------------------------------ main API
def build_stroke(sections_ds: xr.Dataset, section: str, kind: str, z_layers: Sequence[float],
                 t_start: float, duration: float, ramp_s: float = 0.0, drift: bool = True,
                 smoothing: int = 1, dt: float | None = None, *, ramp_shape: str = "cosine",
                 drift_period: float | None = None, piston_correction: str = "none") -> xr.Dataset:
    """Stroke history of the near-field wavemaker from a far-field coupling section.

    Parameters
    ----------
    sections_ds : the far field's ``sections.nc`` (contract in the project docs).
    section : section name.   kind : 'piston' | 'flexible'.
    z_layers : wall layer centres [m, relative to SWL, bottom -> top].
    t_start : far-field time [s] that becomes near-field t = 0.   duration : [s].
    ramp_s, ramp_shape : ramp-up of the wall velocity (see :func:`ramp`).
    drift : high-pass the velocities (cut-off period ``drift_period``, default 8 Tp).
    smoothing : running-mean width over z in layers (1 = none; even -> next odd).
    dt : stroke sampling [s]; default Tp/200, and never coarser than the section's sampling.
    piston_correction : 'none' (flux matching, V = U) | 'biesel' (U filtered by :func:`biesel_filter`;
        piston only).

    Returns the ``stroke.nc`` dataset: dims time, layer; X, V (time, layer), z_layer (layer),
    eta_target (time); attrs kind, h, x_section, plus provenance.  Raises ValueError on bad input.
    """
    sec = _check_section(sections_ds, section, kind)
    if piston_correction not in ("none", "biesel"):
        raise ValueError(f"piston_correction must be 'none' or 'biesel', not {piston_correction!r}")
    if piston_correction != "none" and kind != "piston":
        raise ValueError(f"piston_correction '{piston_correction}' applies to the piston wavemaker only")
    z = np.asarray(z_layers, dtype=float).ravel()
    if z.size == 0 or not np.all(np.isfinite(z)):
        raise ValueError("z_layers must be a non-empty list of finite layer centres")
    if np.any(np.diff(z) <= 0):
        raise ValueError("z_layers must increase from bottom to top")
    if not duration > 0:
        raise ValueError("stroke duration must be > 0")
    h = float(sec["h"].values)
    if not h > 0:
        raise ValueError(f"section '{section}': still-water depth h = {h} must be > 0")
    if z[0] < -h - 1e-9:
        raise ValueError(f"lowest wall layer z = {z[0]:.4g} m lies below the section bed (-h = {-h:.4g} m)")
    t_rec = _time_seconds(sec)
    if t_rec.size < 4 or np.any(np.diff(t_rec) <= 0):
        raise ValueError("far-field section time must increase and hold at least 4 samples")
    t0, t1 = float(t_start), float(t_start) + float(duration)
    dt_rec = float(np.median(np.diff(t_rec)))
    tol = RECORD_END_SAMPLES * dt_rec  # the record may stop short of the far field's end by a fraction of a sample
    if t0 < t_rec[0] - tol or t1 > t_rec[-1] + tol:
        raise ValueError(f"nest window {t0:g} … {t1:g} s (far-field time) is not inside the section record "
                         f"{t_rec[0]:g} … {t_rec[-1]:g} s")

    eta_rec = np.asarray(sec["eta"].values, dtype=float)
    win = (t_rec >= t0) & (t_rec <= t1)
    if win.sum() >= 8:
        # peak period of eta over the window, on a uniform grid at the record's own sampling
        tu = np.arange(t0, t1, dt_rec)
        sp = spectral_parameters(np.interp(tu, t_rec, eta_rec), dt_rec)
        Tp = sp.Tp_s if np.isfinite(sp.Tp_s) else duration
    else:
        Tp = duration
    if dt is None:
        dt = min(Tp / DEFAULT_SAMPLES_PER_PEAK_PERIOD, dt_rec)
    if not dt > 0:
        raise ValueError("stroke dt must be > 0")
    Td = float(drift_period) if drift_period is not None else DEFAULT_DRIFT_PERIODS * Tp

    # ---- 2. layer velocities on the record
    if kind == "piston":
        U = np.asarray(sec["U"].values, dtype=float)
        V_rec = np.repeat(U[:, None], z.size, axis=1)
    else:
        prof = _profile_function()
        if prof is not None:
            V_rec = np.asarray(prof(sections_ds, section, z), dtype=float)
        else:
            V_rec = _nwogu_profile(z, eta_rec, float(sec["z_alpha"].values), h,
                                   np.asarray(sec["u_alpha"].values, float),
                                   np.asarray(sec["dSdx"].values, float),
                                   np.asarray(sec["dTdx"].values, float))
    if not (np.all(np.isfinite(V_rec)) and np.all(np.isfinite(eta_rec))):
        raise ValueError(f"section '{section}' holds NaN/inf velocities or elevations")

    # ---- 3. resample on [t0 - margin, t1 + margin] (margin for the zero-phase filters: the drift filter's and the
    # Biesel filter's, whose zero-padded FFT sees no wave past the ends: 19 % off in the last period without it)
    n = int(np.ceil(duration / dt - 1e-9))
    dt_eff = duration / n
    margin = Td if (drift or piston_correction == "biesel") else 0.0
    m_lo = int(max(0, min(np.floor((t0 - t_rec[0]) / dt_eff + 1e-9), np.ceil(margin / dt_eff))))
    m_hi = int(max(0, min(np.floor((t_rec[-1] - t1) / dt_eff + 1e-9), np.ceil(margin / dt_eff))))
    i = np.arange(-m_lo, n + m_hi + 1)
    tg = t0 + i * dt_eff
    tg = np.clip(tg, t_rec[0], t_rec[-1])
    V = make_interp_spline(t_rec, V_rec, k=3, axis=0)(tg)
    eta = make_interp_spline(t_rec, eta_rec, k=3)(tg)
    if piston_correction == "biesel":
        V = biesel_filter(V, dt_eff, h)

    # ---- 4. smoothing over z
    w = int(smoothing)
    if w < 1:
        raise ValueError("smoothing must be >= 1 layer")
    if w > 1 and z.size > 1:
        w += (w % 2 == 0)
        V = uniform_filter1d(V, size=w, axis=1, mode="nearest")

    # ---- 5. drift correction (zero-phase high-pass)
    if drift:
        fc = 1.0 / Td
        fs = 1.0 / dt_eff
        if fc >= 0.5 * fs:
            raise ValueError(f"drift period {Td:g} s is shorter than two stroke samples")
        sos = butter(2, fc, btype="highpass", fs=fs, output="sos")
        # even (mirror) padding over 3 T_d: keeps the mean of the signal at the ends, where the
        # default short odd padding leaks a wave-phase-dependent offset into the "drift"
        pad = int(min(V.shape[0] - 1, np.ceil(3 * Td / dt_eff)))
        V = sosfiltfilt(sos, V, axis=0, padtype="even", padlen=pad)
        eta = sosfiltfilt(sos, eta, padtype="even", padlen=pad)

    # ---- cut the window, 6. ramp, 7. integrate
    sl = slice(m_lo, m_lo + n + 1)
    tn = i[sl] * dt_eff
    V = V[sl]
    eta = eta[sl]
    r = ramp(tn, ramp_s, ramp_shape)
    V = V * r[:, None]
    eta = eta * r
    X = np.zeros_like(V)
    X[1:] = np.cumsum(0.5 * (V[1:] + V[:-1]) * dt_eff, axis=0)

    ds = xr.Dataset(
        data_vars=dict(
            X=(("time", "layer"), X, dict(units="m", long_name="horizontal displacement of the wall layer from its rest position")),
            V=(("time", "layer"), V, dict(units="m s-1", long_name="horizontal velocity of the wall layer")),
            eta_target=(("time",), eta, dict(units="m", long_name="far-field surface elevation at the coupling section (target for active absorption)")),
            z_layer=(("layer",), z, dict(units="m", long_name="wall layer centre elevation relative to still water level", positive="up")),
        ),
        coords=dict(
            time=("time", tn, dict(units="s", long_name="near-field time")),
            layer=("layer", np.arange(z.size, dtype=np.int64), dict(long_name="wall layer index, bottom to top")),
        ),
        attrs=dict(
            kind=kind,
            h=h,
            x_section=float(sec["x"].values),
            section=section,
            t_start_far_field_s=t0,
            dt_s=dt_eff,
            peak_period_s=float(Tp),
            ramp_s=float(ramp_s),
            ramp_shape=ramp_shape,
            drift_correction=int(bool(drift)),
            drift_period_s=float(Td) if drift else 0.0,
            layer_smoothing=int(w),
            velocity_source=(("U (depth-averaged, flux matching)" if piston_correction == "none" else
                              "U filtered by the Biesel gain kh/F(kh) (coupling.stroke.biesel_filter)")
                             if kind == "piston" else "Nwogu profile u(min(z, eta), t) from u_alpha, dSdx, dTdx"),
            piston_correction=piston_correction,
            far_field_equations=str(sections_ds.attrs.get("equations", "unknown")),
        ),
    )
    return ds


def _where(stroke: xr.Dataset, flat_index) -> str:
    """'t = ... s, layer z = ... m' of a flat index into the stroke's X (time x layer)."""
    it, ik = np.unravel_index(flat_index, stroke["X"].shape)
    return f"t = {float(stroke['time'].values[it]):.4g} s, layer z = {float(stroke['z_layer'].values[ik]):.3g} m"


def check_stroke_fits(stroke: xr.Dataset, max_back_m: float, max_forward_m: float) -> None:
    """Raise ValueError naming the extra room needed if the stroke leaves [-max_back_m, max_forward_m]."""
    X = np.asarray(stroke["X"].values, dtype=float)
    problems = []
    xmax, xmin = float(X.max()), float(X.min())
    if xmax > max_forward_m:
        problems.append(f"moves {xmax:.4g} m forward ({_where(stroke, np.argmax(X))}) but max_forward_m "
                        f"is {max_forward_m:g}: needs {xmax - max_forward_m:.4g} m more room in front")
    if -xmin > max_back_m:
        problems.append(f"moves {-xmin:.4g} m back ({_where(stroke, np.argmin(X))}) but max_back_m "
                        f"is {max_back_m:g}: needs {-xmin - max_back_m:.4g} m more room behind")
    if problems:
        raise ValueError("stroke does not fit the wavemaker: the wall " + "; and ".join(problems))


# ------------------------------------------------------------------ synthetic sections
def linear_section(h: float, amplitudes, periods, phases=None, t=None, *, x: float = 0.0,
                   name: str = "section", mean_velocity: float = 0.0, z_alpha_ratio: float = -0.531,
                   g: float = G) -> xr.Dataset:
    """A ``sections.nc``-format dataset for a sum of linear (Airy) waves over a flat bed of depth h.

    eta = sum a_i cos(th_i), th_i = k_i x - w_i t + phi_i,
    exact u(z) = sum a_i w_i cosh(k_i (h+z))/sinh(k_i h) cos th_i  (+ mean_velocity),
    U = sum a_i w_i /(k_i h) cos th_i (+ mean_velocity)  (linear depth average),
    u_alpha = u(z_alpha), z_alpha = z_alpha_ratio h; on a flat bed dS/dx = d2u_alpha/dx2 =
    -sum k_i^2 u_alpha,i and dT/dx = h dS/dx.  A uniform ``mean_velocity`` adds a mean mass flux
    (as a return-flow-free Stokes drift would).  Useful to drive a near field with linear-theory
    waves without a far-field run, and for the coupler's tests.
    """
    a = np.atleast_1d(np.asarray(amplitudes, float))
    T = np.atleast_1d(np.asarray(periods, float))
    ph = np.zeros_like(a) if phases is None else np.atleast_1d(np.asarray(phases, float))
    if t is None:
        t = np.arange(0.0, 20 * T.max(), T.min() / 40)
    t = np.asarray(t, float)
    w = 2 * np.pi / T
    k = np.atleast_1d(wavenumber(w, h, g))
    za = z_alpha_ratio * h
    th = k[None, :] * x - w[None, :] * t[:, None] + ph[None, :]
    c = np.cos(th)
    eta = c @ a
    ua_i = a * w * np.cosh(k * (h + za)) / np.sinh(k * h)
    u_alpha = c @ ua_i + mean_velocity
    U = c @ (a * w / (k * h)) + mean_velocity
    dSdx = -(c @ (k ** 2 * ua_i))
    dTdx = h * dSdx
    one = lambda v: v[None, :]  # noqa: E731
    return xr.Dataset(
        data_vars=dict(
            x=(("section",), [x], dict(units="m", long_name="section position")),
            h=(("section",), [h], dict(units="m", long_name="still-water depth")),
            z_alpha=(("section",), [za], dict(units="m", long_name="reference elevation of u_alpha")),
            eta=(("section", "time"), one(eta), dict(units="m", long_name="surface elevation")),
            U=(("section", "time"), one(U), dict(units="m s-1", long_name="depth-averaged velocity")),
            u_alpha=(("section", "time"), one(u_alpha), dict(units="m s-1", long_name="velocity at z_alpha")),
            dSdx=(("section", "time"), one(dSdx), dict(units="m-1 s-1", long_name="d2 u_alpha / dx2")),
            dTdx=(("section", "time"), one(dTdx), dict(units="s-1", long_name="d2 (h u_alpha) / dx2")),
        ),
        coords=dict(section=("section", [name]), time=("time", t, dict(units="s"))),
        attrs=dict(equations="linear", source="coupling.stroke.linear_section (Airy superposition)"),
    )


def check_stroke_flat_bed(stroke: xr.Dataset, flat_room_m: float) -> None:
    """Raise ValueError if the stroke takes the paddle further forward than the flat bed in front of it reaches
    (``flat_room_m``, mps.wavemaker.scene_flat_room: how far the face may go before it comes within a spacing of
    the first fixed particle at the height of its rows, e.g. a sloping bed's first step).  A paddle driven over a
    rising bed squeezes water through it (README "Volume make-up"); the error names the flat bed needed."""
    X = np.asarray(stroke["X"].values, dtype=float)
    xmax = float(X.max())
    if xmax > flat_room_m:
        raise ValueError(f"the wall moves {xmax:.4g} m forward ({_where(stroke, np.argmax(X))}) but the "
                         f"bed in front of the paddle is flat for only {flat_room_m:.4g} m (a paddle driven over a "
                         f"rising bed squeezes water through it): needs {xmax - flat_room_m:.4g} m more flat bed")


def check_stroke_back_room(stroke: xr.Dataset, back_room_m: float) -> None:
    """Raise ValueError if the stroke takes the paddle further back than the bed under it continues behind its face
    (``back_room_m``, mps.wavemaker.scene_back_room: to the last fixed particle of the row under the paddle's bottom
    row).  ``max_back_m`` is the room the scene declares; a retreat within it but past the end of the bed took the
    water that follows the face off the bed ('fluid particle(s) escaped the domain'); the error names the bed
    needed."""
    X = np.asarray(stroke["X"].values, dtype=float)
    back = -float(X.min())
    if back > back_room_m + 1e-12:
        raise ValueError(f"near_field.wavemaker.max_back_m: the wall moves {back:.4g} m back "
                         f"({_where(stroke, np.argmin(X))}) but the bed under the paddle continues only "
                         f"{back_room_m:.4g} m behind its face (the water would follow the paddle off the end of "
                         f"the bed): needs {back - back_room_m:.4g} m more bed behind the paddle")
