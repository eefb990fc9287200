"""Moving-wall wavemaker (seed §2.3.3, §4.1): the paddle's wall and dummy particles follow a stroke history.

``stroke.nc`` (written by the coupler) holds per wall layer k (centre z_layer_k, relative to still water) the
displacement X_k(t) and velocity V_k(t).  A paddle particle at rest height z belongs to the nearest layer;
particles above the top layer follow the top layer, below the bottom one the bottom layer (a rigid piston is
one layer).  Positions and velocities are interpolated linearly in time and imposed at t + dt in the explicit
stage, after its explicit terms: the viscous term of a step sees the wall velocity of t_k, the time level of the
fluid velocities it acts on (V(0) in the first step: it is set when the model is built), and the velocity
divergence of the mixed PPE source and the collision model see that of t + dt.  With ``numerics.pressure_stage_theta`` < 1 the pressure stage sees the fluid at
r_k + theta dt u*, and the paddle there too: ``move`` puts it at X_k + theta (X_{k+1} - X_k) (velocity V_{k+1}) and
``place`` moves it on to X_{k+1} after the correction.  Without a stroke file the paddle stands still (and
absorption or volume make-up, which need the stroke's target and period, are refused).

Active absorption (``absorption: true``; linear long-wave correction, Schäffer & Klopman 2000 in its simplest
form): the surface elevation eta_m measured just in front of the paddle face is compared with the target
elevation of the stroke file, and every layer gets the extra velocity

    u_c = -(eta_m - eta_target) sqrt(g / h)      (paddle on the left, water at +x)

integrated into an extra displacement X_c, so a wave reflected back to the wall is swallowed instead of
re-reflected.  Two guards keep the corrected paddle inside its room (``max_back_m`` / ``max_forward_m``):

* the elevation error is high-passed (its running mean over tau is subtracted: a steady offset such as the
  lattice column settling by a fraction of d0 is not a wave) and the integration leaks, dX_c/dt = u_c - X_c/tau, so a mean set-up or surge at the face (which the linear
  correction would follow for ever) bleeds back to zero; tau = ``absorption_drift_time_s`` or, by default,
  5 mean periods of the target elevation (its mean zero-up-crossing period), so waves are absorbed and
  only the slow drift is given back.  The running mean starts at the first reading (the water at rest when the
  model is built, at t = 0: eta_m, not eta_m - eta_target(0), which is a wave's elevation when the stroke starts
  inside the wave), not at 0: the declared still-water
  level may differ from the surface the lattice builds in front of the paddle by up to d0/2
  (``_check_still_water_level``), and from 0 the absorber integrated that standing offset for about tau before
  the high-pass had learnt it (0.1 m of water, d0 = 0.01 m, still_water_level_m 0.096: the paddle walked 72.9 mm
  back over tau = 5 s; 0.104: 30 mm forward, into the clip; now both move as with 0.1);
* X + X_c is clipped to the room, layer by layer the most restrictive one setting the limit, a forward X_c
  to the flat bed in front of the paddle (:func:`_flat_room`; the H0 = 27 cm low-crest case with absorption lost a
  particle through its 1/20 bed at x = 0.275 m without this clip) and a backward one to the bed behind its face
  (:func:`_back_room`: the water follows a retreating paddle, off the end of a bed that stops short of
  ``max_back_m``); the clipped steps are counted
  (``saturated_steps``, written to probes.nc attributes) so a run that leans on the limit says so.

The stroke itself must stay on that bed too: a stroke going further back than :func:`_back_room` is refused when the
model is built (``near_field.wavemaker.max_back_m``), as one beyond ``max_back_m`` / ``max_forward_m`` is (a
0.15 m retreat within max_back_m = 0.2 m over a bed ending 0.05 m behind the face was accepted, and the water
followed the paddle off the bed: 'fluid particle(s) escaped the domain').

Volume make-up (``volume_make_up: <overtopping probe>``): the far field that drives the paddle has no structure,
so its section carries no net flux towards the wall, and every particle that overtops the crest is lost to the
water in front of it: in the seed case 101 particles (1 cm of level over the 3.9 m flume, half its effective
freeboard) in 11 s, in the harbour 7.5 cm in 90 s.  The sea replaces that water.  With the make-up every layer
gets a uniform forward drift X_m that follows the volume V(t) the probe has counted past its crest line, spread
over the paddle's depth, through a first-order lag (one mean period of the target elevation by default,
``volume_make_up_time_s``):

    dX_m/dt = (V(t) / h - X_m) / tau_m,

so the paddle pushes in the overtopped volume (its mean velocity is q / h) without a jolt for each particle.  X_m
is clipped to the room with X and X_c (counted in ``saturated_steps``), and to the flat bed in front of the paddle
(:func:`_flat_room`: the face stays a spacing short of the first fixed particle at the height of its rows, e.g. a
sloping bed's first step; never pulling the stroke back): over a rising bed the paddle squeezes water through it.
(Behind, the same clip stops it at :func:`_back_room`.)
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .errors import Diverged
from .kernels.kinds import FLUID


NO_PADDLE = ("near_field.wavemaker.region: the paddle has no particles; its water must lie on its +x side (the "
             "wavemaker drives water at +x only) and the region must reach the lattice")


class MovingWall:
    def __init__(self, opt, model):
        self._model = model
        P = model.particles
        self.idx = np.flatnonzero(P.moving == 1)
        if self.idx.size == 0:
            raise ValueError(NO_PADDLE)
        self.pid = P.pid[self.idx].copy()
        self.x_rest = P.x[self.idx].copy()
        self.z_rest = P.z[self.idx].copy()
        self.swl = opt.still_water_level_m
        _check_still_water_level(P, self.idx, model.d0, self.swl)
        self.t = None
        self.absorb = opt.absorption
        self.gauge_offset = opt.absorption_gauge_offset_m
        self.x_corr = 0.0
        self.u_corr = 0.0
        self._t_last = 0.0
        self.room = (-opt.max_back_m, opt.max_forward_m)
        self.saturated_steps = 0  # steps in which a correction (absorption, make-up, or both) was clipped
        self.absorption_clipped_steps = 0
        self.make_up_clipped_steps = 0
        self.err_mean = 0.0  # the running mean of the absorber's error; from its reading at t = 0 (below)
        self.x_corr_range = [0.0, 0.0]
        self.tau = opt.absorption_drift_time_s
        self.make_up = opt.volume_make_up  # overtopping probe name, or None
        self.tau_m = opt.volume_make_up_time_s
        self._make_up_probe = None
        self.x_make = 0.0
        self.x_make_max = 0.0
        self.flat_room = np.inf  # flat bed in front of the paddle, for the corrections (absorption, make-up)
        if self.make_up is not None or self.absorb:
            self.flat_room = _flat_room(P, self.idx, model.d0)
        # the bed behind the paddle's face, for the stroke and the corrections (only a stroke moves the paddle)
        self.back_room = _back_room(P, self.idx, model.d0) if opt.stroke_file is not None else np.inf
        self._X_placed = 0.0  # displacement the paddle stands at (it starts at rest, X = 0)
        self._X_new = None
        if opt.stroke_file is None and (self.absorb or self.make_up is not None):
            what = "absorption" if self.absorb else "volume_make_up"
            raise ValueError(f"near_field.wavemaker.{what}: needs a stroke_file (the absorber's target elevation "
                             f"and period come from it; without one the paddle stands still and would neither "
                             f"absorb nor make up volume): give one, with X = 0 for a paddle that only absorbs")
        if opt.stroke_file is not None:
            self._read_stroke(opt.stroke_file, P, model)
            # the run's last step may end up to one step past duration_s, and move() refuses a t past the record
            _check_stroke(self.t, self.X, self.V, self.eta_target,
                          model.opt.duration_s + model.opt.numerics.dt_max_s, opt.stroke_file)
            Xmin, Xmax = self.X.min(), self.X.max()
            if Xmin < -opt.max_back_m - 1e-12 or Xmax > opt.max_forward_m + 1e-12:
                raise ValueError(
                    f"near_field.wavemaker: stroke {Xmin:.3f} … {Xmax:.3f} m does not fit the room "
                    f"(-{opt.max_back_m} … +{opt.max_forward_m} m)")
            if Xmin < -self.back_room - 1e-12:
                raise ValueError(
                    f"near_field.wavemaker.max_back_m: the stroke moves {-Xmin:.4g} m back but the bed under the "
                    f"paddle continues only {self.back_room:.4g} m behind its face (max_back_m is {opt.max_back_m:g}; "
                    f"the water would follow the paddle off the end of the bed): needs "
                    f"{-Xmin - self.back_room:.4g} m more bed behind the paddle")
            self.layer = np.abs(self.z_rest[:, None] - self.z_layers[None, :]).argmin(axis=1)
            if self.tau is None:
                self.tau = 5.0 * mean_period(self.t, self.eta_target)
            if self.tau_m is None:
                self.tau_m = mean_period(self.t, self.eta_target)
            self.vmax = float(np.abs(self.V).max()) if self.V.size else 0.0
            if self.absorb:
                # the absorber's running mean of the error starts at its first reading, the water at rest at t = 0
                # (its measured eta), not at 0: the declared still-water level may be up to d0/2 off the
                # surface the lattice builds in front of the paddle (_check_still_water_level), and a mean from 0
                # fed that standing offset back for about tau (module docstring)
                # only the water's reading: a stroke starting inside the wave (nest.ramp_s = 0, t_start_s > 0) has
                # eta_target(0) != 0 on water that is still at rest, and that is no standing offset
                self.err_mean = self._measure_eta(P)
        # the paddle's lattice rows for kernels/paddle_guard.py: per row its face and back columns at rest and
        # its layer (a row's particles share their rest height, so their layer)
        d0 = model.d0
        self.row_z0 = float(self.z_rest.min()) if self.z_rest.size else 0.0
        row = np.floor((self.z_rest - self.row_z0) / d0 + 0.5).astype(np.int64)
        nrow = int(row.max()) + 1 if row.size else 0
        self.row_face = np.full(nrow, -np.inf)
        self.row_back = np.full(nrow, np.inf)
        np.maximum.at(self.row_face, row, self.x_rest)
        np.minimum.at(self.row_back, row, self.x_rest)
        self.row_layer = np.zeros(nrow, np.int64)
        if self.t is not None:
            self.row_layer[row] = self.layer
        self._V_now = 0.0
        if self.t is not None:  # the stroke's V(0), which the first step's viscous term sees
            j, a = self._interval(0.0)
            self._V_now = (1 - a) * self.V[j] + a * self.V[j + 1]
            P.vx[self.idx] = self._V_now[self.layer]

    def _read_stroke(self, path, P, model) -> None:
        """t, X, V, eta_target and the depth at the paddle from the stroke file; ValueError naming the key when
        the file is no stroke (not netCDF, truncated, a variable or the ``layer`` dimension missing)."""
        key = "near_field.wavemaker.stroke_file"
        try:
            ds = xr.open_dataset(path, decode_times=False)
        except (OSError, ValueError) as exc:
            raise ValueError(f"{key}: cannot read {path} as netCDF: {' '.join(str(exc).split())}") from None
        with ds:
            for v in ("time", "z_layer", "X", "V"):
                if v not in ds.variables:
                    raise ValueError(f"{key}: variable '{v}' missing in {path}")
            for v in ("X", "V"):
                if set(ds[v].dims) != {"time", "layer"}:
                    raise ValueError(f"{key}: {v} in {path} has dimensions {tuple(ds[v].dims)}; a stroke's X and V "
                                     f"are (time, layer), also for one layer")
            self.t = _stroke_seconds(ds["time"], path)
            self.z_layers = ds["z_layer"].values.astype(np.float64) + self.swl
            self.X = ds["X"].transpose("time", "layer").values.astype(np.float64)
            self.V = ds["V"].transpose("time", "layer").values.astype(np.float64)
            self.eta_target = (ds["eta_target"].values.astype(np.float64) if "eta_target" in ds
                               else np.zeros_like(self.t))
            # depth at the paddle: the stroke file's `h` (coupler contract), else the still water in front of
            # the paddle face as the scene builds it (a raised bed is seen; SWL above the domain floor was not)
            h = ds.attrs.get("h")
        depth = float(h) if h is not None else _depth_in_front(P, self.idx, model.d0, self.swl)
        if depth is None and (self.absorb or self.make_up is not None):
            raise ValueError(f"near_field.wavemaker: no water in front of the paddle face, and {path} gives no "
                             f"depth (attribute h): the absorption and volume make-up need the depth there")
        self.depth = 0.0 if depth is None else depth

    def _interval(self, t: float):
        """(j, a): t lies a of the way from the stroke's sample j to j + 1 (the end intervals extrapolate)."""
        j = int(np.clip(np.searchsorted(self.t, t) - 1, 0, len(self.t) - 2))
        return j, (t - self.t[j]) / (self.t[j + 1] - self.t[j])

    def dt_limit(self, courant_d0: float) -> float:
        return np.inf if self.t is None or self.vmax == 0 else courant_d0 / self.vmax

    def move(self, t: float, theta: float = 1.0) -> None:
        """Displacement and velocity at t (the end of the step); the paddle is put at theta of the way there
        (``place`` completes the move)."""
        if self.t is None:
            return
        if t > self.t[-1] + STROKE_T_REL * max(1.0, self.t[-1]):
            raise Diverged(f"near field: the stroke history ends at t = {self.t[-1]:.3f} s, before the run")
        j, a = self._interval(t)
        X = (1 - a) * self.X[j] + a * self.X[j + 1]
        V = (1 - a) * self.V[j] + a * self.V[j + 1]
        P = self._model_particles
        clipped = False
        if self.make_up is not None:
            X, V, c = self._make_up(t, X, V)
            self.make_up_clipped_steps += c
            clipped |= c
        if self.absorb:
            # the surface is measured on the particles as they stand now: where the step started (t_last) moved
            # on by theta dt u* (numerics.pressure_stage_theta; the explicit stage ran first): compare it with the
            # target of that time, not of the step's end (one step's phase, 2 pi dt / T of the wave, read as error)
            jm, am = self._interval(self._t_last + theta * (t - self._t_last))
            target = (1 - am) * self.eta_target[jm] + am * self.eta_target[jm + 1]
            dt = t - self._t_last
            # high-passed elevation error: a steady offset (the lattice column settling by a fraction of d0,
            # a set-up at the face) is not a wave to absorb; the mean starts at the reading at t = 0 (__init__)
            err = self._measure_eta(P) - target
            self.err_mean += (err - self.err_mean) * min(dt / self.tau, 1.0)
            u_c = absorption_velocity(err - self.err_mean, 0.0, self.depth,
                                      self._model.opt.fluid.gravity_m_s2) - self.x_corr / self.tau
            x_new, c = self._clip_correction(self.x_corr + u_c * dt, X)
            self.absorption_clipped_steps += c
            clipped |= c
            self.u_corr = (x_new - self.x_corr) / dt if dt > 0 else 0.0
            self.x_corr = x_new
            self.x_corr_range = [min(self.x_corr_range[0], x_new), max(self.x_corr_range[1], x_new)]
            X = X + self.x_corr
            V = V + self.u_corr
        self.saturated_steps += clipped
        self._t_last = t
        # particles may have been re-sorted: find the paddle by its permanent ids
        idx = self._indices(P)
        X_now = X if theta == 1.0 else self._X_placed + theta * (X - self._X_placed)
        P.x[idx] = self.x_rest + X_now[self.layer]
        P.vx[idx] = V[self.layer]
        self._X_new = X
        self._X_placed = X_now
        self._V_now = V

    def _clip_correction(self, x: float, X: np.ndarray) -> tuple[float, bool]:
        """(x clipped, whether it was): a uniform correction x (absorption, make-up) added to the layers' X,
        clipped so that every layer stays inside the room, forward only over the flat bed in front of the
        paddle (:func:`_flat_room`) and back only over the bed behind its face (:func:`_back_room`; neither limit
        moves X itself).  ``move`` counts a step with a clip once in ``saturated_steps`` (and per correction in
        ``absorption_clipped_steps`` / ``make_up_clipped_steps``)."""
        lo = min(max(self.room[0], -self.back_room) - X.min(), 0.0)
        hi = max(min(self.room[1], self.flat_room) - X.max(), 0.0)
        if x < lo or x > hi:
            return min(max(x, lo), hi), True
        return x, False

    def _make_up(self, t: float, X: np.ndarray, V: np.ndarray):
        """The volume make-up drift X_m (module docstring), added to every layer's X and V."""
        if self._make_up_probe is None:
            self._make_up_probe = next(p for p in self._model.probes if p.name == self.make_up)
        dt = t - self._t_last
        x_new, clipped = self._clip_correction(
            self.x_make + (self._make_up_probe.volume / self.depth - self.x_make) * min(dt / self.tau_m, 1.0), X)
        u = (x_new - self.x_make) / dt if dt > 0 else 0.0
        self.x_make = x_new
        self.x_make_max = max(self.x_make_max, x_new)
        return X + x_new, V + u, clipped

    def place(self) -> None:
        """Put the paddle at the displacement of the last ``move`` (after a pressure stage at theta < 1)."""
        if self._X_new is None:
            return
        P = self._model_particles
        P.x[self._indices(P)] = self.x_rest + self._X_new[self.layer]
        self._X_placed = self._X_new

    def guard_rows(self):
        """(face, back, v, z0) of kernels/paddle_guard.paddle_guard for the paddle where it stands now."""
        X = np.asarray(self._X_placed, np.float64)
        V = np.asarray(self._V_now, np.float64)
        X = np.full(len(self.row_layer), float(X)) if X.ndim == 0 else X[self.row_layer]
        V = np.full(len(self.row_layer), float(V)) if V.ndim == 0 else V[self.row_layer]
        return self.row_face + X, self.row_back + X, np.ascontiguousarray(V), self.row_z0

    @property
    def _model_particles(self):
        return self._model.particles

    def _measure_eta(self, P) -> float:
        """Elevation above SWL of the water in front of the paddle face: the highest fluid particle + d0/2 in the
        strip from d0/2 (plus ``absorption_gauge_offset_m``) to 2.5 d0 (plus it) in front of the face's particle
        centres, i.e. 2 d0 wide, centred ~1.5 d0 + offset from the face (the target is the far field's eta at the
        section, the face at rest: the phase k (1.5 d0 + offset) between the two is not compensated)."""
        d0 = self._model.d0
        idx = self._indices(P)
        face = P.x[idx].max() + 0.5 * d0 + self.gauge_offset
        sel = (P.kind == 0) & (P.x > face) & (P.x < face + 2 * d0)
        return float(P.z[sel].max() + 0.5 * d0 - self.swl) if sel.any() else -self.depth

    def _indices(self, P):
        """The paddle's particles' positions in P, found again by their ids when P was re-sorted or shortened (an
        outflow's removal moves the dummies, which are stored last, below a cached index)."""
        if (self.idx.size and self.idx.max() >= P.n) or not np.array_equal(P.pid[self.idx], self.pid):
            pos = np.empty(P.pid.max() + 1, np.int64)
            pos[P.pid] = np.arange(P.n)
            self.idx = pos[self.pid]
        return self.idx


