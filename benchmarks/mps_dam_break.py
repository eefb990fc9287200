"""Speed benchmark of the MPS near field: dam break in the geometry of DualSPHysics' 2D validation case
(CaseDambreakVal2D: water column 1 m wide x 2 m high at the left wall of a tank 4 m wide).  The tank here is closed
at 5 m: the run-up on the far wall throws spray above 3 m (an open 3 m tank stopped with an escape at t = 0.93 s).

For each particle spacing (``--spacings``, default 0.02 0.01 0.005 m, about 5k, 20k and 80k fluid particles) it
runs ``--sim-s`` simulated seconds (default 1) and prints one line

    particles=N steps=S sim_s=T wall_s=W particle_steps_per_s=P wall_s_per_sim_s=R front_rms_err=E

(N fluid particles, P = N S / W, R = W / T, E = RMS relative error of the surge front Z = x/L against Martin &
Moyce (1952) n^2 = 2 for T = t sqrt(2g/L) <= 3, L = 1 m, both runs pooled, simulation interpolated to the data
times, no time shift; ``nan`` if the run is shorter than T = 3, i.e. t = 0.677 s), then the time split from
``MPSModel.timers``.  Numba compilation is excluded (one warm-up step before the clock starts).

Peer (issue 2): DualSPHysics 5.0 CPU, 2 threads, spacing 0.01 m: 316 s of wall time per simulated second.

    python benchmarks/mps_dam_break.py --spacings 0.02
    python benchmarks/mps_dam_break.py --spacings 0.02 0.01 0.005 --sim-s 1 1 0.1   # 80k for 0.1 s only
    python benchmarks/mps_dam_break.py --spacings 0.01 --courant 0.2   # another Courant number (mps/README.md)
    python benchmarks/mps_dam_break.py --spacings 0.005 --dt-max 0.0005   # d0 = 5 mm needs it (mps/README.md)
"""

from __future__ import annotations

import os

# an idle box: let numba's OpenMP threads spin briefly between parallel regions (mps/__init__.py has the numbers)
os.environ.setdefault("GOMP_SPINCOUNT", "20000")

import argparse  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from mps.errors import Diverged  # noqa: E402
from mps.model import MPSModel  # noqa: E402
from mps.options import NearField  # noqa: E402

DATA = Path(__file__).resolve().parents[1] / "tests" / "data" / "martin_moyce_1952"
MM_FILES = ("pysph_mm_n2_2_a2.25in.csv", "pysph_mm_n2_2_a1.125in.csv")
L, HEIGHT, TANK, WALL_TOP = 1.0, 2.0, 4.0, 5.0


def scene(d0: float, sim_s: float, courant: float | None = None, dt_max: float | None = None) -> NearField:
    numerics = {**({"courant": courant} if courant is not None else {}),
                **({"dt_max_s": dt_max} if dt_max is not None else {})}
    return NearField.model_validate({
        **({"numerics": numerics} if numerics else {}),
        "duration_s": sim_s,
        "particle_spacing_m": d0,
        "domain": {"x_min_m": 0.0, "x_max_m": TANK, "z_min_m": 0.0, "z_max_m": WALL_TOP},
        "fluid_regions": [{"box_m": [0.0, L, 0.0, HEIGHT]}],
        "walls": [{"box_m": [-0.2, 0.0, -0.2, WALL_TOP]}, {"box_m": [TANK, TANK + 0.2, -0.2, WALL_TOP]},
                  {"box_m": [-0.2, TANK + 0.2, -0.2, 0.0]}, {"box_m": [-0.2, TANK + 0.2, WALL_TOP, WALL_TOP + 0.2]}],
        "probes": [{"kind": "front", "name": "front_x", "origin_x_m": 0.0}],
        "probe_interval_s": 0.005,
    })


def front_error(T_sim, Z_sim) -> float:
    rel = []
    for f in MM_FILES:
        a = np.loadtxt(DATA / f, delimiter=",", skiprows=1)
        a = a[a[:, 0] <= 3.0]
        if T_sim[-1] < a[-1, 0]:
            return float("nan")
        rel.append((np.interp(a[:, 0], T_sim, Z_sim) - a[:, 1]) / a[:, 1])
    return float(np.sqrt(np.mean(np.concatenate(rel) ** 2)))


def run(d0: float, sim_s: float, courant: float | None = None, dt_max: float | None = None) -> None:
    m = MPSModel(scene(d0, sim_s, courant, dt_max))
    m.step()  # warm-up: numba compilation (or cache load) is not timed
    s0, t0 = m.step_count, m.t
    for k in m.timers:
        m.timers[k] = 0.0
    m.ppe_iterations = 0
    c = time.perf_counter()
    note = ""
    try:
        while m.t < m.t_end:
            m.step()
    except Diverged as exc:  # report what ran (last good state)
        note = f"  DIVERGED: {exc}"
    wall = time.perf_counter() - c
    steps, sim = m.step_count - s0, m.t - t0
    n = int(np.count_nonzero(m.particles.kind == 0))
    ds = m.probes_dataset()
    g = m.opt.fluid.gravity_m_s2
    err = front_error(ds.time.values * np.sqrt(2 * g / L), ds.front_x.values / L)
    print(f"particles={n} steps={steps} sim_s={sim:.4f} wall_s={wall:.2f} particle_steps_per_s={n * steps / wall:.4g} "
          f"wall_s_per_sim_s={wall / sim:.2f} front_rms_err={err:.4f}{note}")
    split = ", ".join(f"{k}={v:.2f}s ({100 * v / wall:.0f}%)" for k, v in m.timers.items())
    print(f"  d0={d0} total particles={m.particles.n} mean dt={sim / steps:.3e} s (shortest {m.min_dt:.2e} s at "
          f"t = {m.min_dt_t:.3f} s; fastest fluid particle {m.max_speed:.3g} m/s at t = {m.max_speed_t:.3f} s), "
          f"PPE iterations/step={m.ppe_iterations / max(steps, 1):.1f}; split: {split}", flush=True)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacings", type=float, nargs="+", default=[0.02, 0.01, 0.005], help="d0 [m]")
    ap.add_argument("--sim-s", type=float, nargs="+", default=[1.0],
                    help="simulated seconds [s]: one value for all spacings, or one per spacing")
    ap.add_argument("--courant", type=float, default=None, help="numerics.courant (default: the model's)")
    ap.add_argument("--dt-max", type=float, nargs="+", default=None,
                    help="numerics.dt_max_s [s] (default: the model's): one value, or one per spacing")
    a = ap.parse_args(argv)
    n = len(a.spacings)

    def per_spacing(option: str, values):
        """One value for every spacing, or one per spacing (None: the model's default for each)."""
        if values is None:
            return [None] * n
        if len(values) not in (1, n):
            ap.error(f"{option}: give one value or one per spacing")
        return values * n if len(values) == 1 else values

    sims, dts = per_spacing("--sim-s", a.sim_s), per_spacing("--dt-max", a.dt_max)
    for d0, sim_s, dt_max in zip(a.spacings, sims, dts):
        run(d0, sim_s, a.courant, dt_max)


if __name__ == "__main__":
    main()
