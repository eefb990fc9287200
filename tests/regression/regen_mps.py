"""Regenerate the stored near-field answers tests/regression/mps_*.nc (run only after a deliberate change to
the MPS numerics, and say why in the commit).  usage: python tests/regression/regen_mps.py

Each case is a tiny scene (a few hundred particles, ~100 steps) built from a case file with a coarse spacing and a
short duration; its answer is the probe time series plus the final particle state (sorted by permanent id).  The
variants cover every selectable part of the step: the defaults (mixed source, corrected gradient, particle shifting,
collision, wall guard, viscosity, the pressure stage at r_k: theta = 0, no clamp of negative pressures), the
alternatives (standard source, standard gradient, weak compressibility, the clamp (the default until 2026-12-19), no
shifting, no collision, the pressure stage at r*: theta = 1) and the antisymmetric gradient (the default before 2026-12-12).
"""

from pathlib import Path

import numpy as np
import xarray as xr
import yaml

HERE = Path(__file__).parent
CASES = HERE.parents[1] / "cases"


def _near(case: str, **update):
    from mps.options import NearField

    d = yaml.safe_load((CASES / case).read_text())["near_field"]
    for k, v in update.items():
        if isinstance(v, dict) and isinstance(d.get(k), dict):
            d[k] = {**d[k], **v}
        else:
            d[k] = v
    d["snapshot_interval_s"] = None
    return NearField.model_validate(d)


def _run(opt) -> xr.Dataset:
    from mps.model import MPSModel

    m = MPSModel(opt)
    while m.t < m.t_end:
        m.step()
    ds = m.probes_dataset()
    P = m.particles
    o = np.argsort(P.pid, kind="stable")
    for name, a in (("x", P.x), ("z", P.z), ("u", P.vx), ("w", P.vz), ("p", P.p)):
        ds[f"final_{name}"] = ("particle", a[o].copy())
    ds["final_id"] = ("particle", P.pid[o].copy())
    ds.attrs["steps"] = m.step_count
    return ds


def dam_break_defaults():
    """Koshizuka & Oka geometry at d0 = L/10 (200 fluid particles), 0.1 s, the scheme's defaults."""
    return _run(_near("dam_break.yaml", particle_spacing_m=0.0146, duration_s=0.1, probe_interval_s=0.01))


def dam_break_alternatives():
    """The same with the alternative source, gradient and weak compressibility, the clamp of negative
    pressures, no shifting, no collision, and the seed's pressure stage at the predicted positions (theta = 1, which the standard source
    needs)."""
    return _run(_near("dam_break.yaml", particle_spacing_m=0.0146, duration_s=0.1, probe_interval_s=0.01,
                      pressure={"source": "standard", "gradient": "standard", "clamp_negative": True,
                                "weak_compressibility": {"sound_speed_m_s": 15.0}},
                      collision=None, shifting=None, numerics={"pressure_stage_theta": 1.0}))


def dam_break_antisymmetric():
    """The defaults with the antisymmetric (CMPS-type) gradient, the default before 2026-12-12."""
    return _run(_near("dam_break.yaml", particle_spacing_m=0.0146, duration_s=0.1, probe_interval_s=0.01,
                      pressure={"gradient": "antisymmetric"}))


def hydrostatic_defaults():
    """The hydrostatic tank at d0 = 0.025 m (240 fluid particles), 0.2 s."""
    return _run(_near("hydrostatic_tank.yaml", particle_spacing_m=0.025, duration_s=0.2, probe_interval_s=0.02))


CASES_FN = {"mps_dam_break_defaults": dam_break_defaults, "mps_dam_break_alternatives": dam_break_alternatives,
            "mps_dam_break_antisymmetric": dam_break_antisymmetric, "mps_hydrostatic_defaults": hydrostatic_defaults}


def main():
    for name, fn in CASES_FN.items():
        ds = fn()
        p = HERE / f"{name}.nc"
        ds.to_netcdf(p)
        print("wrote", p.name, "steps", ds.attrs["steps"])


if __name__ == "__main__":
    main()