def _flat_room(P, idx, d0: float) -> float:
    """How far [m] the paddle's corrections (absorption, volume make-up) may take it forward before its face comes within d0 of a fixed wall particle at the
    height of its rows, e.g. where a sloping bed's staircase steps up above the paddle's bottom row (a paddle
    driven over it squeezes water through the bed: the low-crest case lost a particle so at 0.32 m of forward
    travel over its 1/20 slope)."""
    face = float(P.x[idx].max())
    z_lo = float(P.z[idx].min()) - 0.5 * d0
    z_hi = float(P.z[idx].max()) + 0.5 * d0
    fixed = (P.kind != FLUID) & (P.moving == 0) & (P.x > face) & (P.z > z_lo) & (P.z < z_hi)
    return float(P.x[fixed].min() - face - d0) if fixed.any() else np.inf


def _back_room(P, idx, d0: float) -> float:
    """How far [m] the paddle may go back before its face leaves the bed it slides on: from its face (at rest) back to
    the last fixed (non-paddle) wall particle of the row directly under its bottom row, followed from under the
    face without a gap: the face may stand over the bed's last column.  Further back the water that follows the
    face falls off the end of the bed (a bed ending 0.05 m behind the face, d0 = 0.01 m: a 0.05 m retreat kept all
    400 particles on it for 1.5 s, 0.06 m lost one through the corner at 1.04 s, a 0.15 m retreat within
    max_back_m = 0.2 m at 0.58 s: 'fluid particle(s) escaped the domain').  0 when no fixed particle stands under
    the face (nothing to retreat over)."""
    face = float(P.x[idx].max())
    z_bed = float(P.z[idx].min()) - d0  # the row under the paddle's bottom row
    bed = ((P.kind != FLUID) & (P.moving == 0) & (np.abs(P.z - z_bed) < 0.5 * d0)
           & (P.x < face + 0.5 * d0))
    xs = np.sort(P.x[bed])[::-1]  # from the face backwards
    if xs.size == 0 or xs[0] < face - 0.5 * d0:
        return 0.0
    gap = np.flatnonzero(xs[:-1] - xs[1:] > 1.5 * d0)
    end = float(xs[gap[0]] if gap.size else xs[-1])
    return max(face - end, 0.0)


