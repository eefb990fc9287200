"""The nest judged by its one number (DESIGN.md "Coupler", issue 4): "the wave height at an MPS gauge two
wavelengths from the wall equals the far field's at the same x within 10 % (also for the piston, and say which
is closer and why)".

Far field: Boussinesq (Nwogu), flat bed of depth h, regular waves from the internal source at x = 3 m, the
coupling section 5 m down-wave, an absorbing right sponge behind the section and the far-field gauges (the
section sees incident waves only), cells of L / 50.  Near field: MPS, flat flume of the same depth, the paddle
at x = 0 driven by the stroke built from the section (coupling.pipeline.run_nest: the real far field, coupler
and near field, no absorption), a vertical end wall at x = flume length.  Gauges at 1 L and 2 L from the
paddle (MPS) and from the section (far field).

Window (near-field time, whole periods): from the arrival of the fully ramped wave at the gauge
(ramp + x / c_g + one period) until the end wall's reflection comes back to it ((2 l - x) / c_g minus half a
period); the far-field gauge is read over the same window shifted by the nest's t_start_s.
Height = spectral Hm0 in 0.7 ... 1.3 f over the window / sqrt(2) (regular wave).

Expectations: the flux-matched piston falls short by the Biesel factor (H/S)_Biesel / kh = 0.943 at
kh = 1.39 (coupling.formulas.piston_flux_matching_ratio: evanescent modes near the paddle take the rest of
its flux); the flexible wall moves with the Nwogu profile (within ~1 % of Airy's here) and should make the
far-field height, less what the MPS loses at its resolution.

Sizes: ``CI`` (default suite): h = 0.15 m, T = 0.7 s (kh = 1.39, L = 0.676 m), H = 28 mm at the section,
d0 = 0.01 m (h/d0 = 15, L/d0 = 68, H/d0 = 2.8), dt_max 2e-3 s, a 3.2 m flume, 3 242 MPS steps per kind;
``FULL`` (``-m long``): the same waves at d0 = 0.0075 m (h/d0 = 20, L/d0 = 90) -- a resolution step, the CI
case already being the issue's statement (2 L).

Which is closer (2026-12-18 evening, the pressure stage at r_k, numerics.pressure_stage_theta = 0, the default
since; README "Why the pressure stage at r_k"): the flexible wall at both gauges, 0.979 / 0.925 against the
piston's 0.858 / 0.835 at 1 L / 2 L -- the gap is Biesel's: the flux-matched piston feeds only the depth mean of
the far field's velocity and makes (H/S)_Biesel / kh = 0.943 of its height (evanescent modes take the rest of
the flux), the flexible wall feeds the Nwogu profile.  The flexible wall meets the 10 % target at CI size; the
piston misses it by about that factor.  What the MPS still loses: the seed's pressure stage at the predicted
positions r* had damped every mode of frequency w by exp(-pi w dt) per period (0.954 here, at dt = 1.65 ms),
which was most of the 0.943 per L below.

Which is closer (2026-12-16, corrected gradient; both kinds at CI size in the default suite): at 1 L the flexible
wall (0.898 against the piston's 0.850, whose Biesel shortfall 0.943 is about that gap: the flexible wall feeds
the Nwogu profile, the piston only its depth mean, and evanescent modes take the difference); at 2 L the piston
at CI size (0.702 against 0.625) and nearly a tie at FULL size (flexible 0.708, piston 0.699).  Why the drop from
1 L to 2 L (benchmarks/nest_wave_decay_study.py, 19 gauges, 2026-12-16): the MPS height decays smoothly by
0.86-0.87 per wavelength (flexible; piston 0.82), i.e. 0.90-0.91 per period at the group velocity -- the standing
wave's damping -- with the same rate at dt_max 1 ms and at d0 7.5 mm, plus 5-20 % wave-to-wave scatter that a
3-period window at one gauge picks up (the same case with a 0.76 mm different paddle drift reads 0.829 / 0.680).
So the 2 L numbers of the two kinds differ by less than that scatter, and the miss is the MPS damping (energy
booking: ~2/3 pressure stage, ~0.3 collisions), not the wavemaker or the gauge (the mass column agrees with the
gauge within 1 %).

Measured 2026-12-12 (``python -m pytest -s tests/validation/test_coupling_nest_mps.py [-m long]``), ratio
H_mps / H_far at 1 L, 2 L (far field 28.2, 28.0 mm):
  CI   flexible 0.410, 0.298;  piston 0.493, 0.307   (reproduced to the digit in three runs)
  CI   after the dt celerity bound, high-passed absorption and numba AMG (seeded, runs repeat to the bit;
       3 933 steps): flexible 0.548, 0.395;  piston 0.516, 0.302
  CI   with the corrected gradient (the default since 2026-12-12; README "Near-field defaults"): flexible
       0.865, 0.666 (H_mps 24.4 / 18.7 mm); the MPS mean level now -1.2 / +0.1 mm
  CI   corrected gradient with its repulsion outside the corrective matrix and the eigenvalue floor
       (2026-12-16, 3 933 steps): flexible 0.898, 0.625 (H_mps 25.3 / 17.5 mm)
  CI   with particle shifting and the repulsion at s = 1 (the defaults since 2026-12-18; README "Near-field
       defaults"): flexible 0.851, 0.822; piston 0.865, 0.807 -- at 2 L the flexible wall is closer, at 1 L the
       piston (by less than the +-0.07 scatter of one realisation); FULL (-m long) flexible 0.927, 0.869; piston
       0.870, 0.828 -- the flexible wall closer at both gauges, as Biesel's factor says it should be
  CI   after a203c74 (the AMG hierarchy rebuilt by excess iterations: another realisation, 2026-12-18 evening):
       flexible 0.872, 0.806; piston 0.808, 0.757 -- the flexible wall closer at both gauges this time
  -m long run, corrected gradient without shifting (2026-12-16): CI piston 0.850, 0.702 (in the default suite since); FULL (h/d0 = 20, 5 243 steps) flexible 0.766, 0.708,
       piston 0.816, 0.699 -- the flexible wall is closer at 2 L at FULL size, the piston at CI size
  CI with dt_max 1e-3 s (6 484 steps), flexible 0.505, 0.346
  FULL flexible 0.483, 0.357 and 0.462, 0.312 (two runs: 3 242 / 3 314 steps -- not reproducible at this
       size: pyamg's set-up drew an unseeded random vector, fixed since);
       piston 0.476, 0.356 and 0.495, 0.349 (3 242 / 3 275 steps)
  CI   with the pressure stage at r_k (theta = 0, the default since 2026-12-18 evening): flexible 0.979, 0.925
       (H_mps 27.60 / 25.87 mm; a first run with the paddle at t + dt during the pressure stage 0.913, 0.938);
       piston 0.858, 0.835 -- the flexible CI target is MET, the piston's still missed (Biesel's 0.943);
       after c068a5c (another realisation): flexible 0.970, 0.914; piston 0.855, 0.901 (the piston inside 10 %
       at 2 L by 0.001: at CI size it sits on the edge, the flexible wall is closer at both gauges in every run);
  FULL with theta = 0 (-m long, 5 243 steps): flexible 0.926, 0.960; piston 0.882, 0.906 -- both MET at 2 L;
       after c068a5c flexible 0.945, 0.974; piston 0.884, 0.949
  CI flexible at theta = 0, other realisations (benchmarks/mps_standing_wave_study.py --nest --set
       numerics.dt_max_s=0.0019 / 0.0021): 0.909, 0.938 / 0.861, 0.907 -- at 2 L 0.907-0.938 over three runs;
       benchmarks/nest_wave_decay_study.py (19 gauges, 0.25-2.5 L): the MPS height decays 0.992 per L (0.943 at
       theta = 1), the energy flux 0.983; the fitted ratio at the paddle is 0.922, so what is left is lost at the
       paddle, not on the way.  The stroke is not the cause: its layer velocities are 0.96-1.02 of Airy's for
       the section's own elevation, in phase within 0.001 rad (stroke.nc of that run).  The MPS wave runs fast:
       the first-harmonic phase over the 19 gauges gives k = 0.964 k_lin, c = 1.037 c_lin (the far field 0.998;
       the standing wave's period is 0.978 T_lin), and a flux-driven paddle makes a wave lower by about c_lin / c
       (the long-wave limit H = 2 Q / c): ~0.96 of the 0.92 at the paddle.  Why the MPS wave is fast is not
       isolated (not the second Dirichlet row: beta 0.92 left the standing wave's period at 0.979 T_lin)
Until then (theta = 1): the 10 % target is missed at both sizes (strict xfail with these numbers; guards hold the lowest measured
level).  The loss is the MPS's own and falls with both d0 and dt: about half the height is missing already
at 1 L, then 25-38 % goes over the next wavelength; d0 0.01 -> 0.0075 m raised the 2 L ratio 0.30 -> 0.31-0.36,
dt_max 2e-3 -> 1e-3 s 0.30 -> 0.35.  It is not the coupler's (its stroke follows linear theory for the
section's own wave within the 5 % tests/validation/test_coupling_far_isolation.py checks).  The CI size keeps
dt_max 2e-3 s to stay near 2 min per kind.  The MPS water also settles: its mean level over the window sits
2-5 mm (a quarter to half a d0) below still water.

Which is closer: with the current code the flexible wall (CI: 0.548 vs 0.516 at 1 L, 0.395 vs 0.302 at 2 L),
as the Biesel factor says it should.  Before (older code): the piston, by less than the run-to-run spread -- at 2 L piston 0.307 vs flexible 0.298
(CI), 0.349-0.356 vs 0.312-0.357 (FULL); at 1 L the piston is ahead at d0 = 0.01 m (0.493 vs 0.410), within
the spread at d0 = 0.0075 m (0.476-0.495 vs 0.462-0.483).  The 6 % the
Biesel factor predicts in favour of the flexible wall is buried under the MPS's 50-70 % loss; at d0 = 0.01 m
the flexible wall's 15 layers, sheared against each other, presumably make less wave than the rigid piston
next to the paddle (not measured there), a difference that shrinks into the spread at d0 = 0.0075 m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
import xarray as xr

pytest.importorskip("boussinesq.model")
pytest.importorskip("mps.model")

from coupling.formulas import piston_flux_matching_ratio, spectral_parameters, wavenumber  # noqa: E402
from coupling.pipeline import run_nest  # noqa: E402
from coupling.scene import Scene  # noqa: E402

G = 9.81


@dataclass(frozen=True)
class Flume:
    """One nest configuration (all lengths [m], times [s])."""

    name: str
    h: float  # still-water depth
    T: float  # wave period
    Hw: float  # target wave height of the far-field source
    d0: float  # MPS particle spacing
    flume: float  # MPS flume length (paddle at 0, end wall at `flume`)
    dt_max: float  # MPS dt_max_s
    ramp_periods: float = 2.0  # nest ramp [T]
    n_periods: int = 4  # length of the measuring window [T] (shortened if the reflection comes first)
    xs: float = 8.0  # far-field coupling section (5 m from the source at x = 3 m)

    @property
    def k(self) -> float:
        return float(wavenumber(2 * np.pi / self.T, self.h))

    @property
    def L(self) -> float:
        return 2 * np.pi / self.k

    @property
    def kh(self) -> float:
        return self.k * self.h

    @property
    def cg(self) -> float:
        kh2 = 2 * self.kh
        return 0.5 * (1 + kh2 / math.sinh(kh2)) * self.L / self.T

    @property
    def far_dx(self) -> float:
        """Far-field cell size: L / 50 (at L / 22 the far field's own numerical damping took half the
        height over the 9 m from the source to the section, measured)."""
        return min(0.03, self.L / 50)

    @property
    def gauges(self) -> dict[str, float]:
        return {"g1L": round(self.L, 3), "g2L": round(2 * self.L, 3)}

    def window(self, x: float) -> tuple[float, float]:
        """Whole-period window [s, near-field time] at distance x from the paddle (see the module doc)."""
        t0 = self.ramp_periods * self.T + x / self.cg + self.T
        t_refl = (2 * self.flume - x) / self.cg - 0.5 * self.T
        n = min(self.n_periods, int(math.floor((t_refl - t0) / self.T + 1e-9)))
        return t0, t0 + n * self.T

    @property
    def duration(self) -> float:
        return max(self.window(x)[1] for x in self.gauges.values()) + 0.2

    @property
    def t_start(self) -> float:
        """Far-field time of near-field t = 0: the ramped source wave has passed the section."""
        return math.ceil((self.xs - 3.0) / self.cg + 4 * self.T)

    def scene(self, kind: str) -> Scene:
        h, d0 = self.h, self.d0
        top = round(h + 0.2, 6)
        far = dict(duration_s=self.t_start + self.duration + 2.0, x_min_m=0.0, x_max_m=self.xs + 2 * self.L + 4.0,
                   dx_m=self.far_dx, bathymetry=[[0.0, h], [self.xs + 2 * self.L + 4.0, h]],
                   wavemaker=dict(type="regular", x_m=3.0, period_s=self.T, height_m=self.Hw, ramp_s=3 * self.T),
                   sponges=dict(left=dict(width_m=2.0), right=dict(width_m=3.0)),
                   sections=[dict(name="wall", x_m=self.xs)],
                   gauges=[dict(name=n, x_m=self.xs + x) for n, x in self.gauges.items()])
        near = dict(duration_s=self.duration, particle_spacing_m=d0,
                    domain=dict(x_min_m=-0.4, x_max_m=self.flume + 0.2, z_min_m=-0.1, z_max_m=top + 0.2),
                    fluid_regions=[dict(box_m=[0.0, self.flume, 0.0, h])],
                    walls=[dict(box_m=[-0.4, self.flume + 0.2, -0.1, 0.0]),
                           dict(box_m=[self.flume, self.flume + 0.2, 0.0, top])],
                    wavemaker=dict(region=dict(box_m=[-0.1, 0.0, 0.0, top]), still_water_level_m=h,
                                   max_back_m=0.3, max_forward_m=0.3),
                    numerics=dict(dt_max_s=self.dt_max),
                    probe_interval_s=0.01,
                    probes=[dict(kind="gauge", name=n, x_m=x, still_water_level_m=h) for n, x in self.gauges.items()])
        nest = dict(section="wall", wavemaker=kind, t_start_s=self.t_start, ramp_s=self.ramp_periods * self.T)
        return Scene.model_validate(dict(name=f"nest_{self.name}_{kind}", far_field=far, near_field=near, nest=nest))


def height(t, eta, t0, t1, T):
    """Regular-wave height over [t0, t1): spectral Hm0 in 0.7 ... 1.3 / T, divided by sqrt(2)."""
    m = (t >= t0 - 1e-9) & (t < t1 - 1e-9)
    dt = float(np.median(np.diff(t[m])))
    sp = spectral_parameters(eta[m], dt, f_min_hz=0.7 / T, f_max_hz=1.3 / T)
    return sp.Hm0_m / np.sqrt(2.0)


def run_and_measure(fl: Flume, kind: str, out) -> dict:
    """Run the nest; return per gauge (H_far, H_mps, ratio, window) and the run's step count."""
    sc = fl.scene(kind)
    s = run_nest(sc, out, sc.model_dump_json(), progress=False)
    assert s["diverged"] is None, s["diverged"]
    res = {"steps": s["steps"], "wall_s": s["wall_s"]}
    with xr.open_dataset(out / "probes.nc") as nf, xr.open_dataset(out / "far_field" / "probes.nc") as ff:
        for name, x in fl.gauges.items():
            w = fl.window(x)
            H_mps = height(nf.time.values, nf[name].values, *w, fl.T)
            g = ff.sel(gauge=name)
            H_far = height(g.time.values - fl.t_start, g.eta.values, *w, fl.T)
            m = (nf.time.values >= w[0]) & (nf.time.values < w[1])
            res[name] = dict(x=x, window=w, H_far=H_far, H_mps=H_mps, ratio=H_mps / H_far,
                             mean_mps=float(nf[name].values[m].mean()))
    return res


