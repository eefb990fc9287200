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


# --------------------------------------------------------------------------------------
# non-finite numbers, YAML 1.1 booleans, self-referential and very deep YAML (real schema)

TANK = (REPO / "cases" / "hydrostatic_tank.yaml").read_text(encoding="utf-8")


def _assert_tank_edit_refused(tmp_path, old, new, expected):
    """The hydrostatic case with ``old`` replaced by ``new`` is refused with the one line ``expected``."""
    assert old in TANK
    p = _write(tmp_path, TANK.replace(old, new, 1))
    assert _error(p, None) == f"{p}: {expected}"


@pytest.mark.parametrize("old, new, expected", [
    ("duration_s: 2.0", "duration_s: .inf", "near_field.duration_s: must be a finite number (got inf)"),
    ("still_water_level_m: 0.5", "still_water_level_m: .nan",
     "near_field.probes[1].still_water_level_m: must be a finite number (got nan)"),
    ("z_max_m: 0.6}", "z_max_m: .inf}", "near_field.domain.z_max_m: must be a finite number (got inf)"),
    ("box_m: [0.0, 0.3, 0.0, 0.5]", "box_m: [0.0, -.inf, 0.0, 0.5]",
     "near_field.fluid_regions[0].box_m[1]: must be a finite number (got -inf)"),
    ("probe_interval_s: 0.005", "probe_interval_s: 0.005\n  numerics: {courant: .NaN}",
     "near_field.numerics.courant: must be a finite number (got nan)"),
    ("probe_interval_s: 0.005", "probe_interval_s: 0.005\noutput: {checkpoint_interval_min: .inf}",
     "output.checkpoint_interval_min: must be a finite number (got inf)"),
    # a float | list union: the list member's error, not the scalar member's "must be a valid number (got a list)"
    ("probe_interval_s: 0.005", "probe_interval_s: 0.005\n  inflows: [{name: i, region: {box_m: [-0.3, 0.0, 0.0, "
     "0.2]}, direction: '+x', flow_rate_m2_s: [[0, 0.01], [.inf, 0.02]]}]",
     "near_field.inflows[0].flow_rate_m2_s[1][0]: must be a finite number (got inf)"),
])
def test_infinite_and_nan_numbers_are_refused(tmp_path, old, new, expected):
    _assert_tank_edit_refused(tmp_path, old, new, expected)


@pytest.mark.parametrize("old, new, expected", [
    ("duration_s: 2.0", "duration_s: yes", "near_field.duration_s: must be a valid number, unable to parse string as a number (got 'yes')"),
    ("x_m: 0.15, still", "x_m: on, still", "near_field.probes[1].x_m: must be a valid number, unable to parse string as a number (got 'on')"),
    ("box_m: [0.0, 0.3, 0.0, 0.5]", "box_m: [0.0, 0.3, no, 0.5]",
     "near_field.fluid_regions[0].box_m[2]: must be a valid number, unable to parse string as a number (got 'no')"),
    ("probe_interval_s: 0.005", "probe_interval_s: 0.005\noutput: {snapshot_interval_s: off}",
     "output.snapshot_interval_s: must be a valid number, unable to parse string as a number (got 'off')"),
])
def test_yaml_1_1_booleans_are_no_numbers(tmp_path, old, new, expected):
    """YAML 1.2 booleans: yes / no / on / off load as strings (PyYAML's YAML 1.1 made them True / False, which
    a number field took as 1 / 0), so a number field refuses them by name."""
    _assert_tank_edit_refused(tmp_path, old, new, expected)


@pytest.mark.parametrize("old, new, expected", [
    ("duration_s: 2.0", "duration_s: true", "near_field.duration_s: must be a number, not true"),
    ("box_m: [0.0, 0.3, 0.0, 0.5]", "box_m: [0.0, 0.3, false, 0.5]",
     "near_field.fluid_regions[0].box_m[2]: must be a number, not false"),
    ("x_m: 0.15, still", "x_m: true, still", "near_field.probes[1].x_m: must be a number, not true"),
    ("probe_interval_s: 0.005", "probe_interval_s: 0.005\noutput: {snapshot_interval_s: true}",
     "output.snapshot_interval_s: must be a number, not true"),
    # a float | list union: the scalar meets the float
    ("probe_interval_s: 0.005", "probe_interval_s: 0.005\n  inflows: [{name: i, region: {box_m: [-0.3, 0.0, 0.0, "
     "0.2]}, direction: '+x', flow_rate_m2_s: true}]", "near_field.inflows[0].flow_rate_m2_s: must be a number, not true"),
])
def test_booleans_are_no_numbers(tmp_path, old, new, expected):
    """pydantic's lax mode reads a YAML true as 1.0 (``duration_s: true`` ran a 1 s simulation); a key whose
    every type is a number refuses a boolean by name."""
    _assert_tank_edit_refused(tmp_path, old, new, expected)