def _paddle_at_rest(opt, P=None):
    """(P, idx): a scene's initial particles (built unless given) and the paddle's among them; ValueError
    ``NO_PADDLE`` when it has none."""
    from .geometry import build_particles

    P = build_particles(opt) if P is None else P
    idx = np.flatnonzero(P.moving == 1)
    if idx.size == 0:
        raise ValueError(NO_PADDLE)
    return P, idx


def scene_depth_at_paddle(opt) -> float:
    """Still-water depth [m] of a near-field scene just in front of its paddle, from the water the scene builds:
    SWL minus the bottom of the fluid particles within one spacing of the paddle's face at rest (a bed raised under
    a fluid box is seen; the box's own bottom would not show it).  ValueError when no water stands there."""
    P, idx = _paddle_at_rest(opt)
    depth = _depth_in_front(P, idx, opt.particle_spacing_m, opt.wavemaker.still_water_level_m)
    if depth is None:
        raise ValueError(f"near_field.wavemaker.region: no water in front of the paddle face "
                         f"(x = {float(P.x[idx].max()):g} m)")
    return depth


def _check_still_water_level(P, idx, d0: float, swl: float) -> None:
    """The paddle's still-water level must be the water the scene builds in front of it: the surface there (top
    fluid particle + d0/2, within 1.5 d0 of the face) within d0/2 of it (the lattice puts a fluid box's top face up
    to d0/2 from the box's).  One spacing off, the absorber read a standing surplus and walked the paddle 0.1 m
    forward (+23 % over the Goda case's crest in 6 s); the report's freeboard is measured from this level too."""
    sel = _water_in_front(P, idx, d0)
    if not sel.any():
        return  # no water in front: the depth checks say so by name
    surface = float(P.z[sel].max()) + 0.5 * d0
    if abs(surface - swl) > 0.5 * d0 + 1e-9 * max(1.0, abs(swl)):
        raise ValueError(f"near_field.wavemaker.still_water_level_m: {swl:g} m, but the water the scene builds in "
                         f"front of the paddle stands at {surface:g} m (its top particle + d0/2); they must agree "
                         f"within d0/2 = {0.5 * d0:g} m")