def report(fl: Flume, kind: str, r: dict) -> str:
    bie = float(piston_flux_matching_ratio(fl.kh))
    parts = [f"{fl.name} {kind:8s} kh={fl.kh:.2f} L={fl.L:.3f} m h/d0={fl.h / fl.d0:.0f} "
             f"steps={r['steps']} wall={r['wall_s']:.0f} s"]
    for name in fl.gauges:
        g = r[name]
        parts.append(f"{name}(x={g['x']:.2f} m, {g['window'][0]:.1f}-{g['window'][1]:.1f} s): "
                     f"H_far={g['H_far'] * 1e3:.2f} mm H_mps={g['H_mps'] * 1e3:.2f} mm ratio={g['ratio']:.3f} "
                     f"(MPS mean level {g['mean_mps'] * 1e3:+.1f} mm)")
    parts.append(f"Biesel piston expectation {bie:.3f}")
    line = " | ".join(parts)
    print(line)
    return line


CI = Flume("ci", h=0.15, T=0.7, Hw=0.03, d0=0.01, flume=3.2, dt_max=2e-3, n_periods=3)
FULL = Flume("full", h=0.15, T=0.7, Hw=0.03, d0=0.0075, flume=3.2, dt_max=2e-3, n_periods=3)


KINDS = ("flexible", "piston")

