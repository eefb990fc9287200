"""Where does the CI nest's wave height go between 1 L and 2 L?  (issue 4 target; study, 2026-12-16)

Runs the CI nest of tests/validation/test_coupling_nest_mps.py (tests/validation/_nest_flume.py: its ``Flume``/``CI`` scene, its window rule
``Flume.window(x)`` and its ``height()``), with gauges every L/8 from L/4 to 5 L/2 in both the far field and
the MPS near field, and records the whole fluid state (x, z, u, w, p, n) every probe interval (0.01 s) through
a hook on the model's own ``_sample`` (the model is not changed).  From that state it rebuilds, on a grid
every 2 d0 along the flume, five surface estimates:

* ``top``  -- the mps/probes.py Gauge operator (highest non-spray fluid particle within d0 of x, + d0/2);
* ``sint`` -- the top non-spray particle of the strip [x - 2 d0, x) and of [x, x + 2 d0), z interpolated
  linearly to x, + d0/2 (surface particles interpolated at x);
* ``col``  -- the water column from the particle count: eta = d0^2 sum_i W(x_i - x) - h, W a Hann window of
  half-width 3 d0 and unit integral (mass per unit length; transfer 0.995 at k; no surface detection at all);
* ``pbot`` -- bottom pressure: mean p of the lowest fluid row (z < 1.5 d0) within 2 d0, converted with linear
  theory, eta = (p/(rho g) - (h - z_b)) cosh(kh) / cosh(k z_b);
* ``flux`` -- the depth-integrated flux Q = d0^2 sum_i W u_i, read as eta = Q k / omega (linear progressive
  wave); since mass is conserved particle by particle, H_flux / H_col is the MPS phase speed over Airy's.

Heights: ``H`` = the test's ``height()`` (spectral, 0.7-1.3 f, over window(x)); ``A1``/``A2`` = amplitudes of
the first/second harmonic from a least-squares fit m + sum_n (a_n cos n w t + b_n sin n w t), n = 1..3, over
the same window (2 A1 = H for a sine); ``H2`` = the second-harmonic spectral height (band 1.7-2.3 f).  Per
wave heights are zero-down-crossing heights of the gauge record.

Also: ``--energy`` books the fluid's energy change to the stages of the step (explicit / pressure / collision,
the hooks of benchmarks/mps_standing_wave_study.py's ``Instrumented``; the run stays bit-identical), and [5] prints
the wave energy flux d0^2 sum W (p + rho |v|^2/2 + rho g (z - h)) u through x.  The recorded state
(~100 MB per run, OUT/state.npz) is not part of the repository.

Commands (one thread, one run at a time; 2-4 min of near field per run on the shared box, 100-250 s):

    NUMBA_NUM_THREADS=1 python benchmarks/nest_wave_decay_study.py run --out DIR                          # A
    NUMBA_NUM_THREADS=1 python benchmarks/nest_wave_decay_study.py run --out DIR --eighths 8 16 --until 0  # B
    NUMBA_NUM_THREADS=1 python benchmarks/nest_wave_decay_study.py run --out DIR --dt-max 1e-3             # C
    NUMBA_NUM_THREADS=1 python benchmarks/nest_wave_decay_study.py run --out DIR --kind piston             # D
    NUMBA_NUM_THREADS=1 python benchmarks/nest_wave_decay_study.py run --out DIR --d0 0.0075               # E
    NUMBA_NUM_THREADS=1 python benchmarks/nest_wave_decay_study.py run --out DIR --energy                  # F
    NUMBA_NUM_THREADS=1 python benchmarks/nest_wave_decay_study.py run --out DIR --set collision.restitution=0.8
    python benchmarks/nest_wave_decay_study.py analyse DIR
    python benchmarks/nest_wave_decay_study.py compare DIR_A DIR_B DIR_C DIR_D DIR_E
    (``run`` analyses too; ``--until`` [s] is the near-field duration, default 8 s: past every window, up to the
    end wall's reflection reaching 2 L at 7.8 s; ``--until 0 --eighths 8 16`` is exactly the test's run;
    ``--set KEY=VALUE`` overrides a near_field option, VALUE read as YAML, as in
    benchmarks/mps_standing_wave_study.py; the scene goes through a dump/validate round trip only when set.)

Measured 2026-12-16 (runs A-F above; the script ran from a ``git archive`` export of ce66eb5, because the checkout
had another engineer's uncommitted edits in mps/ at the time).  Test rule H_mps/H_far at 1 L, 2 L; "grid rate" =
exponential fit of 2|A1| of the column estimate on the 2 d0 grid from 0.25 L to 2.9 L (windows of >= 2 periods);
"gauge rate" = the same fit of the 19 gauge heights H (test's height()), 0.25-2.5 L; "per period" = the grid rate
as a damping in time at c_g, r^(c_g T / L) (the envelope needs L / c_g = 1.49 T to travel one wavelength):

    run                        steps  near s  1 L    2 L    gauge rate  grid rate  per period  fit at x = 0
    A flexible, until 8 s      4853   153     0.829  0.680  0.874       0.863      0.906       0.974
    B flexible, = the test     3933    82     0.898  0.625  -           0.859      0.903       -
    C flexible, dt_max 1 ms    8000   161     0.793  0.770  0.893       0.866      0.908       0.920
    D piston                   4853   109     0.821  0.571  0.833       0.823      0.877       0.918
    E flexible, d0 7.5 mm      6470   251     0.880  0.754  0.873       0.845      0.893       0.992
    F = A with --energy        4853   102     0.829  0.680  (bit-identical to A: the hooks do not perturb)

B reproduces the test's 0.898 / 0.625 to the digit.  A differs from B only in the length of the stroke record
(the drift high-pass of coupling/stroke.py sees a longer far-field record): its paddle drifts differently by at
most 0.76 mm over the test's run (0.08 d0, a slow offset; the waves in stroke.nc are the same), and that moves
the two test numbers by -0.07 / +0.06.
Far field, all runs: H 27.8-28.3 mm at the 19 gauges, rate 0.993 per L, rms ln-residual 0.001.

1. Smooth or modulated?  Smooth on average, noisy in detail, and no beat.  MPS H(x) follows one exponential of
   0.86-0.87 per L (flexible; grid rates of A, B, C within 0.007 of each other) with an rms ln-residual of
   0.035-0.067 (neighbouring gauges jump by 5-10 %: A 0.954 at 0.5 L, 0.892 at 0.625 L; 0.809 at 1.125 L,
   0.902 at 1.25 L).  That jagged part is not a fixed pattern: the residuals of A, B, C correlate by
   -0.30 ... +0.15 between runs (compare), and a partial standing wave (cos/sin 2kx term) takes amplitude
   0.007-0.037 only (Kr ~ 0.01-0.04);
   the residual's "best" wavelength wanders (0.29-0.50 m) between runs.  The far field has no modulation (0.001).
   The second harmonic (1.7-2.3 f) is strongly modulated in the MPS (0.1-7.3 mm along x, best length 0.44-0.69 m;
   bound-free beat, linear theory 0.44 m) but steady in the far field (3.1-3.4 mm); it is outside the test's band.
   What makes the test's two numbers jump is temporal: the MPS wave train is irregular from wave to wave.  The
   one-period amplitude at a fixed x scatters by std/mean 0.05-0.12 up to 1.25 L and 0.03-0.20 (mostly 0.10-0.17)
   at 1.5-2.5 L (A: 0.071 at 0.24 L, 0.066 at 1 L, 0.162 at 2 L, column estimate; far field 0.001-0.011; the
   stroke.nc wave heights are constant to 1.5 % after the ramp), so a 3-period window at one gauge carries
   ~+-5-10 % of noise.  The MPS wave is also 4-5 % fast (phase-fitted k = 0.949-0.965 k_Airy; 40-46 deg ahead of
   the far field at 2.5 L).
2. The gauge operator is not it.  Three surface estimates agree: over the grid, interpolated surface / gauge
   0.993-0.998 (std 0.02-0.03), particle-count column / gauge 0.992-0.998 (std 0.02-0.03), with the same decay
   (A: gauge 0.859, interpolated 0.862, column 0.863 per L); at 1 L / 2 L (A) gauge 22.86 / 19.42 mm, interpolated
   22.23 / 19.03, column 22.51 / 19.51 (B: 25.44 / 17.86, 25.36 / 18.27, 25.18 / 19.12).  The column estimate
   counts mass and detects no surface, so the height is really missing.  Subsurface estimates read higher and
   decay a little slower: bottom pressure with linear theory 1.12-1.23 x the gauge (rate 0.82-0.91 per L), the
   flux Q k / omega 1.06-1.08 x (0.85-0.89 per L; Q/eta = the MPS phase speed, 5 % fast), and the measured energy
   flux is 1.1-1.5 x rho g H^2 c_g / 8 of the column height (A: 0.61 W/m at 0.25 L, 0.46 at 2 L, 0.40 at 2.5 L;
   0.827 per L, i.e. 0.91 per L as a height) -- the MPS wave's interior carries more than its surface shows; not
   pursued further.
3. No late arrival.  Zero-down-crossing heights at 2 L (gauge): A 21.9, 22.6, 24.7*, 23.6*, 16.2, 28.2, 27.7 mm
   (* inside the window; the end wall's reflection reaches 2 L at 7.8 s), B 19.8, 23.9, 24.3*, 21.4*, 22.0,
   far field 27.1-28.8 from 2.9 s on: single low waves that differ from run to run, not a loss that grows late.
   The spatial decay fitted at common one-period times (0.25 L to where the wave is fully there) scatters
   0.78-1.00 (A), 0.68-0.91 (B), 0.68-0.93 (C), 0.82-0.95 (E, after 3.5 s) with no trend in time.
4. Levels.  Mass is exact (4 800 particles, <= 2 flagged as spray; flume-mean column level within +-0.1 mm).  The
   gauge's mean over the windows is -0.3 ... -1.8 mm in A (far field -0.35 ... -0.37 mm, its set-down), +0.06 /
   +0.03 mm at 1 L / 2 L in B: the surface row settles ~1.4 mm (0.14 d0) in the first period (flume-mean gauge
   level -1.45 mm, mean n/n0 0.9815) and loosens back to -0.55 mm by 7 s (fluid centre of mass +0.48 mm).  The
   paddle's mean position drifts -0.9 mm (first period) -> +1.0 ... +1.3 mm (stroke.nc mean +0.70 mm flexible,
   +0.98 mm piston), 0.1 d0: it shifts the level by < 0.1 mm.  Neither drifts enough to matter.

Energy (F, t = 2.8-7.7 s, once the waves fill the flume): the paddle delivers ~0.53-0.81 W/m (flux at 0.1 m);
collisions remove 0.087-0.114 W/m, the explicit stage (viscosity) 0.013-0.015 W/m, and the pressure stage books
+0.15 ... +1.12 W/m (paddle work minus its own losses; with the flux at 0.1 m as the paddle's work it loses
~0.25 W/m over 4.2-6.3 s).  So roughly 2/3 of the dissipation is in the pressure stage (0.25 W/m), 0.29 in the
collisions (0.106), 0.04 viscous (0.014).  Total ~0.37 W/m against the first-harmonic wave energy in the
flume (1.54): 0.92 of the amplitude kept per period, close to the 0.90-0.91 of the height profiles.

Reading: the progressive wave loses what the standing wave loses.  13-14 % per wavelength is 0.90-0.91 per
period in time (energy travels at c_g = 0.67 c), inside the standing-wave test's 0.88-0.95 per period; it does not
depend on dt (C: 1.65x the steps, same rate) and hardly on d0 at this size (E).  The 30 % between the test's
1 L and 2 L numbers is that ~13 % plus the wave-to-wave scatter of the MPS train sampled by two 3-period windows
(A, B, C give a 1 L -> 2 L drop of 18 %, 30 % and 3 %).  The piston decays a little faster (0.82 per L) than the
flexible wall (0.86), so "the flexible wave loses more between 1 L and 2 L" in the test is that scatter too.

Not done here (next): judge the nest in tests/validation/test_coupling_nest_mps.py by an exponential fit over
many gauges evaluated at 2 L (reproducible to ~0.005 per L between realizations) instead of one 3-period window
at one gauge (+-0.07 between realizations); and attack the damping where it is booked -- the pressure stage
(~2/3) and the collision model (~0.3; mps/options.py Collision: distance_ratio 0.5, restitution 0.2) -- measured
with this script's grid rate rather than the two test numbers.

Collision study 2026-12-16 (``--set``, from a ``git archive`` of 9cb4634; benchmarks/mps_standing_wave_study.py
docstring for the standing wave, hydrostatic and dam-break side).  All flexible, until 8 s, e = collision
restitution (distance_ratio 0.5; the e 0.2 runs pass ``--set collision.restitution=0.2`` so that every scene takes
the same round trip); gauge rate = fit of the 19 gauge heights 0.25-2.5 L, grid rate = 'col' on the 2 d0 grid
(compare), collision / explicit booked over 4.2-6.3 s (``--energy``, first three rows only):

    run                       1 L    2 L    gauge rate  grid rate  collision  explicit   pressure (paddle - booking)
    e 0.2, dt_max 2.0 ms      0.830  0.678  0.869       0.843      0.112 W/m  0.015 W/m  ~0.09 W/m
    e 0.8, dt_max 2.0 ms      0.876  0.691  0.857       0.829      0.066      0.016      ~0.25
    e 1.0, dt_max 2.0 ms      0.776  0.706  0.881       0.898      0.000      0.017      ~0.43
    e 0.2, dt_max 1.9 ms      0.768  0.711  0.885       0.884
    e 0.2, dt_max 2.1 ms      0.824  0.701  0.880       0.847
    e 1.0, dt_max 1.9 ms      DIVERGED at 3.82 s: a fluid particle out of the domain's top (x 1.21 m, z 0.555 m)
    e 1.0, dt_max 2.1 ms      0.761  0.616  0.828       0.820

The e 0.2 run at 2.0 ms is close to A (0.829 / 0.680, 0.874 / 0.863) on newer bits.  The same configuration
scatters by 0.016 in the gauge rate and 0.04 in the grid rate between realisations (dt_max +-5 %; more than the
0.007 between the grid rates of A, B, C above), and the restitution moves neither beyond that: the elastic
collision (e 1.0) books no loss, yet the wave decays as fast (0.881 / 0.828 against 0.869-0.885), the pressure
stage taking what the collision no longer does ("pressure" is the paddle's flux at 0.1 m less its booking, a noisy
estimate: 0.25 W/m for A above, 0.09 here for the same setting).  The ~0.3 share of the collisions in the booking
is not an additive loss that could be switched off; the nest target (< ~5 % per L) is not in reach through the
collision parameters.

Particle shifting 2026-12-18 (0deaa24 defaults: shifting A = 2, repulsion s = 1; ``run --out DIR [--set ...]``, one
thread, two runs at a time): gauge rate per L over the 19 gauges 0.943 (ratio H_mps/H_far 0.950 per L, fitted
ratio at the paddle 0.937; 0.966 per period at c_g), against 0.86-0.87 before.  Variants, one run each:
``--set pressure.corrected_stabiliser=0.5`` 0.940 per L (ratio 0.946 per L, at the paddle 0.982: the paddle makes
more wave, the decay is the same); ``--set shifting.coefficient=3`` 0.919 per L (ratio 0.926, at the paddle 0.929):
stronger shifting damps more.  s = 0.5 is a lead for the nest's 2 L target (0.98 x 0.946^2 = 0.88 expected at
2 L).  The same day, s = 0.5 in the other cases (benchmarks/mps_standing_wave_study.py ``--set
pressure.corrected_stabiliser=0.5`` and the Biesel CI case, one run each): CI nest (``--nest``) 0.949 / 0.947 at
1 L / 2 L -- inside the 2 L target in this realisation, 0.07 above what the 19-gauge fit predicts --; standing
wave 0.970 per period; hydrostatic 0.9817 with twice the noise (std 0.0058 against 0.0029); dam break 0.171 /
0.159 (0.161 / 0.148 at s = 1); Buchner tank ran through (max 5.78 m/s, first-impact raw peak 0.549 against the
experiment's 0.687); Biesel kh 2 0.825 (0.841), H(1.5 L)/H(0.5 L) 0.819 (0.878).  Mixed, one realisation each,
the harbour not run: the defaults stay s = 1 until s = 0.5 is measured over perturbations and the long cases.
Perturbations of the CI nest (``--nest --set numerics.dt_max_s=0.0019`` / ``0.0021``; 2.0 ms is the scene's own):
s = 1 at 1 L 0.851 / 0.865 / 0.857 and at 2 L 0.822 / 0.833 / 0.779 (2.0 / 1.9 / 2.1 ms); s = 0.5 at 1 L 0.949 /
0.910 / 0.944 and at 2 L 0.947 / 0.882 / 0.874 -- higher in every realisation, by ~0.09 at 2 L (means 0.901
against 0.811).
The lead closed (2026-12-18, later; one thread, two runs at a time): s = 0.5 loses where the paddle is a piston.
Biesel CI case (kh 2, h/d0 15, ratio at 1 L; dt = min(dt_max, 0.2 d0/sqrt(gH)) = 0.92 / 0.90 / 0.85 ms): s = 0.5
0.825 / 0.797 / 0.820 (mean 0.814), s = 1 0.841 / 0.888 / 0.952, and 0.848 / 0.937 at 0.7 / 0.5 ms (mean of the
five 0.893: a single realisation of this test scatters by +-0.06, not in order of dt).  cases/harbour.yaml at
s = 0.5 ran its 90 s through, q_crest 6.75e-2 m3/s/m (6 of 8 waves; 8.1e-2 at s = 1), q_apron_end 2.1e-2 (3.3e-2);
dam break 0.175 / 0.177 at courant 0.19 / 0.195 (0.161 / 0.163 at s = 1); Buchner tank P1 mean [3, 6] 0.357
(0.351; experiment 0.628).  Better only in the flexible CI nest: the defaults stay s = 1.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # the packages of this tree (also when the script runs from an exported copy)
sys.path.insert(0, str(ROOT / "tests" / "validation"))
sys.path.insert(0, str(ROOT / "benchmarks"))

from _nest_flume import CI, Flume, height  # noqa: E402

from coupling.formulas import spectral_parameters, wavenumber  # noqa: E402
from mps_standing_wave_study import Instrumented, apply_overrides  # noqa: E402  (the energy hooks, --set)

G = 9.81
RHO = 1000.0
SPRAY = 0.4  # mps.probes.SPRAY_FRACTION
EIGHTHS = tuple(range(2, 21))  # gauges at k L / 8


@dataclass(frozen=True)
class StudyFlume(Flume):
    """The test's Flume with gauges every L/8 (1 L and 2 L at exactly the test's positions) and a run that
    may go on past the last window (``until``: near-field duration [s], 0 = the test's rule)."""

    until: float = 0.0
    eighths: tuple = field(default=EIGHTHS)

    @property
    def gauges(self) -> dict[str, float]:
        return {f"g{k:02d}": round(k * self.L / 8, 3) for k in self.eighths}

    @property
    def duration(self) -> float:
        base = max(self.window(x)[1] for x in self.gauges.values()) + 0.2
        return max(base, self.until)


def make_flume(a) -> StudyFlume:
    return StudyFlume(CI.name, h=CI.h, T=CI.T, Hw=CI.Hw, d0=getattr(a, "d0", None) or CI.d0, flume=a.flume or CI.flume,
                      dt_max=a.dt_max or CI.dt_max, ramp_periods=CI.ramp_periods, n_periods=CI.n_periods, xs=CI.xs,
                      until=a.until, eighths=tuple(a.eighths or EIGHTHS))


# ---------------------------------------------------------------------------------------------- the run
class Recorder:
    """Keeps the fluid state (sorted by particle id) at every probe sample of the model."""

    def __init__(self, model):
        from mps.kernels.kinds import FLUID

        self.m = model
        self.FLUID = FLUID
        P = model.particles
        self.ids = np.sort(P.pid[P.kind == FLUID])
        self.rows = {k: [] for k in ("x", "z", "u", "w", "p", "n")}
        self.t, self.paddle, self.steps, self.book = [], [], [], []
        self._orig = model._sample
        model._sample = self._sample
        self.record()

    def _sample(self):
        self._orig()
        self.record()

    def record(self):
        m, P = self.m, self.m.particles
        pos = np.empty(P.pid.max() + 1, np.int64)
        pos[P.pid] = np.arange(P.n)
        i = pos[self.ids]
        for k, a in (("x", P.x), ("z", P.z), ("u", P.vx), ("w", P.vz), ("p", P.p), ("n", m.n_now / m.n0)):
            self.rows[k].append(a[i].astype(np.float32))
        wm = m.wavemaker
        if wm is not None:
            d = P.x[wm._indices(P)] - wm.x_rest
            self.paddle.append((d.mean(), d.min(), d.max()))
        else:
            self.paddle.append((0.0, 0.0, 0.0))
        self.t.append(m.t)
        self.steps.append(m.step_count)
        if hasattr(m, "book"):
            self.book.append((m.book["explicit"], m.book["pressure"], m.book["collision"]))

    def save(self, f: Path):
        extra = {"book": np.asarray(self.book)} if self.book else {}
        np.savez(f, t=np.asarray(self.t), steps=np.asarray(self.steps), paddle=np.asarray(self.paddle),
                 **{k: np.stack(v) for k, v in self.rows.items()}, **extra)


def run(args) -> Path:
    from coupling.pipeline import run_nest
    from mps.model import MPSModel

    fl = make_flume(args)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if any(out.iterdir()):
        raise SystemExit(f"{out} is not empty")
    sc = fl.scene(args.kind)
    sets = list(getattr(args, "set", None) or [])
    if sets:  # near-field overrides (e.g. collision.restitution=0.8)
        from coupling.scene import Scene

        d = sc.model_dump(mode="json", exclude_unset=True)
        d["near_field"] = apply_overrides(d["near_field"], sets)
        sc = Scene.model_validate(d)
    holder = {}

    def near_factory(nf):
        m = Instrumented(nf) if args.energy else MPSModel.from_options(nf)
        holder["rec"] = Recorder(m)
        return m

    c = time.perf_counter()
    s = run_nest(sc, out, sc.model_dump_json(), progress=False, near_factory=near_factory)
    wall = time.perf_counter() - c
    holder["rec"].save(out / "state.npz")
    import mps

    git = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
    dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--short", "mps", "coupling", "boussinesq"],
                           capture_output=True, text=True)
    src = str(Path(mps.__file__).resolve().parents[1])
    meta = dict(kind=args.kind, sets=sets, energy=bool(args.energy), flume=fl.flume, d0=fl.d0, eighths=list(fl.eighths), dt_max=fl.dt_max, until=fl.until, duration=fl.duration,
                steps=s["steps"], diverged=s["diverged"], wall_s=wall, near_wall_s=s["wall_split_s"]["near_field"],
                git=git.stdout.strip() or "(not a git tree)", dirty=dirty.stdout.strip(), source=src)
    (out / "meta.json").write_text(json.dumps(meta, indent=1))
    print(f"run {args.kind} {' '.join(sets)}: {s['steps']} steps, near field {meta['near_wall_s']:.0f} s, total {wall:.0f} s, "
          f"diverged {s['diverged']}, source {src}, git {meta['git']} dirty [{meta['dirty']}]")
    return out


