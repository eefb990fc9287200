"""Speed of the far field: Beji-Battjes case A (cases/beji_battjes_bar.yaml: dx = 0.02 m, 2700 cells), 40 s.

Prints one line:
    cells=N steps=S sim_s=T wall_s=W cell_steps_per_s=P wall_s_per_sim_s=R
Wall time covers the stepping loop only (numba compilation is done before, by a 0.1 s warm-up run), with the
gauges and sections of the case recorded as in a normal run.
Target (issue 3): >= 3 M cell-steps/s on 2 cores. FUNWAVE-TVD 3.x, serial: 0.36-0.43 M cell-steps/s per core.

usage: python benchmarks/boussinesq_bar.py [--sim-s 40] [--equations nwogu|fully_nonlinear|nswe]
                                         [--reconstruction muscl|weno5] [--dx DX]
"""

import argparse
import time
from pathlib import Path

import yaml

from boussinesq.model import BoussinesqModel
from boussinesq.options import FarField

CASE = Path(__file__).resolve().parents[1] / "cases" / "beji_battjes_bar.yaml"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sim-s", type=float, default=40.0)
    ap.add_argument("--equations", default="nwogu", choices=["nwogu", "fully_nonlinear", "nswe"])
    ap.add_argument("--reconstruction", default="muscl", choices=["muscl", "weno5"])
    ap.add_argument("--dx", type=float, default=None, help="cell size [m] (default the case's 0.02)")
    args = ap.parse_args()
    d = yaml.safe_load(CASE.read_text())["far_field"]
    d["duration_s"] = args.sim_s
    d["equations"] = args.equations
    d["reconstruction"] = args.reconstruction
    if args.dx:
        d["dx_m"] = args.dx
    opt = FarField(**d)
    warm = BoussinesqModel.from_options(opt.model_copy(update={"duration_s": 0.1}))
    warm.run()
    m = BoussinesqModel.from_options(opt)
    t0 = time.perf_counter()
    while m.t < m.t_end - 1e-12:
        m.step()
    wall = time.perf_counter() - t0
    n, s = m.grid.nx, m.step_count
    print(f"reconstruction={args.reconstruction} cells={n} steps={s} sim_s={m.t:g} wall_s={wall:.3f} cell_steps_per_s={n * s / wall:.4g} "
          f"wall_s_per_sim_s={wall / m.t:.4g}")


if __name__ == "__main__":
    main()