#: measured ratios H_mps / H_far (1 L, 2 L), see the xfail reasons; the guards sit 0.05 below them
# flexible: the corrected-gradient default (2026-12-16, 3 933 steps; 0.865, 0.666 with its first form); with the antisymmetric gradient 0.548, 0.395
# (seeded numba AMG), 0.579, 0.342 (Jacobi), 0.410, 0.298 (before the dt celerity bound).
# piston CI and FULL (-m long then), corrected gradient 2026-12-16: CI piston 0.850, 0.702; FULL flexible 0.766, 0.708,
# piston 0.816, 0.699 (antisymmetric: CI piston 0.516, 0.302; FULL lowest of two runs 0.462, 0.312 / 0.476, 0.349)
# after 748dffa (same day, faster neighbour search / AMG threshold / wall guard: different round-off, so a
# different chaotic realisation): flexible 0.887, 0.750; piston 0.890, 0.746 -- the +-0.07 scatter of one
# 3-period window (benchmarks/nest_wave_decay_study.py); the guards hold the lowest of the runs
# with particle shifting and repulsion s = 1 (the defaults since 2026-12-18): flexible 0.851, 0.822; piston 0.865,
# 0.807 (decay study: 0.943 per L over 19 gauges, against 0.86-0.87 before); the 1 L guards stay on the lowest
# of all runs with the corrected gradient, the 2 L guards move up to these runs; after a203c74 (AMG rebuilt by
# excess iterations: the same tolerance, another realisation, 2026-12-18 evening): flexible 0.872, 0.806; piston
# 0.808, 0.757 -- the guards hold the lowest runs with shifting
# with the pressure stage at r_k (numerics.pressure_stage_theta = 0, the default since 2026-12-18 evening; README
# "Why the pressure stage at r_k"): flexible 0.979, 0.925; piston 0.858, 0.835 (and flexible 0.913, 0.938 in a
# first run whose paddle stood at t + dt during the pressure stage); after c068a5c (Cholesky coarse inverse: new
# round-off, another realisation) flexible 0.970, 0.914; piston 0.855, 0.901; the guards hold the lowest of these
MEASURED_CI = {"flexible": (0.913, 0.914), "piston": (0.855, 0.835)}
# FULL with shifting (-m long, 2026-12-18): flexible 0.927, 0.869; piston 0.870, 0.828 (5 243 steps)
# FULL with the pressure stage at r_k (theta = 0, 2026-12-18 evening): flexible 0.926, 0.960; piston 0.882, 0.906 --
# both inside the 10 % target at 2 L; after c068a5c (another realisation): flexible 0.945, 0.974; piston 0.884, 0.949
# (the guards keep the first, lower run)
MEASURED_FULL = {"flexible": (0.926, 0.960), "piston": (0.882, 0.906)}
GUARD_MARGIN = 0.05


