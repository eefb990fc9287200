"""Scene layouts the near field's schema refuses, and the lattice window (2026-12-25 review of mps/geometry.py and
mps/options.py): each of these validated and then built particles the model could not run right."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from mps.geometry import build_particles
from mps.options import NearField

BASE = dict(
    duration_s=0.1, particle_spacing_m=0.02,
    domain=dict(x_min_m=-0.3, x_max_m=0.6, z_min_m=0.0, z_max_m=0.5),
    fluid_regions=[dict(box_m=[0.0, 0.6, 0.0, 0.3])],
    walls=[dict(box_m=[0.6, 0.8, -0.2, 0.5]), dict(box_m=[-0.5, 0.8, -0.2, 0.0])],
    wavemaker=dict(region=dict(box_m=[-0.08, 0.0, 0.0, 0.5]), still_water_level_m=0.3, max_back_m=0.1,
                   max_forward_m=0.1),
    probes=[dict(kind="overtopping", name="q", x_m=0.5, crest_z_m=0.4)])


def _scene(**edits):
    d = copy.deepcopy(BASE)
    for path, value in edits.items():
        node = d
        keys = path.split("__")
        for k in keys[:-1]:
            node = node[int(k)] if k.isdigit() else node[k]
        node[int(keys[-1]) if keys[-1].isdigit() else keys[-1]] = value
    return d


@pytest.mark.parametrize("edits, message", [
    # a slanted paddle face: classed from its x_max, its lower face became dummies
    (dict(wavemaker__region=dict(polygon_m=[[-0.08, 0.0], [0.0, 0.0], [0.1, 0.5], [-0.08, 0.5]])),
     "wavemaker.region: the paddle must be a box"),
    # a paddle reaching into the bed: it would carry the bed's particles with it
    (dict(wavemaker__region=dict(box_m=[-0.08, 0.0, -0.1, 0.5])), "wavemaker.region shares lattice points with "
                                                                    "walls\\[1\\]"),
    # a crest above the domain counts nothing (and a volume make-up naming it never acts); one below it counts
    # every particle past x_m
    (dict(probes__0__crest_z_m=25.0), "probes\\[0\\].crest_z_m = 25.0 must not be above the domain's top"),
    # collinear vertices: a line of lattice points
    (dict(fluid_regions__0=dict(polygon_m=[[0.0, 0.0], [0.4, 0.4], [0.2, 0.2]])),
     "polygon_m encloses no area"),
], ids=["slanted_paddle", "paddle_in_bed", "crest_above_domain", "collinear_polygon"])
def test_layouts_the_model_cannot_run_are_refused(edits, message):
    NearField.model_validate(BASE)  # the base scene is fine
    with pytest.raises(ValueError, match=message):
        NearField.model_validate(_scene(**edits))


def test_a_wide_wall_box_does_not_widen_the_lattice():
    """The lattice window is the domain (and the paddle and ducts) with nl + 1 rows around: a bed box 200 m wide
    asked for 50 M lattice points (a MemoryError under a 3 GB limit); the particles are the same."""
    small = build_particles(NearField.model_validate(BASE))
    wide = build_particles(NearField.model_validate(_scene(walls__1=dict(box_m=[-100.0, 100.0, -100.0, 0.0]))))
    assert wide.n == small.n
    np.testing.assert_array_equal(np.sort(wide.x * 1e6 + wide.z), np.sort(small.x * 1e6 + small.z))


@pytest.mark.parametrize("rows, flagged", [(1, True), (4, True), (5, False), (7, False)])
def test_a_wall_too_thin_at_the_domain_edge_is_noted(rows, flagged, tmp_path, capsys):
    """A floor of 1-4 rows under the water: its surface row's number density misses more than 1 - beta of n0 at
    lattice points outside the domain (4 rows: the third row 0.918 n0), the PPE takes it for free surface, and a
    1-row floor let the water out in 0.06 s. validate notes it (the tests' small tanks have such walls and run)."""
    from coupling.cli import main
    from mps.geometry import thin_wall_problem

    t = rows * 0.02
    d = dict(duration_s=0.3, particle_spacing_m=0.02, domain=dict(x_min_m=0, x_max_m=0.4, z_min_m=0, z_max_m=0.4),
             fluid_regions=[dict(box_m=[0, 0.4, 0, 0.2])],
             walls=[dict(box_m=[-0.2, 0, -t, 0.4]), dict(box_m=[0.4, 0.6, -t, 0.4]), dict(box_m=[-0.2, 0.6, -t, 0])])
    problem = thin_wall_problem(NearField.model_validate(d))
    assert (problem is not None) is flagged
    if rows == 4:
        assert problem.startswith("walls[2] is too thin at x = 0.01 m, z = -0.05 m: its particle there, next to the "
                                  "water, misses 0.082 n0")
    import yaml

    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump({"name": "t", "near_field": d}))
    assert main(["validate", str(p)]) == 0
    assert ("note: near_field.walls[" in capsys.readouterr().out) is flagged
