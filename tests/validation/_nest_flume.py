"""The CI nest's flume, shared by tests/validation/test_coupling_nest_mps.py (flexible wall),
tests/validation/test_coupling_nest_mps_piston.py (rigid piston) and the studies benchmarks/nest_wave_decay_study.py
and benchmarks/mps_standing_wave_study.py --nest.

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
d0 = 0.01 m (h/d0 = 15, L/d0 = 68, H/d0 = 2.8), dt_max 4e-3 s (175 steps per period), a 3.2 m flume, ~1 620 MPS
steps per run (~70 s on one thread); ``FULL`` (``-m long``): the same waves at d0 = 0.0075 m (h/d0 = 20, L/d0 =
90) -- a resolution step, the CI case already being the issue's statement (2 L); ~1 670 steps per run (~2 min) at
4 ms until 2026-12-24, at 3 ms since (the model's celerity bound, 3.09 ms there).
Until 2026-12-21 both ran at dt 1.65 / 1.24 ms, the celerity bound alpha_dt d0 / sqrt(g H) the model had then
(3 933 / 5 243 steps); at 4 ms the three CI realisations gave the same heights within their scatter (the
measured levels in test_coupling_nest_mps.py and test_coupling_nest_mps_piston_biesel.py; mps/README.md "Time step").

Realisations (since 2026-12-19): one run is one chaotic realisation of the particle field, and at CI size a
3-period window at one gauge scatters by sd 0.02-0.04 from run to run (five runs per kind and setting,
2026-12-19: flexible 0.86-0.97 at 1 L, 0.90-1.01 at 2 L).  ``realisations`` therefore runs each kind at the three
``realisations_dt_max`` of its flume (CI 3.9 / 4.0 / 4.1 ms; FULL 2.95 / 3.0 / 3.05 ms since 2026-12-24, under
the model's celerity bound of 3.09 ms there; they set dt, except where the particle-speed Courant bound
alpha_dt d0 / max|u| binds for a few steps): the same physics with a step 1.7-2.5 % apart, which is enough to give
another realisation.  The tests judge the mean of the three ratios.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from coupling.formulas import piston_flux_matching_ratio, spectral_parameters, wavenumber
from coupling.pipeline import run_nest
from coupling.scene import Scene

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
    #: dt_max values of the realisations (module doc)
    realisations_dt_max: tuple = (3.9e-3, 4.0e-3, 4.1e-3)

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
        # the far field runs on T_d = 8 T past the window: the drift filter's margin (coupling.pipeline.drift_period)
        far = dict(duration_s=self.t_start + self.duration + 2.0 + 8 * self.T,
                   x_min_m=0.0, x_max_m=self.xs + 2 * self.L + 4.0,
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
        # kind: "flexible", "piston" (flux matching) or "piston_biesel" (the piston with piston_correction biesel)
        nest = dict(section="wall", wavemaker=kind.split("_")[0], t_start_s=self.t_start, ramp_s=self.ramp_periods * self.T)
        if kind == "piston_biesel":
            nest["piston_correction"] = "biesel"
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


CI = Flume("ci", h=0.15, T=0.7, Hw=0.03, d0=0.01, flume=3.2, dt_max=4e-3, n_periods=3)
#: FULL below the model's celerity bound 0.5 d0 / sqrt(g h) = 3.09 ms (mps/README.md "Time step: the celerity bound"):
#: realisations at 3.9-4.1 ms would all run at 3.09 ms, the same bits three times
FULL = Flume("full", h=0.15, T=0.7, Hw=0.03, d0=0.0075, flume=3.2, dt_max=3e-3, n_periods=3,
             realisations_dt_max=(2.95e-3, 3.0e-3, 3.05e-3))


def realisations(fl: Flume, kind: str, out_root: Path) -> dict:
    """Run ``fl`` with each of its ``realisations_dt_max``; per gauge the mean ratio H_mps / H_far (``ratio``), its
    sample standard deviation (``sd``) and the single ratios (``ratios``), and the runs' step counts."""
    runs = []
    for dt in fl.realisations_dt_max:
        f = dataclasses.replace(fl, dt_max=dt)
        out = Path(out_root) / f"dt_max_{dt * 1e3:.2f}ms"
        r = run_and_measure(f, kind, out)
        report(f, kind, r)
        runs.append(r)
    res = {"steps": [r["steps"] for r in runs], "wall_s": sum(r["wall_s"] for r in runs)}
    for name in fl.gauges:
        ratios = [float(r[name]["ratio"]) for r in runs]
        res[name] = dict(ratio=float(np.mean(ratios)), sd=float(np.std(ratios, ddof=1)), ratios=ratios)
    print(f"{fl.name} {kind}: mean of {len(runs)} realisations " + " | ".join(
        f"{n} {res[n]['ratio']:.3f} (sd {res[n]['sd']:.3f}; " + ", ".join(f"{x:.3f}" for x in res[n]["ratios"]) + ")"
        for n in fl.gauges) + f" | Biesel piston expectation {float(piston_flux_matching_ratio(fl.kh)):.3f}")
    return res


GUARD_MARGIN = 0.05


def guard(r: dict, measured: tuple) -> None:
    """The measured level (mean ratios at 1 L, 2 L) holds within GUARD_MARGIN (a regression in the wavemaker or
    the MPS damping shows up here), and no gauge reads more than the far field plus the 10 % target."""
    for name, level in zip(("g1L", "g2L"), measured):
        assert r[name]["ratio"] >= level - GUARD_MARGIN, name
        assert r[name]["ratio"] <= 1.10, name


def kind_fixtures(kind: str):
    """The module-scoped fixtures ``ci`` and ``full`` of one wavemaker kind (the realisations at CI and FULL
    size); a test module binds them as ``ci, full = kind_fixtures("piston")``."""

    @pytest.fixture(scope="module")
    def ci(tmp_path_factory):
        return realisations(CI, kind, tmp_path_factory.mktemp(f"ci_{kind}"))

    @pytest.fixture(scope="module")
    def full(tmp_path_factory):
        return realisations(FULL, kind, tmp_path_factory.mktemp(f"full_{kind}"))

    return ci, full
