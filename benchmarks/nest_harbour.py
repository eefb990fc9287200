"""Benchmark: the nested harbour case end to end (far field, coupler, near field).

    python benchmarks/nest_harbour.py [SCENE] [--out DIR] [--progress] [--duration S]

SCENE defaults to cases/harbour.yaml; ``--duration`` shortens the near field (and the stroke window)
to S simulated seconds for a quick look.  Prints ONE line of figures:

    scene=... total_s=T far_s=F coupler_s=C near_s=N near_steps=S near_sim_s=... fluid=N0->N1
    particles=M fluid_particle_steps_per_s=P all_particle_steps_per_s=Q far_cell_steps_per_s=R
    load1=L0->L1 diverged=...

P = mean fluid-particle count (start, end) x near-field steps / near-field wall time; Q the same with
every particle the step touches (fluid + wall, dummies excluded); R = far-field cells x steps / far-field
wall time; load1 = the 1-minute load average before and after (other jobs on the box inflate the wall
times: compare L with the core count).  Wall times include numba compilation unless the cache is warm.
Target (issue 4): the default case <= 10 minutes end to end on 2 cores.  Not a test: nothing is asserted.
"""

from __future__ import annotations

import os

# an idle box: let numba's OpenMP threads spin briefly between parallel regions (mps/__init__.py has the numbers)
os.environ.setdefault("GOMP_SPINCOUNT", "20000")

import argparse  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene", nargs="?", default=str(ROOT / "cases" / "harbour.yaml"))
    ap.add_argument("--out", default=None, help="output directory (default: a temporary one)")
    ap.add_argument("--progress", action="store_true")
    ap.add_argument("--duration", type=float, default=None, help="near-field duration [s] (default: the scene's)")
    args = ap.parse_args(argv)

    from coupling.errors import SceneError
    from coupling.pipeline import _default_far_factory, _default_near_factory, run_nest
    from coupling.scene import load_scene

    try:
        scene, scene_json = load_scene(args.scene)
    except SceneError as exc:
        print(exc, file=sys.stderr)
        return 2
    if scene.nest is None:
        print(f"{args.scene}: not a nested scene (no nest:)", file=sys.stderr)
        return 2
    if args.duration is not None:
        scene = scene.model_copy(update={"near_field": scene.near_field.model_copy(
            update={"duration_s": args.duration})})
    models: dict = {}

    def far(opt, js):
        models["far"] = _default_far_factory(opt, js)
        return models["far"]

    def near(opt):
        m = _default_near_factory(opt)
        models["near"] = m
        models["n0"] = _fluid(m)
        return m

    out = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="nest_harbour_"))
    load0 = os.getloadavg()[0]
    w0 = time.perf_counter()
    s = run_nest(scene, out, scene_json, progress=args.progress, scene_path=args.scene,
                 far_factory=far, near_factory=near)
    total = time.perf_counter() - w0
    load1 = os.getloadavg()[0]
    split = s.get("wall_split_s", {})
    ff = s.get("far_field", {}) or {}
    nf = s.get("near_field", {}) or {}
    fig = [f"scene={Path(args.scene).name}", f"total_s={total:.1f}",
           f"far_s={split.get('far_field', ff.get('wall_s', 0.0)):.2f}",
           f"coupler_s={split.get('coupler', 0.0):.2f}", f"near_s={split.get('near_field', nf.get('wall_s', 0.0)):.1f}",
           f"near_steps={nf.get('steps', 0)}", f"near_sim_s={nf.get('sim_s', 0.0):.4g}"]
    m = models.get("near")
    if m is not None and nf.get("steps"):
        n0, n1 = models["n0"], _fluid(m)
        wall = max(nf.get("wall_s", 1e-9), 1e-9)
        fig += [f"fluid={n0}->{n1}", f"particles={int(m.n_active)}",
                f"fluid_particle_steps_per_s={0.5 * (n0 + n1) * nf['steps'] / wall:.4g}",
                f"all_particle_steps_per_s={int(m.n_active) * nf['steps'] / wall:.4g}"]
    fm = models.get("far")
    nx = getattr(getattr(fm, "grid", None), "nx", None) or getattr(fm, "nx", None)
    if nx and ff.get("steps"):
        fig.append(f"far_cell_steps_per_s={nx * ff['steps'] / max(ff.get('wall_s', 1e-9), 1e-9):.4g}")
    fig += [f"load1={load0:.1f}->{load1:.1f}", f"cores={os.cpu_count()}", f"diverged={bool(s.get('diverged'))}"]
    print(" ".join(fig))
    print(f"(output in {out})", file=sys.stderr)
    return 3 if s.get("diverged") else 0


def _fluid(model) -> int | None:
    P = getattr(model, "particles", None)
    kind = getattr(P, "kind", None)
    if kind is None:
        return None
    from mps.kernels.kinds import FLUID

    return int((kind == FLUID).sum())


if __name__ == "__main__":
    sys.exit(main())