def _runs(fl: Flume, tmp_path_factory, kinds=KINDS) -> dict:
    out = {}
    for kind in kinds:
        r = run_and_measure(fl, kind, tmp_path_factory.mktemp(f"{fl.name}_{kind}"))
        report(fl, kind, r)
        out[kind] = r
    if len(out) < 2:
        return out
    closer = min(KINDS, key=lambda k: abs(out[k]["g2L"]["ratio"] - 1.0))
    print(f"{fl.name}: closer to the far field at 2 L: {closer} "
          f"(flexible {out['flexible']['g2L']['ratio']:.3f}, piston {out['piston']['g2L']['ratio']:.3f}, "
          f"Biesel piston expectation {float(piston_flux_matching_ratio(fl.kh)):.3f})")
    return out


#: the default suite runs both kinds at CI size (~2 min each; the suite was 8.3 min without the piston on the
#: idle box, 2026-12-16), so CI says which is closer; from 55ee30d until then the piston ran with ``-m long``
@pytest.fixture(scope="module")
def ci_runs(tmp_path_factory):
    return _runs(CI, tmp_path_factory)


@pytest.fixture(scope="module")
def full_runs(tmp_path_factory):
    return _runs(FULL, tmp_path_factory)


def _guard(r: dict, measured: tuple) -> None:
    """The measured level holds (a regression in the wavemaker or the MPS damping shows up here), and no
    gauge reads more than the far field plus the 10 % target."""
    for name, level in zip(("g1L", "g2L"), measured):
        assert r[name]["ratio"] >= level - GUARD_MARGIN, name
        assert r[name]["ratio"] <= 1.10, name