# ---------------------------------------------------------------------------------------------- estimates
def hann(dx, w):
    """Hann weight of half-width w, unit integral."""
    return np.where(np.abs(dx) < w, (1 + np.cos(np.pi * dx / w)) / (2 * w), 0.0)


def surface_estimates(S, fl: StudyFlume, xg: np.ndarray) -> dict[str, np.ndarray]:
    """(time, x) arrays of the five surface estimates of the module docstring."""
    d0, h, k = fl.d0, fl.h, fl.k
    nt = len(S["t"])
    out = {name: np.zeros((nt, len(xg))) for name in ("top", "sint", "col", "pbot", "flux")}
    out["nrms"] = np.zeros((nt, len(xg)))
    for j in range(nt):
        x, z, u, p, n = (S[v][j].astype(np.float64) for v in ("x", "z", "u", "p", "n"))
        ok = n >= SPRAY
        dx = x[None, :] - xg[:, None]
        # gauge operator
        zs = np.where((np.abs(dx) < d0) & ok[None, :], z[None, :], -np.inf)
        out["top"][j] = zs.max(axis=1) + 0.5 * d0 - h
        # surface interpolation
        zl = np.where((dx >= -2 * d0) & (dx < 0) & ok[None, :], z[None, :], -np.inf)
        zr = np.where((dx >= 0) & (dx < 2 * d0) & ok[None, :], z[None, :], -np.inf)
        il, ir = zl.argmax(axis=1), zr.argmax(axis=1)
        xl, xr = x[il], x[ir]
        a = np.clip((xg - xl) / np.maximum(xr - xl, 1e-9), 0, 1)
        out["sint"][j] = (1 - a) * z[il] + a * z[ir] + 0.5 * d0 - h
        # column count and flux
        W = hann(dx, 3 * d0)
        out["col"][j] = d0**2 * W.sum(axis=1) - h
        out["flux"][j] = d0**2 * (W @ u) * k / (2 * np.pi / fl.T)
        # bottom pressure
        b = (np.abs(dx) < 2 * d0) & (z[None, :] < 1.5 * d0)
        nb = b.sum(axis=1)
        pb = (b * p[None, :]).sum(axis=1) / np.maximum(nb, 1)
        zb = (b * z[None, :]).sum(axis=1) / np.maximum(nb, 1)
        out["pbot"][j] = (pb / (RHO * G) - (h - zb)) * np.cosh(k * h) / np.cosh(k * zb)
        # lattice disorder: rms of n/n0 - 1 of interior particles within 2 d0
        c = (np.abs(dx) < 2 * d0) & (z[None, :] < h - 4 * d0)
        nc = np.maximum(c.sum(axis=1), 1)
        out["nrms"][j] = np.sqrt((c * (n[None, :] - 1) ** 2).sum(axis=1) / nc)
    return out