def _water_in_front(P, idx, d0: float) -> np.ndarray:
    """The fluid particles within one spacing of the face of the paddle ``idx`` (at rest): the column the depth and
    the still-water level at the paddle are read from."""
    face = float(P.x[idx].max())
    return (P.kind == FLUID) & (P.x > face) & (P.x < face + 1.5 * d0)


def _depth_in_front(P, idx, d0: float, swl: float) -> float | None:
    """SWL minus the bottom of the fluid particles within one spacing of the face of the paddle ``idx`` (at rest),
    or None when no water stands there."""
    sel = _water_in_front(P, idx, d0)
    if not sel.any():
        return None
    return float(swl - (P.z[sel].min() - 0.5 * d0))


def scene_flat_room(opt, P=None) -> float:
    """:func:`_flat_room` of a near-field scene's paddle at rest (from the initial particles ``P``, built unless
    given; inf without a wavemaker), for the coupler's check of the stroke before any run."""
    if opt.wavemaker is None:
        return np.inf
    P, idx = _paddle_at_rest(opt, P)
    return _flat_room(P, idx, opt.particle_spacing_m)


def scene_back_room(opt, P=None) -> float:
    """:func:`_back_room` of a near-field scene's paddle at rest (from the initial particles ``P``, built unless
    given; inf without a wavemaker): how far back the bed under the paddle continues behind its face, for the
    coupler's check of the stroke before any run (coupling.stroke.check_stroke_back_room)."""
    if opt.wavemaker is None:
        return np.inf
    P, idx = _paddle_at_rest(opt, P)
    return _back_room(P, idx, opt.particle_spacing_m)


