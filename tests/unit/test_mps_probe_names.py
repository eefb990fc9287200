"""Probe, inflow and outflow names become netCDF variable names in probes.nc: a name netCDF cannot hold, or one
probes.nc keeps for itself, is refused when the scene is read, not after the run (when the file is written)."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from mps.options import NearField

BASE = {"duration_s": 0.01, "particle_spacing_m": 0.02,
        "domain": {"x_min_m": 0.0, "x_max_m": 1.0, "z_min_m": 0.0, "z_max_m": 1.0},
        "fluid_regions": [{"box_m": [0.0, 0.5, 0.0, 0.5]}],
        "walls": [{"box_m": [-0.1, 1.1, -0.1, 0.0]}]}


@pytest.mark.parametrize("name, words", [
    ("a/b", "probes[0].name 'a/b' must start with a letter and hold only letters, digits and underscores"),
    ("", "probes[0].name '' must start with a letter"),
    ("1st", "probes[0].name '1st' must start with a letter"),
    ("front x", "probes[0].name 'front x' must start"),
    ("time", "probes[0].name 'time' is a name probes.nc keeps for its time coordinate or the particle ledger"),
    ("outflow_particles_nappe", "probes[0].name 'outflow_particles_nappe' is a name probes.nc keeps"),
])
def test_a_probe_name_netcdf_cannot_take_is_refused(name, words):
    with pytest.raises(ValidationError) as e:
        NearField.model_validate({**BASE, "probes": [{"kind": "count", "name": name}]})
    assert words in str(e.value)


def test_good_names_pass():
    NearField.model_validate({**BASE, "probes": [{"kind": "count", "name": "n_fluid"},
                                                 {"kind": "front", "name": "Front2"}]})


def test_an_outflow_name_netcdf_cannot_take_is_refused():
    with pytest.raises(ValidationError, match=r"outflows\[0\].name 'over-flow' must start with a letter"):
        NearField.model_validate({**BASE, "outflows": [{"name": "over-flow",
                                                        "region": {"box_m": [0.8, 1.0, 0.0, 0.2]}}]})
