"""Spray is not the water surface (mps.probes.water): drops that touch a wall, whose number density the wall
particles fill up, are spray as well as drops in the air; a thin sheet of water on the bed is not."""

from __future__ import annotations

import numpy as np
import pytest

from coupling.scene import validate_scene
from mps.kernels.kinds import FLUID
from mps.model import MPSModel

D0 = 0.01
PROBES = [{"kind": "front", "name": "front", "origin_x_m": 0.0},
          {"kind": "gauge", "name": "eta_wall", "x_m": 0.005, "still_water_level_m": 0.2},
          {"kind": "gauge", "name": "eta_far", "x_m": 0.995, "still_water_level_m": 0.2}]


def _model(*extra):
    """A still column 0.2 m x 0.2 m against the left wall of a 1 m tank, plus the fluid boxes ``extra``."""
    s = {"name": "spray", "near_field": {
        "duration_s": 0.01, "particle_spacing_m": D0,
        "domain": {"x_min_m": 0.0, "x_max_m": 1.0, "z_min_m": 0.0, "z_max_m": 0.6},
        "fluid_regions": [{"box_m": [0.0, 0.2, 0.0, 0.2]}, *[{"box_m": b} for b in extra]],
        "walls": [{"box_m": [-0.05, 0.0, -0.05, 0.6]}, {"box_m": [1.0, 1.05, -0.05, 0.6]},
                  {"box_m": [-0.05, 1.05, -0.05, 0.0]}],
        "probes": PROBES, "probe_interval_s": 0.005}}
    sc, _ = validate_scene(s, "spray")
    return MPSModel(sc.near_field)


def _read(m):
    return {p.name: p.sample(m) for p in m.probes}


def _n_over_n0(m, box):
    P = m.particles
    f = (P.kind == FLUID) & (P.x > box[0]) & (P.x < box[1]) & (P.z > box[2]) & (P.z < box[3])
    return m.n_now[f] / m.n0


@pytest.mark.parametrize("box", [
    [0.0, 0.0101, 0.4, 0.4201],  # two drops on the left wall, 0.2 m above the water
    [0.9899, 1.0, 0.0, 0.0101],  # one drop in the far bottom corner
    [0.9899, 1.0, 0.0, 0.0201],  # two drops in that corner
])
def test_drops_on_a_wall_are_spray(box):
    base = _read(_model())
    m = _model(box)
    n = _n_over_n0(m, box)
    assert n.size in (1, 2) and n.min() >= 0.4  # the number-density test alone takes them for water
    assert _read(m) == base  # front 0.2 m, both gauges at the still water level (far one: dry)


def test_a_thin_sheet_on_the_bed_is_water():
    """Six particles in one row on the bed, detached from the column: the front reaches their leading edge."""
    m = _model([0.5, 0.5601, 0.0, 0.0101])
    assert _n_over_n0(m, [0.5, 0.5601, 0.0, 0.0101]).size == 6
    assert _read(m)["front"] == pytest.approx(0.56)