def harmonics(t, eta, t0, t1, T, nh=3):
    """Least-squares mean and complex amplitudes of harmonics 1..nh over [t0, t1)."""
    m = (t >= t0 - 1e-9) & (t < t1 - 1e-9)
    tt, e = t[m], eta[m]
    w = 2 * np.pi / T
    cols = [np.ones_like(tt)]
    for n in range(1, nh + 1):
        cols += [np.cos(n * w * tt), np.sin(n * w * tt)]
    c, *_ = np.linalg.lstsq(np.column_stack(cols), e, rcond=None)
    amps = [complex(c[2 * n - 1], -c[2 * n]) for n in range(1, nh + 1)]  # eta = Re(A e^{i n w t})
    return c[0], amps


def h2(t, eta, t0, t1, T):
    m = (t >= t0 - 1e-9) & (t < t1 - 1e-9)
    dt = float(np.median(np.diff(t[m])))
    return spectral_parameters(eta[m], dt, f_min_hz=1.7 / T, f_max_hz=2.3 / T).Hm0_m / np.sqrt(2.0)


def zero_down_waves(t, eta, hysteresis=1e-3):
    """Zero-down-crossing waves of eta - its mean: list of (t_start, t_end, H).  A down-crossing counts only
    if eta rose above +hysteresis since the previous one (the gauge's d0-scale jitter makes no extra waves)."""
    e = eta - eta.mean()
    cand = np.flatnonzero((e[:-1] > 0) & (e[1:] <= 0))
    dn, last = [], 0
    for i in cand:
        if dn and not (e[last:i + 1] > hysteresis).any():
            continue
        dn.append(i)
        last = i + 1
    dn = np.asarray(dn, int)
    tc = t[dn] + (t[dn + 1] - t[dn]) * e[dn] / (e[dn] - e[dn + 1])
    return [(tc[i], tc[i + 1], e[dn[i] + 1:dn[i + 1] + 1].max() - e[dn[i] + 1:dn[i + 1] + 1].min())
            for i in range(len(dn) - 1)]