def scene_back_room_notes(opt, P=None) -> list[str]:
    """``validate``'s note (coupling.cli._scene_notes) when a near-field scene's ``max_back_m`` is more than the bed
    behind its paddle's face (:func:`scene_back_room`); [] otherwise or without a wavemaker."""
    if opt.wavemaker is None:
        return []
    back = scene_back_room(opt, P)
    if opt.wavemaker.max_back_m <= back + 1e-9:
        return []
    return [f"near_field.wavemaker.max_back_m = {opt.wavemaker.max_back_m:g} m is more than the bed behind the "
            f"paddle's face ({back:.4g} m): the paddle goes no further back (a stroke beyond it is refused, "
            f"absorption and make-up stop there; further back the water would follow it off the end of the bed)"]


#: a stroke file's first sample must lie this close to t = 0 [s], and its first displacement to X = 0 [m]: the
#: paddle is built at rest at t = 0 (a stroke from 0.5 s was extrapolated back to 0 and jumped 3.1 cm in the
#: first step; one from X(0) = 2 cm moved the paddle 2 cm in 1 ms)
STROKE_T0_S = 1e-6
STROKE_X0_M = 1e-6
#: relative shortfall of a stroke's end time taken as rounding (float32 times: 6e-8)
STROKE_T_REL = 1e-6


