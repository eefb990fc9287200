"""Hydrostatic tank (cases/hydrostatic_tank.yaml): still water 0.5 m deep, 2 s.

Must show (issue 2): bottom pressure within 2 % of rho g h over the last second, its noise std / rho g h
reported, no particle below the floor or through a wall, particle count unchanged.

Measured (Jacobi-PCG default solver, ``pytest -s`` prints the numbers): mean p/(rho g h) = 0.991, std 0.0033
(solver of commit 973e956), 0.996, std 0.0029 (working tree of 18:05 UTC); with the corrected gradient default
(2026-12-12) 0.9823, std 0.0036, and 0.9821, std 0.0026 in its 2026-12-16 form; 0.9807, std 0.0022 with the
pressure stage at r_k (2026-12-18); 0.9811, std 0.0023 without the clamp of negative pressures (2026-12-19) -- inside 2 % with 0.2 % to spare (the d0/2 offset accounts for 1.0 %); 0.9919, std 0.0026 since the probe reads the fluid's field at its point by a linear least-squares fit (2026-12-25, mps/probes.Pressure: the disc mean before took in the bed's three surface-wall rows, whose deeper two do not carry the hydrostatic field, and read 0.4 rho g d0 = 0.8 % low; the particles are unchanged).  The d0/2 offset of the top
particle row alone predicts rho g (h - d0/2) = 0.990 rho g h.  The noise guard below is the measured level with
a margin (regression guard, not a target).  For the record: the same tank 0.4 m wide and 0.3 m deep (h/d0 = 30)
gave 0.979-0.981, i.e. just outside 2 % (the d0/2 offset alone is 1.7 % there); hence h/d0 = 50 for the case.
The right wall's face force (a wall_force probe added here; passive, so the run is the case's own) reads 0.9772
of rho g h^2 / 2 (std 0.0052) on 2026-12-22, against 0.980 from the d0/2 offset alone; asserted within 4 %, twice
the pressure's 2 % since F goes as h^2.  Its moment about the floor (a wall_moment probe) against rho g h^3 / 6:
0.9658 (std 0.0079) on 2026-12-23 against 0.970 from the d0/2 offset alone; asserted within 6 % (M goes as h^3).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from coupling.scene import load_scene
from mps.kernels.kinds import FLUID
from mps.model import MPSModel
from mps.options import WallForceProbe, WallMomentProbe

CASE = Path(__file__).resolve().parents[2] / "cases" / "hydrostatic_tank.yaml"
NOISE_GUARD = 0.012  # measured 0.0027-0.0033 (and 0.015-0.036 with the earlier AMG solver) -> margin


@pytest.fixture(scope="module")
def run():
    scene, _ = load_scene(CASE)
    nf = scene.near_field
    # a force probe on the right wall's face (passive: the run is the case's own)
    face = WallForceProbe(kind="wall_force", name="F_right", x_m=nf.domain.x_max_m, z_min_m=nf.domain.z_min_m,
                          z_max_m=nf.domain.z_max_m, water_side="-x")
    moment = WallMomentProbe(kind="wall_moment", name="M_right", x_m=nf.domain.x_max_m, z_min_m=nf.domain.z_min_m,
                             z_max_m=nf.domain.z_max_m, water_side="-x")  # about the floor
    nf = nf.model_copy(update={"probes": [*nf.probes, face, moment]})
    m = MPSModel(nf)
    n0 = int(np.count_nonzero(m.particles.kind == FLUID))
    while m.t < m.t_end:
        m.step()
    return nf, m, n0


def test_duration_at_least_two_seconds(run):
    nf, m, _ = run
    assert nf.duration_s >= 2.0 and m.t >= 2.0


def test_bottom_pressure_within_two_percent(run):
    nf, m, _ = run
    ds = m.probes_dataset()
    h = nf.fluid_regions[0].box_m[3]
    rgh = nf.fluid.density_kg_m3 * nf.fluid.gravity_m_s2 * h
    last = ds.p_bottom.where(ds.time >= m.t - 1.0, drop=True).values / rgh
    mean, std = float(last.mean()), float(last.std())
    print(f"\nhydrostatic tank: h = {h} m, d0 = {m.d0} m, steps = {m.step_count}: "
          f"p_bottom / rho g h over the last second: mean {mean:.4f}, std {std:.4f} "
          f"(d0/2 offset predicts {(h - m.d0 / 2) / h:.4f})")
    assert last.size > 100
    assert abs(mean - 1.0) <= 0.02
    assert std < NOISE_GUARD


def test_no_particle_through_floor_or_walls_and_count_kept(run):
    nf, m, n0 = run
    P = m.particles
    f = P.kind == FLUID
    d = nf.domain
    assert np.count_nonzero(f) == n0
    assert P.z[f].min() > d.z_min_m, "fluid particle below the floor"
    assert P.x[f].min() > d.x_min_m and P.x[f].max() < d.x_max_m, "fluid particle through a wall"
    counts = m.probes_dataset().n_fluid.values
    assert np.all(counts == n0)


def test_still_surface(run):
    """The free surface stays still: the gauge moves less than d0 over the run."""
    nf, m, _ = run
    eta = m.probes_dataset().eta_mid.values
    print(f"\nsurface gauge: min {eta.min() * 1e3:.2f} mm, max {eta.max() * 1e3:.2f} mm (d0 = {m.d0 * 1e3:.0f} mm)")
    assert np.abs(eta).max() < m.d0


def _wall_load(run, var: str, power: int, what: str, tol: float) -> None:
    """The right wall's face load ``var`` against rho g h^power / power! over the last second (power 2: the force
    rho g h^2 / 2; power 3: its moment about the floor rho g h^3 / 6), within ``tol``."""
    nf, m, _ = run
    ds = m.probes_dataset()
    h = nf.fluid_regions[0].box_m[3]
    ref = nf.fluid.density_kg_m3 * nf.fluid.gravity_m_s2 * h ** power / (2.0 if power == 2 else 6.0)
    last = ds[var].where(ds.time >= m.t - 1.0, drop=True).values / ref
    mean, std = float(last.mean()), float(last.std())
    print(f"\nhydrostatic tank: right-wall {what} over the last second: mean {mean:.4f}, std {std:.4f} "
          f"(d0/2 offset predicts {(1 - m.d0 / (2 * h)) ** power:.4f})")
    assert last.size > 100
    assert abs(mean - 1.0) <= tol


def test_wall_force_within_four_percent(run):
    """The horizontal force on the right wall's face (mps/probes.WallForce) against rho g h^2 / 2 over the last
    second.  F goes as h^2, so the issue's 2 % on a pressure is 4 % on the force; the d0/2 offset of the top row
    alone predicts (1 - d0/(2h))^2 = 0.980."""
    _wall_load(run, "F_right", 2, "force / (rho g h^2 / 2)", 0.04)


def test_wall_moment_within_six_percent(run):
    """The moment about the floor of the right wall's face force (mps/probes.WallMoment) against rho g h^3 / 6
    over the last second; M goes as h^3, so 6 %; the d0/2 offset alone predicts (1 - d0/(2h))^3."""
    _wall_load(run, "M_right", 3, "moment about the floor / (rho g h^3 / 6)", 0.06)