def fit_decay(x, H, L, k):
    """ln H = a + b x + c cos 2kx + d sin 2kx: rate per wavelength e^{bL}, modulation c, d (partial standing
    wave of reflection coefficient ~ sqrt(c^2 + d^2)); also the plain exponential fit and its rms residual."""
    lnH = np.log(H)
    M1 = np.column_stack([np.ones_like(x), x])
    c1, *_ = np.linalg.lstsq(M1, lnH, rcond=None)
    r1 = lnH - M1 @ c1
    M2 = np.column_stack([np.ones_like(x), x, np.cos(2 * k * x), np.sin(2 * k * x)])
    c2, *_ = np.linalg.lstsq(M2, lnH, rcond=None)
    r2 = lnH - M2 @ c2
    return dict(rate1=math.exp(c1[1] * L), rms1=float(np.sqrt(np.mean(r1**2))),
                rate2=math.exp(c2[1] * L), mod2=float(math.hypot(c2[2], c2[3])), rms2=float(np.sqrt(np.mean(r2**2))),
                resid1=r1)


def beat_scan(x, r, lengths):
    """Amplitude of the best sinusoid of wavelength lam fitted to the residual r(x), for each lam."""
    out = []
    for lam in lengths:
        q = 2 * np.pi / lam
        M = np.column_stack([np.cos(q * x), np.sin(q * x)])
        c, *_ = np.linalg.lstsq(M, r, rcond=None)
        out.append(math.hypot(*c))
    return np.asarray(out)