def _stroke_seconds(time: xr.DataArray, path) -> np.ndarray:
    """A stroke file's time [s] from its raw values: units ``s`` / ``second(s)`` / ``seconds since <date>`` (the
    values are then seconds after that reference); other units are refused by name."""
    units = str(time.attrs.get("units", "s")).strip()
    head = units.split(" since ")[0].strip().lower()
    if head not in ("s", "sec", "second", "seconds"):
        raise ValueError(f"near_field.wavemaker.stroke_file: time units {units!r} in {path} are not seconds")
    return np.asarray(time.values, np.float64)


def _check_stroke(t, X, V, eta_target, t_end: float, path) -> None:
    """Refuse (``ValueError`` naming the key) a stroke history that cannot drive the run from rest at t = 0 to
    ``t_end`` (the run's duration_s + dt_max_s: its last step may overshoot by up to a step; a float32 record
    may fall short by its rounding, STROKE_T_REL)."""
    key = f"near_field.wavemaker.stroke_file ({path})"
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"{key}: needs at least two time samples, has {t.size}")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise ValueError(f"{key}: time must be finite and strictly increasing")
    if abs(t[0]) > STROKE_T0_S:
        raise ValueError(f"{key}: time must start at 0 s (the paddle starts at rest), starts at {t[0]:g} s")
    if t[-1] < t_end - STROKE_T_REL * max(1.0, t_end):
        raise ValueError(f"{key}: the stroke ends at t = {t[-1]:.9g} s; the run needs it to {t_end:.9g} s (duration_s "
                         f"+ numerics.dt_max_s: the last step may overshoot by up to a step)")
    for name, v in (("X", X), ("V", V), ("eta_target", eta_target)):
        if not np.all(np.isfinite(v)):
            raise ValueError(f"{key}: {name} holds NaN or inf")
    if X.size and np.abs(X[0]).max() > STROKE_X0_M:
        raise ValueError(f"{key}: X must start at 0 m (the paddle is built at rest), X(0) reaches "
                         f"{np.abs(X[0]).max():g} m")


def mean_period(t: np.ndarray, eta: np.ndarray, fallback: float = 10.0) -> float:
    """Mean zero-up-crossing period of eta(t) [s]; ``fallback`` when it has fewer than two crossings."""
    e = eta - eta.mean() if eta.size else eta
    up = np.flatnonzero((e[:-1] < 0) & (e[1:] >= 0))
    return float((t[up[-1]] - t[up[0]]) / (len(up) - 1)) if len(up) >= 2 else fallback


def absorption_velocity(eta_measured: float, eta_target: float, depth: float, g: float) -> float:
    """u_c = -(eta_measured - eta_target) sqrt(g/h): linear long-wave active absorption for a paddle with the
    water on its +x side (a surplus of water in front of it pulls the paddle back)."""
    return -(eta_measured - eta_target) * np.sqrt(g / depth)