def test_ci_nest_height_holds_its_measured_level(ci_runs):
    _guard(ci_runs["flexible"], MEASURED_CI["flexible"])


def test_ci_size_piston_holds_its_measured_level(ci_runs):
    _guard(ci_runs["piston"], MEASURED_CI["piston"])


def test_ci_nest_height_two_wavelengths_from_wall_within_10_percent(ci_runs):
    assert ci_runs["flexible"]["g2L"]["ratio"] == pytest.approx(1.0, abs=0.10)


# The piston at CI size with the pressure stage at r_k: 0.835 at 2 L in the first realisation (a strict xfail then),
# 0.901 after c068a5c (new round-off) -- inside the target by 0.001, i.e. ON THE EDGE: another realisation may
# turn this red; re-measure and mark it with the number then (0.757 / 0.807 with the seed's r*, theta = 1)
def test_ci_size_piston_two_wavelengths_from_wall_within_10_percent(ci_runs):
    assert ci_runs["piston"]["g2L"]["ratio"] == pytest.approx(1.0, abs=0.10)


@pytest.mark.long
@pytest.mark.parametrize("kind", KINDS)
def test_full_nest_height_holds_its_measured_level(full_runs, kind):
    _guard(full_runs[kind], MEASURED_FULL[kind])


@pytest.mark.long
@pytest.mark.parametrize("kind", KINDS)
def test_full_nest_height_two_wavelengths_from_wall_within_10_percent(full_runs, kind):
    assert full_runs[kind]["g2L"]["ratio"] == pytest.approx(1.0, abs=0.10)