# ---------------------------------------------------------------------------------------------- analysis
def analyse(out: Path) -> None:
    out = Path(out)
    meta = json.loads((out / "meta.json").read_text())
    a = argparse.Namespace(flume=meta["flume"], dt_max=meta["dt_max"], until=meta["until"],
                           eighths=meta.get("eighths"), d0=meta.get("d0"))
    fl = make_flume(a)
    T, L, k, d0, h = fl.T, fl.L, fl.k, fl.d0, fl.h
    w = 2 * np.pi / T
    k2 = float(wavenumber(2 * w, h))
    print(f"== {out}: {meta['kind']} {' '.join(meta.get('sets', []))}, flume {fl.flume} m, dt_max {fl.dt_max}, {meta['steps']} steps, near field "
          f"{meta['near_wall_s']:.0f} s wall, git {meta['git']} [{meta['dirty']}]")
    print(f"L = {L:.4f} m, k = {k:.3f} /m, kh = {fl.kh:.3f}, c = {w / k:.4f} m/s, c_g = {fl.cg:.4f} m/s; free 2nd "
          f"harmonic k2 = {k2:.3f} /m (2k = {2 * k:.3f}): beat length 2 pi/(k2 - 2k) = {2 * np.pi / (k2 - 2 * k):.3f} m "
          f"= {2 * np.pi / (k2 - 2 * k) / L:.2f} L; partial-standing-wave beat L/2 = {L / 2:.3f} m")

    nf = xr.open_dataset(out / "probes.nc")
    ff = xr.open_dataset(out / "far_field" / "probes.nc")
    tn = nf.time.values
    S = dict(np.load(out / "state.npz"))
    ts = S["t"]

    # ---- 1. per gauge: H, ratio, mean level, second harmonic
    print("\n[1] per gauge over window(x) (test rule): H = test height(); H2 = 1.7-2.3 f; mean = window mean")
    print(" x/L    x[m]  window[s]     H_far   H_mps  ratio | H2_far H2_mps [mm] | mean_far mean_mps [mm] | "
          "A1 phase_mps-far [deg]")
    rows = []
    for name, x in fl.gauges.items():
        w0, w1 = fl.window(x)
        g = ff.sel(gauge=name)
        tf = g.time.values - fl.t_start
        ef = g.eta.values
        em = nf[name].values
        Hf, Hm = height(tf, ef, w0, w1, T), height(tn, em, w0, w1, T)
        H2f, H2m = h2(tf, ef, w0, w1, T), h2(tn, em, w0, w1, T)
        mf, (Af, *_) = harmonics(tf, ef, w0, w1, T)
        mm, (Am, *_) = harmonics(tn, em, w0, w1, T)
        dphi = math.degrees(np.angle(Am / Af))
        rows.append((x, Hf, Hm, H2f, H2m, mf, mm, dphi))
        print(f"{x / L:5.3f} {x:6.3f} {w0:5.2f}-{w1:5.2f}  {Hf * 1e3:6.2f} {Hm * 1e3:6.2f} {Hm / Hf:6.3f} | "
              f"{H2f * 1e3:5.2f} {H2m * 1e3:5.2f} | {mf * 1e3:+6.2f} {mm * 1e3:+6.2f} | {dphi:+7.1f}")
    R = np.asarray(rows)
    x_, Hf_, Hm_ = R[:, 0], R[:, 1], R[:, 2]
    for lab, sel in [] if len(rows) < 5 else (("all gauges 0.25-2.5 L", slice(None)), ("1-2.5 L", x_ >= L - 1e-3),
                     ("0.25-1 L", x_ <= L + 1e-3)):
        fm = fit_decay(x_[sel], Hm_[sel], L, k)
        ff_ = fit_decay(x_[sel], Hf_[sel], L, k)
        print(f"  fit {lab}: MPS H rate per L {fm['rate1']:.3f} (rms ln-resid {fm['rms1']:.3f}); with cos/sin 2kx: "
              f"rate {fm['rate2']:.3f}, modulation {fm['mod2']:.3f}, rms {fm['rms2']:.3f} | far field rate "
              f"{ff_['rate1']:.3f} (rms {ff_['rms1']:.3f}), modulation {ff_['mod2']:.3f}")
        rr = fit_decay(x_[sel], Hm_[sel] / Hf_[sel], L, k)
        a0 = math.exp(np.polyfit(x_[sel], np.log(Hm_[sel] / Hf_[sel]), 1)[1])
        print(f"       ratio H_mps/H_far: rate per L {rr['rate1']:.3f}, fitted ratio at the paddle (x = 0) {a0:.3f}; "
              f"as a damping in time at c_g: {rr['rate1'] ** (fl.cg * T / L):.3f} per period")
    if len(rows) < 5:
        print("  (fewer than 5 gauges: no fits)")
        return_phase = False
    else:
        return_phase = True
    # phase speed of the MPS wave from the first-harmonic phase along x
    ph = None if not return_phase else np.unwrap(np.angle(np.asarray([harmonics(tn, nf[n].values, *fl.window(x), T)[1][0]
                                         for n, x in fl.gauges.items()])))
    kk = -np.polyfit(x_, ph, 1)[0] if return_phase else float("nan")
    phf = None if not return_phase else np.unwrap(np.angle(np.asarray([harmonics(ff.sel(gauge=n).time.values - fl.t_start,
                                                   ff.sel(gauge=n).eta.values, *fl.window(x), T)[1][0]
                                         for n, x in fl.gauges.items()])))
    kf = -np.polyfit(x_, phf, 1)[0] if return_phase else float("nan")
    print(f"  phase-fitted wavenumber: MPS {kk:.3f} /m (c = {w / kk:.4f} m/s, {kk / k:.3f} k), far field "
          f"{kf:.3f} /m ({kf / k:.3f} k)")

    # ---- fine grid estimates
    xg = np.round(np.arange(0.10, fl.flume - 0.1 + 1e-9, 2 * d0), 4)
    cache = out / "estimates.npz"
    if cache.is_file():
        E = dict(np.load(cache))
    else:
        E = surface_estimates(S, fl, xg)
        np.savez(cache, **E)
    # the gauge operator rebuilt here must be the probe's
    gx = np.array(list(fl.gauges.values()))
    top_g = np.array([[(S["z"][j][(np.abs(S["x"][j] - x) < d0) & (S["n"][j] >= SPRAY)].max() + 0.5 * d0 - h)
                       for x in gx] for j in range(len(ts))])
    chk = max(np.max(np.abs(nf[name].values[np.searchsorted(tn, ts)] - top_g[:, i]))
              for i, name in enumerate(fl.gauges))
    print(f"  (check: the gauge operator rebuilt from the recorded state vs probes.nc at the gauges: max |diff| "
          f"{chk * 1e3:.4f} mm)")

    print("\n[2] surface estimates on the 2 d0 grid, H = 2 |A1| over window(x) [mm]; mean level over the window "
          "[mm]; ratio to 'top'")
    names = ("top", "sint", "col", "pbot", "flux")
    A1 = {n: np.zeros(len(xg)) for n in names}
    A2 = {n: np.zeros(len(xg)) for n in names}
    MEAN = {n: np.zeros(len(xg)) for n in names}
    valid = np.zeros(len(xg), bool)
    for j, x in enumerate(xg):
        w0, w1 = fl.window(x)
        valid[j] = (w1 - w0 >= 2 * T - 1e-9) and x >= 0.25 * L - 1e-9
        if w1 <= w0:
            continue
        for n in names:
            mu, amps = harmonics(ts, E[n][:, j], w0, w1, T)
            A1[n][j], A2[n][j], MEAN[n][j] = 2 * abs(amps[0]), 2 * abs(amps[1]), mu
    print(" x/L   " + " ".join(f"{n:>6s}" for n in names) + " | " + " ".join(f"{n:>5s}/t" for n in names[1:])
          + " | mean: top   col  | H2: top   col | nrms")
    for q in EIGHTHS:
        x = q * L / 8
        j = int(np.argmin(np.abs(xg - x)))
        w0, w1 = fl.window(xg[j])
        mwin = (ts >= w0) & (ts < w1)
        print(f"{xg[j] / L:5.3f} " + " ".join(f"{A1[n][j] * 1e3:6.2f}" for n in names) + " | "
              + " ".join(f"{A1[n][j] / A1['top'][j]:7.3f}" for n in names[1:])
              + f" | {MEAN['top'][j] * 1e3:+6.2f} {MEAN['col'][j] * 1e3:+6.2f} | {A2['top'][j] * 1e3:5.2f} "
              f"{A2['col'][j] * 1e3:5.2f} | {E['nrms'][mwin, j].mean():.3f}")
    for n in names:
        fm = fit_decay(xg[valid], A1[n][valid], L, k)
        rs = fm["resid1"]
        lams = np.linspace(0.2, 2.0, 181)
        sc = beat_scan(xg[valid], rs, lams)
        i = int(np.argmax(sc))
        print(f"  {n:5s} grid fit 0.25 L ... : rate per L {fm['rate1']:.3f} (rms {fm['rms1']:.3f}); + cos/sin 2kx: "
              f"rate {fm['rate2']:.3f}, modulation {fm['mod2']:.3f} (rms {fm['rms2']:.3f}); strongest residual "
              f"beat length {lams[i]:.2f} m ({lams[i] / L:.2f} L), amplitude {sc[i]:.3f} in ln H")
    print("  grid mean (0.25 L ..., windows of >= 2 periods) of each estimate over 'top': " + ", ".join(
        f"{n} {np.mean(A1[n][valid] / A1['top'][valid]):.3f} (std {np.std(A1[n][valid] / A1['top'][valid]):.3f})"
        for n in names[1:]))
    # H at 1 L and 2 L, each estimate
    for q in (8, 16):
        j = int(np.argmin(np.abs(xg - q * L / 8)))
        print(f"  at {q / 8:.0f} L (x = {xg[j]:.2f} m): " + ", ".join(f"{n} {A1[n][j] * 1e3:.2f}" for n in names)
              + " mm")
    # second harmonic along x (beating of bound and free 2nd harmonics?)
    fm2 = fit_decay(xg[valid], np.maximum(A2["col"][valid], 1e-5), L, k)
    sc2 = beat_scan(xg[valid], fm2["resid1"], np.linspace(0.2, 2.0, 181))
    i2 = int(np.argmax(sc2))
    print(f"  second harmonic (col) along x: {A2['col'][valid].min() * 1e3:.2f} ... {A2['col'][valid].max() * 1e3:.2f} "
          f"mm; strongest modulation length {np.linspace(0.2, 2.0, 181)[i2]:.2f} m (amplitude {sc2[i2]:.3f} in ln)")

    # ---- 1b/3. first-harmonic amplitude per period, common times, along x
    print("\n[3a] 2|A1| of 'top' per one-period window [mm] (rows x, columns window start t [s]; '.' = wave not yet"
          " fully there (t < ramp + x/c_g + T) or reflection back (t + T > (2 l - x)/c_g - T/2))")
    t_starts = np.arange(1.4, ts[-1] - T + 1e-9, T)
    print("  x/L  " + " ".join(f"{t:6.2f}" for t in t_starts))
    for q in EIGHTHS[::2]:
        x = q * L / 8
        j = int(np.argmin(np.abs(xg - x)))
        cells = []
        for t0 in t_starts:
            ok = (t0 >= fl.ramp_periods * T + xg[j] / fl.cg + T - 1e-9) and (
                t0 + T <= (2 * fl.flume - xg[j]) / fl.cg - 0.5 * T + 1e-9)
            _, amps = harmonics(ts, E["top"][:, j], t0, t0 + T, T)
            cells.append(f"{2 * abs(amps[0]) * 1e3:6.2f}" + ("" if ok else ".") if True else "")
        print(f" {xg[j] / L:5.3f} " + " ".join(f"{c:>7s}" for c in cells))
    # speed of the wave front: time at which the sliding one-period 2|A1| (col) first reaches half of its
    # window mean, fitted against x (linear theory: the front of a ramped train moves at c_g)
    tc = np.arange(T / 2, ts[-1] - T / 2, T / 20)
    xf, tf_ = [], []
    for j in range(0, len(xg), 2):
        if not valid[j]:
            continue
        amp = np.array([2 * abs(harmonics(ts, E["col"][:, j], t0 - T / 2, t0 + T / 2, T)[1][0]) for t0 in tc])
        hit = np.flatnonzero(amp >= 0.5 * A1["col"][j])
        if hit.size:
            xf.append(xg[j])
            tf_.append(tc[hit[0]])
    if len(xf) > 5:
        cf = np.polyfit(tf_, xf, 1)[0]
        print(f"  front (half height, sliding one-period amplitude of 'col') moves at {cf:.3f} m/s = {cf / fl.cg:.3f} c_g "
              f"(x {min(xf):.2f}-{max(xf):.2f} m)")
    # wave-to-wave spread: one-period amplitudes (non-overlapping, fully developed, before the reflection)
    print("  wave-to-wave spread of the one-period 2|A1| at fixed x (periods fully there, before the reflection): "
          "mean [mm], std/mean; far field at the same x")
    for q in EIGHTHS[::2]:
        x = q * L / 8
        j = int(np.argmin(np.abs(xg - x)))
        t0s = [t0 for t0 in np.arange(fl.window(xg[j])[0], ts[-1] - T + 1e-9, T)
               if t0 + T <= (2 * fl.flume - xg[j]) / fl.cg - 0.5 * T + 1e-9]
        cells = []
        for n in ("top", "col"):
            v = np.array([2 * abs(harmonics(ts, E[n][:, j], t0, t0 + T, T)[1][0]) for t0 in t0s])
            cells.append(f"{n} {v.mean() * 1e3:5.2f} {v.std() / v.mean():.3f}")
        gname = f"g{q:02d}"
        if gname in ff.gauge.values:
            g = ff.sel(gauge=gname)
            v = np.array([2 * abs(harmonics(g.time.values - fl.t_start, g.eta.values, t0, t0 + T, T)[1][0])
                          for t0 in t0s])
            cells.append(f"far {v.mean() * 1e3:5.2f} {v.std() / v.mean():.3f}")
        print(f"   x {xg[j] / L:5.3f} L, {len(t0s)} periods: " + "; ".join(cells))
    # spatial decay rate within each common one-period window (only x where the wave is fully there)
    print("  spatial decay rate per L of 2|A1| (top / col), common one-period windows, x from 0.25 L to where the "
          "wave is fully there:")
    for t0 in t_starts:
        sel = (xg >= 0.25 * L) & (t0 >= fl.ramp_periods * T + xg / fl.cg + T - 1e-9) & (
            t0 + T <= (2 * fl.flume - xg) / fl.cg - 0.5 * T + 1e-9)
        if sel.sum() < 10:
            continue
        r = []
        for n in ("top", "col"):
            amp = np.array([2 * abs(harmonics(ts, E[n][:, j], t0, t0 + T, T)[1][0]) for j in np.flatnonzero(sel)])
            r.append(fit_decay(xg[sel], amp, L, k))
        print(f"   t {t0:5.2f}-{t0 + T:5.2f} s, x {xg[sel].min() / L:.2f}-{xg[sel].max() / L:.2f} L: rate {r[0]['rate1']:.3f}"
              f" / {r[1]['rate1']:.3f} (modulation at L/2: {r[0]['mod2']:.3f} / {r[1]['mod2']:.3f})")

    print("\n[3b] zero-down-crossing waves of the gauge (probes.nc) over the whole run [t_start-t_end s: H mm]; "
          "* = inside window(x)")
    for name in ("g08", "g16"):
        x = fl.gauges[name]
        w0, w1 = fl.window(x)
        e = nf[name].values
        waves = zero_down_waves(tn, e)
        print(f"  {x / L:.0f} L (x = {x} m), window {w0:.2f}-{w1:.2f}: " + "; ".join(
            f"{a:.2f}-{b:.2f}: {H * 1e3:.1f}{'*' if a >= w0 - 0.05 and b <= w1 + 0.05 else ''}"
            for a, b, H in waves if H > 1e-3))
        j = int(np.argmin(np.abs(xg - x)))
        wc = zero_down_waves(ts, E["col"][:, j])
        print(f"       same x, column count: " + "; ".join(f"{a:.2f}-{b:.2f}: {H * 1e3:.1f}" for a, b, H in wc if H > 1e-3))
        g = ff.sel(gauge=name)
        wf = zero_down_waves(g.time.values - fl.t_start, g.eta.values)
        print(f"       far field same x: " + "; ".join(f"{a:.2f}-{b:.2f}: {H * 1e3:.1f}" for a, b, H in wf
                                                     if H > 1e-3 and -0.5 < a < ts[-1]))

    # ---- 4. mean level, mass, paddle
    energy_report(out, fl, S, E, xg)

    print("\n[4] mean levels and the paddle")
    fluid_zmean = S["z"].mean(axis=1)
    nmean = S["n"].mean(axis=1)
    pad = S["paddle"]
    j0 = int(np.argmin(np.abs(xg - L)))
    j2 = int(np.argmin(np.abs(xg - 2 * L)))
    inner = (xg > 0.1) & (xg < fl.flume - 0.15)
    print("  t[s]   fluid mean z - z(0) [mm]  mean n/n0  flume-mean eta top / col [mm]  paddle mean X (min, max)"
          " [mm]  eta top/col at 1 L, 2 L (period mean) [mm]")
    for t0 in np.arange(0.0, ts[-1] - T + 1e-9, T):
        m = (ts >= t0) & (ts < t0 + T)
        print(f"  {t0:5.2f}  {(fluid_zmean[m].mean() - fluid_zmean[0]) * 1e3:+7.3f}  {nmean[m].mean():.4f}   "
              f"{E['top'][m][:, inner].mean() * 1e3:+6.2f} / {E['col'][m][:, inner].mean() * 1e3:+6.2f}   "
              f"{pad[m, 0].mean() * 1e3:+6.2f} ({pad[m, 1].mean() * 1e3:+6.2f}, {pad[m, 2].mean() * 1e3:+6.2f})   "
              f"{E['top'][m, j0].mean() * 1e3:+5.2f}/{E['col'][m, j0].mean() * 1e3:+5.2f}, "
              f"{E['top'][m, j2].mean() * 1e3:+5.2f}/{E['col'][m, j2].mean() * 1e3:+5.2f}")
    st = xr.open_dataset(out / "stroke.nc")
    X = st["X"].values
    tt = st["time"].values
    print(f"  stroke.nc: X mean over the run {X.mean() * 1e3:+.2f} mm, over the last 2 T "
          f"{X[tt > tt[-1] - 2 * T].mean() * 1e3:+.2f} mm, range {X.min() * 1e3:+.1f} ... {X.max() * 1e3:+.1f} mm")
    print(f"  fluid particles: {S['x'].shape[1]}; particles flagged spray (n < {SPRAY} n0) max per sample: "
          f"{int((S['n'] < SPRAY).sum(axis=1).max())}")


