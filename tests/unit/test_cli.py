"""CLI: validate / run / --version, exit codes, one-line errors, nothing written on bad input,
--force semantics.  Uses the fake schema and fake solvers of tests/conftest.py."""

from __future__ import annotations

import json
import os
import sys
import types

import pytest
import xarray as xr
import yaml

from coupling.cli import main
from coupling.output import version

from _cli_output import one_line

SCENE = """\
name: fake_dam
near_field:
  duration_s: 0.05
  dt_s: 0.01
  particle_spacing_m: 0.01
  tank: {width_m: 0.584, height_m: 0.4}
  snapshot_interval_s: 0.02
  probes:
  - {kind: gauge, name: g1, x_m: 0.1}
"""


@pytest.fixture
def scene_file(tmp_path):
    p = tmp_path / "scene.yaml"
    p.write_text(SCENE)
    return p


def test_version(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"flume-nest {version()}"


def test_validate_ok(scene_file, fake_solvers, capsys):
    assert main(["validate", str(scene_file)]) == 0
    assert capsys.readouterr().out.strip() == f"{scene_file}: ok (fake_dam: near_field 0.05 s)"


@pytest.mark.parametrize("edit, expected", [
    (("width_m: 0.584", "widht_m: 0.584"), "near_field.tank: unknown key 'widht_m', did you mean 'width_m'?"),
    (("duration_s: 0.05", "duration_s: [1]"), "near_field.duration_s: must be a valid number (got a list)"),
    (("height_m: 0.4", "height_m: -0.4"), "near_field.tank.height_m: must be greater than 0 (got -0.4)"),
    (("x_m: 0.1", "x_m: 2.0"), "near_field.probes[0].x_m: must be inside the domain (0 … 0.584 m)"),
    (("  probes:", "  bathymetry_file: missing.csv\n  probes:"), "near_field.bathymetry_file: file not found: "),
    (("  tank:", " tank:"), "YAML syntax error"),
])
@pytest.mark.parametrize("command", ["validate", "run"])
def test_bad_scene_one_line_exit_2_nothing_written(tmp_path, scene_file, fake_solvers, capsys, command,
                                                   edit, expected):
    scene_file.write_text(SCENE.replace(*edit))
    out = tmp_path / "out"
    argv = [command, str(scene_file)] + (["--out", str(out)] if command == "run" else [])
    assert main(argv) == 2
    line = one_line(capsys)
    assert line.startswith(f"{scene_file}: ") and expected in line
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scene.yaml"]


def test_missing_scene_file(tmp_path, fake_solvers, capsys):
    assert main(["run", str(tmp_path / "nope.yaml"), "--out", str(tmp_path / "out")]) == 2
    assert one_line(capsys) == f"{tmp_path / 'nope.yaml'}: scene file not found"
    assert not (tmp_path / "out").exists()


def test_run_writes_results(tmp_path, scene_file, fake_solvers, capsys):
    out = tmp_path / "runs" / "dam"
    assert main(["run", str(scene_file), "--out", str(out), "--quiet"]) == 0
    assert capsys.readouterr() == ("", "")
    resolved = yaml.safe_load((out / "scene.resolved.yaml").read_text())
    assert resolved["near_field"]["tank"]["width_m"] == 0.584
    with xr.open_dataset(out / "probes.nc") as ds:
        assert json.loads(ds.attrs["scene"]) == resolved
        assert ds.sizes["time"] == 6
    assert len(list((out / "snapshots").glob("particles_*.nc"))) == 4  # 0, 0.02, 0.04, 0.05
    assert (out / "vtk" / "particles.pvd").is_file()
    # the resolved scene validates again
    assert main(["validate", str(out / "scene.resolved.yaml")]) == 0


def test_run_far_field_only(tmp_path, fake_solvers, capsys):
    p = tmp_path / "far.yaml"
    p.write_text("name: far\nfar_field: {duration_s: 0.03, depth_m: 12, length_m: 3000}\n")
    assert main(["run", str(p), "--out", str(tmp_path / "out")]) == 0
    assert "far field: 3 steps" in capsys.readouterr().out
    assert (tmp_path / "out" / "probes.nc").is_file()


def test_divergence_exit_3_keeps_snapshots(tmp_path, scene_file, fake_solvers, capsys):
    scene_file.write_text(SCENE + "  diverge_at_step: 4\n")
    out = tmp_path / "out"
    assert main(["run", str(scene_file), "--out", str(out), "--quiet"]) == 3
    line = one_line(capsys)
    assert line.startswith("near field: diverged at t=0.03 s after 3 steps: pressure is NaN")
    assert len(list((out / "snapshots").glob("particles_*.nc"))) == 3  # 0, 0.02, last good 0.03
    assert (out / "probes.nc").is_file()


def test_non_empty_dir_refused_without_force(tmp_path, scene_file, fake_solvers, capsys):
    out = tmp_path / "out"
    out.mkdir()
    keep = out / "notes.txt"
    keep.write_text("mine")
    stamp = os.stat(keep).st_mtime_ns
    assert main(["run", str(scene_file), "--out", str(out)]) == 2
    assert "output directory is not empty (use --force" in one_line(capsys)
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"] and os.stat(keep).st_mtime_ns == stamp
    # --force does not wipe a directory that holds no previous run
    assert main(["run", str(scene_file), "--out", str(out), "--force"]) == 2
    assert "holds no previous flume-nest run" in one_line(capsys)
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"] and keep.read_text() == "mine"


def test_force_replaces_a_previous_run(tmp_path, scene_file, fake_solvers, capsys):
    out = tmp_path / "out"
    scene_file.write_text(SCENE.replace("snapshot_interval_s: 0.02", "snapshot_interval_s: 0.01"))
    assert main(["run", str(scene_file), "--out", str(out), "--quiet"]) == 0
    assert len(list((out / "snapshots").glob("*.nc"))) == 6
    scene_file.write_text(SCENE)
    assert main(["run", str(scene_file), "--out", str(out), "--quiet"]) == 2  # not without --force
    capsys.readouterr()
    assert main(["run", str(scene_file), "--out", str(out), "--quiet", "--force"]) == 0
    assert len(list((out / "snapshots").glob("*.nc"))) == 4  # no stale snapshot left
    assert len(list((out / "vtk").glob("*.vtu"))) == 4


def test_bad_scene_with_force_leaves_previous_run_alone(tmp_path, scene_file, fake_solvers, capsys):
    out = tmp_path / "out"
    assert main(["run", str(scene_file), "--out", str(out), "--quiet"]) == 0
    before = sorted(p.relative_to(out) for p in out.rglob("*"))
    scene_file.write_text(SCENE.replace("dt_s", "dt_ss"))
    assert main(["run", str(scene_file), "--out", str(out), "--force"]) == 2
    assert "unknown key 'dt_ss', did you mean 'dt_s'?" in one_line(capsys)
    assert sorted(p.relative_to(out) for p in out.rglob("*")) == before


def test_solver_value_error_is_a_scene_error(tmp_path, scene_file, fake_solvers, monkeypatch, capsys):
    def refuse(opts):
        raise ValueError("the fluid column does not fit in the tank")

    monkeypatch.setattr(fake_solvers, "from_options", staticmethod(refuse))
    out = tmp_path / "out"
    assert main(["run", str(scene_file), "--out", str(out)]) == 2
    assert one_line(capsys) == f"{scene_file}: near_field: the fluid column does not fit in the tank"
    assert not out.exists()


NEST = SCENE + "far_field: {duration_s: 0.05, depth_m: 12, length_m: 3000}\nnest: {section: toe}\n"


def test_nest_dispatches_to_the_pipeline(tmp_path, scene_file, fake_solvers, monkeypatch, capsys):
    calls = []

    def run_nest(scene, out_dir, scene_json, progress):
        calls.append((scene.nest.section, out_dir, json.loads(scene_json)["name"], progress))
        return {"diverged": None}

    monkeypatch.setitem(sys.modules, "coupling.pipeline", types.SimpleNamespace(run_nest=run_nest))
    scene_file.write_text(NEST)
    out = tmp_path / "out"
    assert main(["run", str(scene_file), "--out", str(out), "--quiet"]) == 0
    assert calls == [("toe", out, "fake_dam", False)]
    assert (out / "scene.resolved.yaml").is_file()


def test_nest_divergence_exit_3(tmp_path, scene_file, fake_solvers, monkeypatch):
    monkeypatch.setitem(sys.modules, "coupling.pipeline",
                        types.SimpleNamespace(run_nest=lambda *a: {"diverged": "near field: NaN"}))
    scene_file.write_text(NEST)
    assert main(["run", str(scene_file), "--out", str(tmp_path / "out"), "--quiet"]) == 3


@pytest.mark.parametrize("module, text, expected", [
    ("mps.model", SCENE, "near_field: this install has no near field solver (mps.model.MPSModel cannot "
                         "be imported)"),
    ("coupling.pipeline", NEST, "nest: this install has no nest pipeline (coupling.pipeline.run_nest "
                                "cannot be imported)"),
])
def test_missing_solver_exit_2_nothing_written(tmp_path, scene_file, fake_solvers, monkeypatch, capsys,
                                               module, text, expected):
    monkeypatch.setitem(sys.modules, module, types.SimpleNamespace())  # present, without the class
    scene_file.write_text(text)
    out = tmp_path / "out"
    assert main(["run", str(scene_file), "--out", str(out)]) == 2
    assert one_line(capsys) == f"{scene_file}: {expected}"
    assert not out.exists()


def test_report_plugin_registers_its_sub_command(tmp_path, monkeypatch, capsys):
    def register_cli(sub):
        p = sub.add_parser("report")
        p.add_argument("dir")
        p.set_defaults(func=lambda args: print(f"report of {args.dir}") or 0)

    monkeypatch.setitem(sys.modules, "coupling.report", types.SimpleNamespace(register_cli=register_cli))
    assert main(["report", str(tmp_path)]) == 0
    assert capsys.readouterr().out.strip() == f"report of {tmp_path}"


def _late_refusal(scene, out_dir, scene_json, progress, scene_path="scene"):
    """A pipeline that writes a far-field file, then finds the input bad (e.g. a missing section)."""
    from coupling.errors import SceneError
    from coupling.output import write_text

    write_text(out_dir / "far_field" / "sections.nc", "partial")
    raise SceneError(f"{scene_path}: nest.section: 'toe' is not a section of the far field")


def test_late_bad_input_leaves_a_fresh_dir_absent(tmp_path, scene_file, fake_solvers, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "coupling.pipeline", types.SimpleNamespace(run_nest=_late_refusal))
    scene_file.write_text(NEST)
    out = tmp_path / "out"
    assert main(["run", str(scene_file), "--out", str(out), "--quiet"]) == 2
    assert one_line(capsys) == f"{scene_file}: nest.section: 'toe' is not a section of the far field"
    assert not out.exists()


def test_late_bad_input_with_force_restores_the_previous_run(tmp_path, scene_file, fake_solvers, monkeypatch,
                                                             capsys):
    out = tmp_path / "out"
    assert main(["run", str(scene_file), "--out", str(out), "--quiet"]) == 0
    before = _tree(out)
    monkeypatch.setitem(sys.modules, "coupling.pipeline", types.SimpleNamespace(run_nest=_late_refusal))
    scene_file.write_text(NEST)
    assert main(["run", str(scene_file), "--out", str(out), "--quiet", "--force"]) == 2
    capsys.readouterr()
    assert _tree(out) == before



def _tree(out):
    return {p.relative_to(out): (p.read_bytes() if p.is_file() else None) for p in out.rglob("*")}


def test_force_replaces_only_the_previous_runs_entries(tmp_path, scene_file, fake_solvers, capsys):
    """--force replaces the previous run's entries (its manifest, the tool's names) and leaves the user's own
    files in DIR -- notes, a data folder, the scene file itself -- as they were, and says so."""
    out = tmp_path / "out"
    assert main(["run", str(scene_file), "--out", str(out), "--quiet"]) == 0
    assert (out / ".flume-nest-files").read_text().split("\n") == ["probes.nc", "scene.resolved.yaml", "snapshots",
                                                                  "vtk"]
    (out / "notes.txt").write_text("mine")
    (out / "mydata").mkdir()
    (out / "mydata" / "a.csv").write_text("1,2")
    (out / "my_scene.yaml").write_text(SCENE)
    mine = {k: v for k, v in _tree(out).items() if k.parts[0] in ("notes.txt", "mydata", "my_scene.yaml")}
    assert main(["run", str(out / "my_scene.yaml"), "--out", str(out), "--force"]) == 0
    printed = capsys.readouterr().out
    assert f"note: {out}: kept my_scene.yaml, mydata, notes.txt (not results of the previous run)" in printed
    assert {k: v for k, v in _tree(out).items() if k.parts[0] in ("notes.txt", "mydata", "my_scene.yaml")} == mine
    assert (out / "probes.nc").is_file() and not (out / ".flume-nest-previous").exists()
    assert "notes.txt" not in (out / ".flume-nest-files").read_text().split("\n")


def test_a_crash_with_force_puts_the_previous_run_back(tmp_path, scene_file, fake_solvers, monkeypatch, capsys):
    """A crash (a bug, not bad input) in a --force run re-raises and leaves DIR as it was: the previous run
    back in place, the user's files untouched, no half-written new run."""
    out = tmp_path / "out"
    assert main(["run", str(scene_file), "--out", str(out), "--quiet"]) == 0
    (out / "notes.txt").write_text("mine")
    before = _tree(out)

    def crash(*args, **kwargs):
        from coupling.output import write_text

        write_text(out / "probes.nc", "half")
        raise RuntimeError("a bug")

    monkeypatch.setattr("coupling.cli.run_model", crash)
    with pytest.raises(RuntimeError, match="a bug"):
        main(["run", str(scene_file), "--out", str(out), "--quiet", "--force"])
    assert _tree(out) == before


def test_an_unusable_out_is_one_line_and_writes_nothing(tmp_path, scene_file, fake_solvers, capsys):
    """--out below a file (or anywhere mkdir fails) is bad input: one line naming DIR, exit 2, nothing made."""
    (tmp_path / "afile").write_text("x")
    out = tmp_path / "afile" / "sub"
    before = _tree(tmp_path)
    assert main(["run", str(scene_file), "--out", str(out), "--quiet"]) == 2
    assert one_line(capsys).startswith(f"{out}: cannot use it as the output directory: ")
    assert _tree(tmp_path) == before


def test_late_bad_input_removes_the_parents_it_made(tmp_path, scene_file, fake_solvers, monkeypatch, capsys):
    """--out deep/a/b, none of which existed: a late refusal removes all three, not only b."""
    monkeypatch.setitem(sys.modules, "coupling.pipeline", types.SimpleNamespace(run_nest=_late_refusal))
    scene_file.write_text(NEST)
    assert main(["run", str(scene_file), "--out", str(tmp_path / "deep" / "a" / "b"), "--quiet"]) == 2
    capsys.readouterr()
    assert not (tmp_path / "deep").exists()

def test_validate_notes_a_paddle_room_longer_than_its_flat_bed(capsys):
    from pathlib import Path

    case = Path(__file__).resolve().parents[2] / "cases" / "goda_vertical_wall_irregular.yaml"
    assert main(["validate", str(case)]) == 0
    out = capsys.readouterr().out
    assert ("note: near_field.wavemaker.max_forward_m = 0.35 m is more than the flat bed in front of the paddle "
            "(0.3 m)") in out


def test_warnings_print_asone_line():
    """A scene check's warning reaches the user as one 'warning: ...' line, without the pydantic source line it
    was raised from (real CLI, real schema, in a subprocess: pytest records warnings instead of printing them)."""
    import subprocess
    from pathlib import Path

    case = Path(__file__).resolve().parents[2] / "cases" / "mase_kirby_1992.yaml"
    p = subprocess.run([sys.executable, "-m", "coupling.cli", "validate", str(case)], capture_output=True, text=True,
                       env={**os.environ, "PYTHONWARNINGS": "default"})
    assert p.returncode == 0
    assert p.stdout.startswith(f"{case}: ok (mase_kirby_1992: far_field 790 s)")
    assert p.stderr.splitlines() == [p.stderr.strip()] and p.stderr.startswith("warning: far_field.wavemaker: kh = ")
    assert "pydantic" not in p.stderr


def test_schema_checks_the_shipped_cases_and_catches_a_typo(tmp_path, capsys):
    """flume-nest schema: the scene format as JSON Schema; every case validates against it, a misspelt key does
    not, and --out refuses to replace a file without --force."""
    from pathlib import Path

    import jsonschema

    out = tmp_path / "scene.schema.json"
    assert main(["schema", "--out", str(out)]) == 0
    schema = json.loads(out.read_text())
    assert schema["$schema"].endswith("2020-12/schema")
    v = jsonschema.Draft202012Validator(schema)
    cases = sorted((Path(__file__).resolve().parents[2] / "cases").glob("*.yaml"))
    assert len(cases) >= 10
    for case in cases:
        assert not list(v.iter_errors(yaml.safe_load(case.read_text()))), case.name
    bad = yaml.safe_load(cases[0].read_text())
    part = "near_field" if "near_field" in bad else "far_field"
    bad[part]["duration"] = bad[part].pop("duration_s")
    assert list(v.iter_errors(bad))
    assert main(["schema", "--out", str(out)]) == 2
    assert one_line(capsys) == f"{out}: exists (use --force to replace it)"
    capsys.readouterr()
    assert main(["schema"]) == 0
    assert json.loads(capsys.readouterr().out) == schema


def test_validate_notes_the_far_fields_numerical_damping(tmp_path, capsys):
    """A far field at ~12 cells per wavelength: validate says how much of the height the scheme will take on the way
    to the gauge (boussinesq.options.FarField.damping_estimate); with weno5, or resolved, it says nothing."""
    from boussinesq.options import FarField

    far = dict(duration_s=20.0, x_min_m=0.0, x_max_m=40.0, dx_m=0.25, bathymetry=[[0.0, 1.0], [40.0, 1.0]],
               wavemaker=dict(type="regular", x_m=5.0, period_s=2.0, height_m=0.05),
               sponges=dict(left=dict(width_m=4.0), right=dict(width_m=6.0)), gauges=[dict(name="far", x_m=30.0)])
    est = FarField(**far).damping_estimate(2.0, 30.0)
    # T = 2 s in 1 m: L ~ 5.4 m, ~22 cells; MUSCL ~3.9 % per wavelength (0.094 (16/22)^3) over ~4.6 wavelengths
    assert 0.12 < est < 0.25
    for rec, dx, noted in (("muscl", 0.25, True), ("weno5", 0.25, False), ("muscl", 0.05, False)):
        p = tmp_path / f"{rec}{dx}.yaml"
        p.write_text(yaml.safe_dump(dict(name="far", far_field=dict(far, reconstruction=rec, dx_m=dx))))
        assert main(["validate", str(p)]) == 0
        out = capsys.readouterr().out
        assert ("note: far_field: the scheme's numerical damping" in out) == noted, (rec, dx, out)
        if noted:
            assert f"about {100 * est:.3g} % at T = 2 s of the wave height between the wavemaker and 'far'" in out


def test_schema_out_a_directory_or_below_a_file_isone_line(tmp_path, capsys):
    (tmp_path / "d").mkdir()
    assert main(["schema", "--out", str(tmp_path / "d"), "--force"]) == 2
    assert one_line(capsys) == f"{tmp_path / 'd'}: is a directory (give a file name)"
    (tmp_path / "afile").write_text("x")
    assert main(["schema", "--out", str(tmp_path / "afile" / "s.json")]) == 2
    assert one_line(capsys).startswith(f"{tmp_path / 'afile' / 's.json'}: cannot write it: ")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile", "d"] and not any((tmp_path / "d").iterdir())


def test_a_solver_message_that_names_its_key_is_not_labelled_twice(tmp_path, scene_file, fake_solvers,
                                                                   monkeypatch, capsys):
    def refuse(opts):
        raise ValueError("near_field.wavemaker: the stroke does not fit the room")

    monkeypatch.setattr(fake_solvers, "from_options", staticmethod(refuse))
    assert main(["run", str(scene_file), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    assert one_line(capsys) == f"{scene_file}: near_field.wavemaker: the stroke does not fit the room"


def test_validate_refuses_what_run_refuses(tmp_path, scene_file, fake_solvers, monkeypatch, capsys):
    """validate runs the checks run makes before writing (the solver's own, from_options), not only the schema's:
    a scene the solver refuses is not 'ok'."""
    assert main(["validate", str(scene_file)]) == 0
    capsys.readouterr()

    def refuse(opts):
        raise ValueError("the fluid column does not fit in the tank")

    monkeypatch.setattr(fake_solvers, "from_options", staticmethod(refuse))
    assert main(["validate", str(scene_file)]) == 2
    assert one_line(capsys) == f"{scene_file}: near_field: the fluid column does not fit in the tank"


def test_an_out_that_fails_half_way_leaves_no_parent_behind(tmp_path, scene_file, fake_solvers, monkeypatch,
                                                            capsys):
    """mkdir of --out deep/a/b fails after making deep/a (a permission, a full disk): one line, exit 2, and
    the parents it made are removed again."""
    from pathlib import Path

    real = Path.mkdir

    def mkdir(self, mode=0o777, parents=False, exist_ok=False):
        if self.name == "b":
            real(self.parent, parents=True, exist_ok=True)
            raise PermissionError(13, "Permission denied", str(self))
        return real(self, mode, parents, exist_ok)

    monkeypatch.setattr(Path, "mkdir", mkdir)
    out = tmp_path / "deep" / "a" / "b"
    assert main(["run", str(scene_file), "--out", str(out), "--quiet"]) == 2
    assert one_line(capsys) == f"{out}: cannot use it as the output directory: Permission denied"
    assert not (tmp_path / "deep").exists()


def test_force_replaces_a_checkpoint_tmp_left_by_a_killed_save(tmp_path, scene_file, fake_solvers, capsys):
    """``checkpoint.pkl.tmp`` (coupling.checkpoint.save's temporary file, left by a run killed while saving) is the
    previous run's own: --force replaces it instead of calling it the user's file and keeping it."""
    out = tmp_path / "out"
    assert main(["run", str(scene_file), "--out", str(out), "--quiet"]) == 0
    (out / "notes.txt").write_text("my notes")
    (out / "checkpoint.pkl.tmp").write_bytes(b"half a pickle")
    capsys.readouterr()
    assert main(["run", str(scene_file), "--out", str(out), "--force"]) == 0
    printed = capsys.readouterr().out
    assert f"note: {out}: kept notes.txt (not results of the previous run)" in printed
    assert not (out / "checkpoint.pkl.tmp").exists()
    assert (out / "notes.txt").read_text() == "my notes"


def test_validate_notes_a_gauge_inside_a_sponge(tmp_path, capsys):
    """A gauge in a sponge reads damped waves; it was accepted without a word (a user walkthrough, 2026-12-25)."""
    far = dict(duration_s=10.0, x_min_m=0.0, x_max_m=40.0, dx_m=0.05, bathymetry=[[0.0, 1.0], [40.0, 1.0]],
               wavemaker=dict(type="regular", x_m=15.0, period_s=2.0, height_m=0.05),
               sponges=dict(left=dict(width_m=4.0), right=dict(width_m=6.0)),
               gauges=[dict(name="free", x_m=20.0), dict(name="damped", x_m=37.0)])
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(dict(name="s", far_field=far)))
    assert main(["validate", str(p)]) == 0
    out = capsys.readouterr().out
    assert "far_field.gauges 'damped' (x = 37 m) lies inside a sponge layer (free region 4 … 34 m)" in out
    assert "'free'" not in out


def test_validate_notes_an_open_wall_behind_the_source(tmp_path, capsys):
    far = dict(duration_s=10.0, x_min_m=0.0, x_max_m=40.0, dx_m=0.05, bathymetry=[[0.0, 1.0], [40.0, 1.0]],
               wavemaker=dict(type="regular", x_m=15.0, period_s=2.0, height_m=0.05),
               sponges=dict(right=dict(width_m=6.0)), gauges=[dict(name="g", x_m=20.0)])
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(dict(name="s", far_field=far)))
    assert main(["validate", str(p)]) == 0
    out = capsys.readouterr().out
    assert "no sponge at the left wall (x = 0 m, in water)" in out and "right wall" not in out


@pytest.mark.parametrize("height_m, calibrated, noted", [(0.1, False, True), (0.06, False, False), (0.1, True, False)])
def test_validate_notes_a_regular_source_too_nonlinear_for_its_linear_source(tmp_path, capsys, height_m, calibrated,
                                                                              noted):
    """h = 0.5 m, T = 2 s: Ursell 13 (H = 0.1 m: the height beats 0.94-1.16 of its target along the flume,
    benchmarks/bous_source_nonlinearity.py) is noted, 7.9 (H = 0.06 m: 0.98-1.07) is not, nor is a calibrated
    source (cancel_free_harmonic)."""
    far = dict(duration_s=10.0, x_min_m=0.0, x_max_m=60.0, dx_m=0.05, bathymetry=[[0.0, 0.5], [60.0, 0.5]],
               wavemaker=dict(type="regular", x_m=15.0, period_s=2.0, height_m=height_m,
                              cancel_free_harmonic=calibrated),
               sponges=dict(left=dict(width_m=6.0), right=dict(width_m=6.0)), gauges=[dict(name="g", x_m=20.0)])
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(dict(name="s", far_field=far)))
    assert main(["validate", str(p)]) == 0
    out = capsys.readouterr().out
    assert ("note: far_field.wavemaker: the regular wave's Ursell number H L^2/h^3 at the source is 13.2" in out) == noted
    assert ("Ursell" in out) == noted