def test_real_booleans_and_ints_for_floats_still_load(tmp_path):
    p = _write(tmp_path, TANK.replace("duration_s: 2.0", "duration_s: 2\n  viscosity: no", 1)
               + "output: {vtk: off, netcdf_snapshots: yes}\n")
    scene, _ = load_scene(p)
    assert scene.near_field.duration_s == 2.0 and scene.near_field.viscosity is False
    assert scene.output.vtk is False and scene.output.netcdf_snapshots is True


@pytest.mark.parametrize("text, expected", [
    ("a: &a [*a]\n", "line 1, column 8: alias *a is inside its own anchor &a (a structure containing itself)"),
    ("name: d\nnear_field: &n {walls: [*n]}\n",
     "line 2, column 25: alias *n is inside its own anchor &n (a structure containing itself)"),
    ("name: d\nnear_field: " + "[" * 1200 + "\n", "line 2, column 112: lists and mappings nested more than 100 "
                                                   "levels deep"),
    ("name: d\nnear_field: " + "[" * 1200 + "]" * 1200 + "\n",
     "line 2, column 112: lists and mappings nested more than 100 levels deep"),
    ("name: d\nnear_field: " + "{a: " * 600 + "1" + "}" * 600 + "\n",
     "line 2, column 409: lists and mappings nested more than 100 levels deep"),
], ids=["self_list", "self_mapping", "deep_unclosed", "deep_lists", "deep_mappings"])
def test_self_referential_and_deep_yaml_is_one_line(tmp_path, fake_scene_class, text, expected):
    p = _write(tmp_path, text)
    assert _error(p, fake_scene_class) == f"{p}: {expected}"


def test_self_referential_and_deep_yaml_exit_2_in_the_cli(tmp_path, capsys):
    from coupling.cli import main

    for text in ("a: &a [*a]\n", "name: d\nnear_field: " + "[" * 1200 + "\n"):
        p = _write(tmp_path, text)
        assert main(["validate", str(p)]) == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith(f"{p}: line ") and "\n" not in err


def test_an_alias_used_twice_is_no_self_reference(tmp_path):
    text = TANK.replace("box_m: [0.0, 0.3, 0.0, 0.5]", "box_m: &water [0.0, 0.3, 0.0, 0.5]", 1)
    text = text.replace("    - box_m: [-0.05, 0.0, -0.05, 0.6]    # left wall\n",
                        "    - box_m: [-0.05, 0.0, -0.05, 0.6]    # left wall\n    - box_m: *water\n", 1)
    assert "*water" in text
    scene, _ = load_scene(_write(tmp_path, text))
    assert scene.near_field.walls[1].box_m == scene.near_field.fluid_regions[0].box_m == (0.0, 0.3, 0.0, 0.5)


def test_resolve_file_keys_refuses_a_structure_containing_itself(tmp_path):
    from coupling.scene import resolve_file_keys

    data = {"near_field": {"walls": []}}
    data["near_field"]["walls"].append(data["near_field"])
    with pytest.raises(ValueError, match=r"^near_field\.walls\[0\]: contains itself"):
        resolve_file_keys(data, tmp_path)
    deep: list = []
    for _ in range(1200):
        deep = [deep]
    with pytest.raises(ValueError, match="nested more than 100 levels deep"):
        resolve_file_keys({"a": deep}, tmp_path)
    shared = [1.0, 2.0]  # the same list twice (a YAML alias used twice) is fine
    assert resolve_file_keys({"a": shared, "b": {"c": shared}}, tmp_path) == {"a": shared, "b": {"c": shared}}