def grid_profile(out: Path):
    """2|A1|(x) of 'top' and 'col' over window(x) on the 2 d0 grid of one run (uses the analysis cache)."""
    out = Path(out)
    meta = json.loads((out / "meta.json").read_text())
    fl = make_flume(argparse.Namespace(flume=meta["flume"], dt_max=meta["dt_max"], until=meta["until"],
                                       eighths=meta.get("eighths"), d0=meta.get("d0")))
    E = dict(np.load(out / "estimates.npz"))
    ts = np.load(out / "state.npz")["t"]
    xg = np.round(np.arange(0.10, fl.flume - 0.1 + 1e-9, 2 * fl.d0), 4)
    prof = {n: np.full(len(xg), np.nan) for n in ("top", "col")}
    for j, x in enumerate(xg):
        w0, w1 = fl.window(x)
        if x < 0.25 * fl.L - 1e-9 or w1 - w0 < 2 * fl.T - 1e-9 or w1 > ts[-1] + 1e-9:
            continue
        for n in prof:
            prof[n][j] = 2 * abs(harmonics(ts, E[n][:, j], w0, w1, fl.T)[1][0])
    return fl, meta, xg, prof


def compare(outs) -> None:
    """Fine-grid profiles of several runs side by side: is the jagged part of H(x) the same in each run?"""
    runs = [grid_profile(o) for o in outs]
    fl = runs[0][0]
    L, k = fl.L, fl.k
    print("2|A1| of 'col' over window(x) [mm]; runs: " + ", ".join(
        f"[{i}] {Path(o).name} ({m['kind']}, d0 {m.get('d0', CI.d0)}, dt_max {m['dt_max']}, {m['steps']} steps)"
        for i, (o, (_, m, _, _)) in enumerate(zip(outs, runs))))
    print(" x/L  " + " ".join(f"  [{i}]" for i in range(len(runs))))
    for q in EIGHTHS:
        cells = [r[3]["col"][int(np.argmin(np.abs(r[2] - q * L / 8)))] for r in runs]
        print(f"{q / 8:5.3f} " + " ".join(f"{c * 1e3:6.2f}" for c in cells))
    res = []
    for i, (_, m, x, prof) in enumerate(runs):
        ok = np.isfinite(prof["col"])
        fm = fit_decay(x[ok], prof["col"][ok], L, k)
        r = np.full(len(x), np.nan)
        r[ok] = fm["resid1"]
        res.append(r)
        print(f"  [{i}] col rate per L {fm['rate1']:.3f} (x {x[ok].min() / L:.2f}-{x[ok].max() / L:.2f} L, rms ln-resid "
              f"{fm['rms1']:.3f}); top rate "
              f"{fit_decay(x[np.isfinite(prof['top'])], prof['top'][np.isfinite(prof['top'])], L, k)['rate1']:.3f}; "
              f"damping in time at c_g {fm['rate1'] ** (fl.cg * fl.T / L):.3f} per period")
    for i in range(len(runs)):
        for j in range(i + 1, len(runs)):
            if len(runs[i][2]) != len(runs[j][2]) or not np.allclose(runs[i][2], runs[j][2]):
                continue
            ok = np.isfinite(res[i]) & np.isfinite(res[j])
            c = np.corrcoef(res[i][ok], res[j][ok])[0, 1]
            print(f"  residual correlation [{i}]-[{j}] over {ok.sum()} points: {c:+.2f}")


