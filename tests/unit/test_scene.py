"""Scene loader: YAML → typed Scene, `_file` resolution, one-line errors with suggestions."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from coupling.errors import SceneError
from coupling.scene import Scene, _expand, load_scene, resolved_yaml

REPO = Path(__file__).resolve().parents[2]

NEAR = """\
near_field:
  duration_s: 0.5
  particle_spacing_m: 0.01
  tank: {width_m: 0.584, height_m: 0.4}
  probes:
  - {kind: gauge, name: g1, x_m: 0.1}
  - {kind: gauge, name: g2, x_m: 0.2}
  - {kind: pressure, name: p1, x_m: 0.5, z_m: 0.01}
"""


def _write(tmp_path: Path, text: str, name: str = "scene.yaml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _error(path: Path, root) -> str:
    with pytest.raises(SceneError) as info:
        load_scene(path, root=root)
    msg = str(info.value)
    assert "\n" not in msg
    return msg


def test_valid_scene_resolves_defaults(tmp_path, fake_scene_class):
    p = _write(tmp_path, "name: dam\n" + NEAR)
    scene, resolved = load_scene(p, root=fake_scene_class)
    assert scene.near_field.tank.width_m == pytest.approx(0.584)
    assert scene.far_field is None and scene.nest is None
    data = json.loads(resolved)
    assert data["output"] == {"snapshot_interval_s": None, "vtk": True, "netcdf_snapshots": True,
                              "checkpoint_interval_min": 10.0}
    assert data["near_field"]["probes"][2]["z_m"] == pytest.approx(0.01)
    assert data["description"] == ""


def test_resolved_yaml_loads_again_to_the_same_scene(tmp_path, fake_scene_class):
    _write(tmp_path, "x,z\n0,0\n", "bathy.csv")
    p = _write(tmp_path, "name: dam\n" + NEAR + "  bathymetry_file: bathy.csv\n")
    _, resolved = load_scene(p, root=fake_scene_class)
    (tmp_path / "run").mkdir()  # the resolved scene lives next to the results, away from the scene
    again = _write(tmp_path / "run", resolved_yaml(resolved, source=p), "scene.resolved.yaml")
    _, resolved2 = load_scene(again, root=fake_scene_class)
    assert resolved2 == resolved


def test_file_keys_resolved_relative_to_scene_dir(tmp_path, monkeypatch, fake_scene_class):
    (tmp_path / "cases" / "data").mkdir(parents=True)
    bathy = tmp_path / "cases" / "data" / "bathy.csv"
    bathy.write_text("x,z\n")
    p = _write(tmp_path / "cases", "name: dam\n" + NEAR + "  bathymetry_file: data/bathy.csv\n")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    scene, resolved = load_scene(Path("..") / "cases" / "scene.yaml", root=fake_scene_class)
    assert Path(scene.near_field.bathymetry_file) == bathy.resolve()
    assert json.loads(resolved)["near_field"]["bathymetry_file"] == str(bathy.resolve())


@pytest.mark.parametrize("text, expected", [
    # unknown key, nested, with suggestion
    ("name: d\n" + NEAR.replace("width_m: 0.584", "widht_m: 0.584"),
     "near_field.tank: unknown key 'widht_m', did you mean 'width_m'?"),
    # unknown key at the top level
    ("nmae: d\n" + NEAR, "unknown key 'nmae', did you mean 'name'?"),
    # unknown key inside a discriminated-union list entry (the tag is not shown in the path)
    ("name: d\n" + NEAR.replace("name: g2, x_m: 0.2", "name: g2, xm: 0.2"),
     "near_field.probes[1]: unknown key 'xm', did you mean 'x_m'?"),
    # unknown key with no near match lists the valid keys
    ("name: d\n" + NEAR + "  zzzzzz: 1\n",
     "near_field: unknown key 'zzzzzz' (valid keys here: duration_s, particle_spacing_m, tank, probes, "
     "bathymetry_file, snapshot_interval_s, dt_s, diverge_at_step)"),
    # wrong type
    ("name: d\n" + NEAR.replace("duration_s: 0.5", "duration_s: half"),
     "near_field.duration_s: must be a valid number, unable to parse string as a number (got 'half')"),
    # negative size
    ("name: d\n" + NEAR.replace("height_m: 0.4", "height_m: -0.4"),
     "near_field.tank.height_m: must be greater than 0 (got -0.4)"),
    # missing key
    ("name: d\n" + NEAR.replace("  particle_spacing_m: 0.01\n", ""),
     "near_field.particle_spacing_m: required key is missing"),
    # a typo'd required key is reported as the unknown key, not as the missing one
    ("name: d\n" + NEAR.replace("particle_spacing_m", "particle_spacin_m"),
     "near_field: unknown key 'particle_spacin_m', did you mean 'particle_spacing_m'?"),
    # validator blaming a key below its model ("key: problem")
    ("name: d\n" + NEAR.replace("x_m: 0.5,", "x_m: 0.9,"),
     "near_field.probes[2].x_m: must be inside the domain (0 … 0.584 m)"),
    # validator blaming a key in the "key = value problem" form
    ("name: d\n" + NEAR.replace("particle_spacing_m: 0.01", "particle_spacing_m: 0.5"),
     "near_field.particle_spacing_m: must be smaller than the tank (got 0.5)"),
    # discriminator typo
    ("name: d\n" + NEAR.replace("kind: pressure", "kind: presure"),
     "near_field.probes[2].kind: unknown kind 'presure', did you mean 'pressure'? (one of 'gauge', 'pressure')"),
    # output block
    ("name: d\n" + NEAR + "output: {snapshot_interval: 0.1}\n",
     "output: unknown key 'snapshot_interval', did you mean 'snapshot_interval_s'?"),
    ("name: d\n" + NEAR + "output: {snapshot_interval_s: 0}\n",
     "output.snapshot_interval_s: must be greater than 0 (got 0)"),
    # scene-level rules
    ("name: d\n", "a scene needs near_field or far_field (or both)"),
    ("name: d\nnest: {section: toe}\n" + NEAR, "nest: needs both far_field and near_field (far_field missing)"),
    ("name: d\nfar_field: {duration_s: 10, depth_m: 12, lenght_m: 3000}\n",
     "far_field: unknown key 'lenght_m', did you mean 'length_m'?"),
])
def test_one_line_errors(tmp_path, fake_scene_class, text, expected):
    p = _write(tmp_path, text)
    assert _error(p, fake_scene_class) == f"{p}: {expected}"


def test_missing_file_key_names_the_key(tmp_path, fake_scene_class):
    p = _write(tmp_path, "name: d\n" + NEAR + "  bathymetry_file: nothere.csv\n")
    assert _error(p, fake_scene_class) == \
        f"{p}: near_field.bathymetry_file: file not found: {(tmp_path / 'nothere.csv').resolve()}"


@pytest.mark.parametrize("text, expected", [
    ("name: d\nnear_field:\n  duration_s: 1\n tank: {}\n",
     "line 4, column 2: YAML syntax error: expected <block end>, but found '<block mapping start>'"),
    ("name: d\nname: e\n", "line 2, column 1: duplicate key 'name'"),
    ("", "a scene must be a mapping with keys (name, description, far_field, nest, near_field, output), "
         "got an empty file"),
    ("- a\n- b\n", "a scene must be a mapping with keys (name, description, far_field, nest, near_field, "
                   "output), got a list"),
])
def test_yaml_problems_are_one_line(tmp_path, fake_scene_class, text, expected):
    p = _write(tmp_path, text)
    assert _error(p, fake_scene_class) == f"{p}: {expected}"


def test_missing_scene_file(tmp_path, fake_scene_class):
    p = tmp_path / "nope.yaml"
    assert _error(p, fake_scene_class) == f"{p}: scene file not found"
    assert _error(tmp_path, fake_scene_class) == f"{tmp_path}: is a directory, not a scene file"


def test_real_scene_wires_the_real_sub_schemas():
    """The default Scene uses mps/boussinesq/coupling options where they exist, and a loud
    placeholder (refusing any value) where one is missing."""
    import importlib

    for key, module, name in (("near_field", "mps.options", "NearField"),
                              ("far_field", "boussinesq.options", "FarField"),
                              ("nest", "coupling.options", "Nest")):
        (member,) = _expand(Scene.model_fields[key].annotation)
        try:
            expected = getattr(importlib.import_module(module), name)
        except (ImportError, AttributeError):
            assert member.__name__.startswith("Unavailable_")
        else:
            assert member is expected


def test_unavailable_sub_schema_refuses_loudly(tmp_path):
    from coupling.scene import _unavailable, make_scene_class

    root = make_scene_class(near_field=_unavailable("mps.options.NearField"),
                            far_field=_unavailable("boussinesq.options.FarField"),
                            nest=_unavailable("coupling.options.Nest"))
    p = _write(tmp_path, "name: d\nnear_field: {duration_s: 1}\n")
    assert _error(p, root) == \
        f"{p}: near_field: not available in this install (mps.options.NearField cannot be imported)"


CASES = sorted((REPO / "cases").glob("*.yaml"))


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_shipped_cases_validate(case):
    """Every scene in cases/ loads with the real schema."""
    scene, resolved = load_scene(case)
    assert json.loads(resolved)["name"] == scene.name


def test_suggestions_through_dicts_and_smart_unions(tmp_path):
    """The walk follows dict values, non-discriminated unions (pydantic puts the member's class
    name in the location) and optional lists; the suggestion comes from the model reached."""
    from typing import Optional, Union

    from pydantic import BaseModel, ConfigDict

    from coupling.scene import make_scene_class

    class Sponge(BaseModel):
        model_config = ConfigDict(extra="forbid")
        width_m: float

    class Wall(BaseModel):
        model_config = ConfigDict(extra="forbid")
        crest_m: float

    class Far(BaseModel):
        model_config = ConfigDict(extra="forbid")
        duration_s: float
        sponges: dict[str, Sponge] = {}
        ends: Optional[list[Union[Sponge, Wall]]] = None

    root = make_scene_class(far_field=Far)
    p = _write(tmp_path, "name: d\nfar_field:\n  duration_s: 1\n  sponges: {west: {widht_m: 2}}\n")
    assert _error(p, root) == f"{p}: far_field.sponges.west: unknown key 'widht_m', did you mean 'width_m'?"
    p = _write(tmp_path, "name: d\nfar_field:\n  duration_s: 1\n  ends: [{width_m: 1}, {crestm: 2}]\n")
    assert _error(p, root) == f"{p}: far_field.ends[1]: unknown key 'crestm', did you mean 'crest_m'?"