def energy_flux(S, fl: StudyFlume, xs) -> np.ndarray:
    """(time, x) wave energy flux [W/m] through the vertical x: d0^2 sum W(x_i - x) (p_i + rho (|v_i|^2/2 +
    g (z_i - h))) u_i, W the Hann window of the column estimate (p + rho g (z - h): the dynamic pressure)."""
    d0, h = fl.d0, fl.h
    F = np.zeros((len(S["t"]), len(xs)))
    for j in range(len(S["t"])):
        x, z, u, w, p = (S[v][j].astype(np.float64) for v in ("x", "z", "u", "w", "p"))
        W = hann(x[None, :] - np.asarray(xs)[:, None], 3 * d0)
        F[j] = d0**2 * (W @ ((p + RHO * (0.5 * (u**2 + w**2) + G * (z - h))) * u))
    return F


def energy_report(out: Path, fl: StudyFlume, S, E, xg) -> None:
    """[5]: energy flux along x (against rho g H^2/8 c_g of the column height) and, for --energy runs, the
    stage bookkeeping."""
    T, L, d0 = fl.T, fl.L, fl.d0
    ts = S["t"]
    xs = np.array([0.1] + [round(q * L / 8, 3) for q in EIGHTHS[::2]])
    F = energy_flux(S, fl, xs)
    print("\n[5] energy flux through x, mean over window(x) [W/m]; linear rho g H^2/8 c_g of the 'col' height; "
          "per L the flux keeps rate_H^2")
    Fm = []
    for j, x in enumerate(xs):
        w0, w1 = fl.window(x)
        m = (ts >= w0) & (ts < w1)
        jj = int(np.argmin(np.abs(xg - x)))
        Hc = 2 * abs(harmonics(ts, E["col"][:, jj], w0, w1, T)[1][0])
        Fm.append(F[m, j].mean())
        print(f"   x {x:5.3f} m ({x / L:4.2f} L), {w0:.2f}-{w1:.2f} s: F {F[m, j].mean():.4f}   "
              f"rho g H^2/8 c_g {RHO * G * Hc**2 / 8 * fl.cg:.4f}  (H_col {Hc * 1e3:.2f} mm)")
    Fm = np.asarray(Fm)
    ok = Fm > 0
    if ok.sum() > 3:
        b = np.polyfit(xs[ok], np.log(Fm[ok]), 1)[0]
        print(f"   flux decay per L {math.exp(b * L):.3f} (sqrt: {math.exp(b * L / 2):.3f} for H)")
    if "book" not in S:
        return
    B = S["book"] * RHO * d0**2  # J/m, cumulative
    Et = (0.5 * (S["u"].astype(np.float64) ** 2 + S["w"].astype(np.float64) ** 2)
          + G * S["z"].astype(np.float64)).sum(axis=1) * RHO * d0**2
    print("   stage bookkeeping, rate per period [W/m]: dE/dt of all fluid | explicit  pressure  collision "
          "| paddle input ~ F(0.1 m)")
    for t0 in np.arange(0.0, ts[-1] - T + 1e-9, T):
        i0, i1 = np.searchsorted(ts, t0), min(np.searchsorted(ts, t0 + T), len(ts) - 1)
        dt = ts[i1] - ts[i0]
        d = (B[i1] - B[i0]) / dt
        m = (ts >= t0) & (ts < t0 + T)
        print(f"   {t0:4.2f}-{t0 + T:4.2f} s: {(Et[i1] - Et[i0]) / dt:+.4f} | {d[0]:+.4f} {d[1]:+.4f} {d[2]:+.4f} | "
              f"{F[m, 0].mean():+.4f}")
    # losses over 4.2-6.3 s (3 periods, waves everywhere, no reflection back at the paddle) against the wave energy
    i0, i1 = np.searchsorted(ts, 6 * T), np.searchsorted(ts, 9 * T)
    d = (B[i1] - B[i0]) / (ts[i1] - ts[i0])
    m = (ts >= 6 * T) & (ts < 9 * T)
    d_p = F[m, 0].mean() - d[1]
    loss = d_p - d[0] - d[2]
    dx = xg[1] - xg[0]
    Ew = np.mean([sum(RHO * G * (2 * abs(harmonics(ts, E["col"][:, j], tm - T / 2, tm + T / 2, T)[1][0])) ** 2 / 8 * dx
                      for j in range(len(xg))) for tm in (6.5 * T, 7.5 * T, 8.5 * T)])
    print(f"   4.20-6.30 s: paddle ~ F(0.1 m) {F[m, 0].mean():.3f} W/m; losses: pressure stage ~{d_p:.3f} (paddle minus "
          f"its booking), collision {-d[2]:.3f}, explicit {-d[0]:.3f}, total ~{loss:.3f} W/m; first-harmonic wave "
          f"energy in the flume rho g (2|A1|)^2/8 dx {Ew:.3f} J/m -> amplitude kept per period "
          f"{math.exp(-loss / (2 * Ew) * T):.3f}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--out", required=True)
    r.add_argument("--kind", default="flexible", choices=("flexible", "piston"))
    r.add_argument("--dt-max", type=float, default=None)
    r.add_argument("--flume", type=float, default=None)
    r.add_argument("--energy", action="store_true", help="book the fluid's energy change to the stages of the step")
    r.add_argument("--d0", type=float, default=None, help="MPS particle spacing (0.0075 = the test's FULL size)")
    r.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="near_field override, VALUE read as YAML (e.g. collision.restitution=0.8)")
    r.add_argument("--until", type=float, default=8.0, help="near-field duration [s] (at least the test's rule)")
    r.add_argument("--eighths", type=int, nargs="+", default=None,
                   help="gauges at these multiples of L/8 (default 2 ... 20; '8 16' with --until 0 is the test)")
    an = sub.add_parser("analyse")
    an.add_argument("out")
    cp = sub.add_parser("compare", help="fine-grid H(x) of analysed runs side by side")
    cp.add_argument("outs", nargs="+")
    args = ap.parse_args(argv)
    if args.cmd == "run":
        analyse(run(args))
    elif args.cmd == "analyse":
        analyse(args.out)
    else:
        compare(args.outs)


if __name__ == "__main__":
    main()
