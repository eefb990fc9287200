"""flume-nest sweep (coupling/sweep.py): value parsing, the member grid, one-line errors with nothing written, the
table, a diverging member, and the dask paths (threads with the fake solvers of tests/conftest.py; worker processes
with a 3-step real MPS tank)."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest
import yaml

from coupling.cli import main
from coupling.errors import SceneError
from coupling.sweep import parse_vary, run_sweep

SCENE = """\
name: fake_tank
near_field:
  duration_s: 0.05
  dt_s: 0.01
  particle_spacing_m: 0.01
  tank: {width_m: 0.584, height_m: 0.4}
  probes:
  - {kind: gauge, name: g1, x_m: 0.1}
"""
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def scene_file(tmp_path):
    p = tmp_path / "scene.yaml"
    p.write_text(SCENE)
    return p


def _table(out: Path) -> list[dict]:
    with open(out / "sweep.csv", newline="") as f:
        return list(csv.DictReader(f))


def test_parse_vary_reads_yaml_values():
    assert parse_vary("a.b=1,2.5") == ("a.b", [1, 2.5])
    assert parse_vary("a=null, standard, {c: 2}") == ("a", [None, "standard", {"c": 2}])
    for bad in ("a.b", "=1", "a=", "a=[1"):
        with pytest.raises(SceneError, match="--vary"):
            parse_vary(bad)


@pytest.mark.parametrize("vary, expected", [
    (["near_field.tank.widht_m=0.5"],
     "--vary near_field.tank.widht_m=0.5: near_field.tank: unknown key 'widht_m', did you mean 'width_m'?"),
    (["near_field.dt_s=0.01,-1"], "--vary near_field.dt_s=-1: near_field.dt_s: must be greater than 0"),
    (["far_field.depth_m=1"], "--vary far_field.depth_m=1: the scene has no 'far_field' part"),
    (["near_field.probes.3.x_m=0.2"], "'near_field.probes' is a list of 1; '3' is not one of its indices"),
    (["near_field.dt_s=0.01", "near_field.dt_s=0.02"], "--vary: a key is given twice"),
    ([], "sweep: give at least one --vary"),
])
def test_bad_input_one_line_exit_2_nothing_written(scene_file, tmp_path, fake_solvers, capsys, vary, expected):
    out = tmp_path / "out"
    argv = ["sweep", str(scene_file), "--out", str(out), "--workers", "0"]
    for v in vary:
        argv += ["--vary", v]
    assert main(argv) == 2
    o, err = capsys.readouterr()
    assert o == "" and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert expected in err
    assert not out.exists()


def test_refuses_a_non_empty_dir(scene_file, tmp_path, fake_solvers, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("x")
    assert main(["sweep", str(scene_file), "--out", str(out), "--vary", "near_field.dt_s=0.01"]) == 2
    assert "not an empty directory" in capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == ["keep.txt"]



def test_an_unusable_out_is_one_line(scene_file, tmp_path, fake_solvers, capsys):
    (tmp_path / "afile").write_text("x")
    out = tmp_path / "afile" / "sw"
    assert main(["sweep", str(scene_file), "--out", str(out), "--vary", "near_field.dt_s=0.01", "--workers", "0"]) == 2
    o, err = capsys.readouterr()
    assert o == "" and err.strip().splitlines() == [err.strip()] and "Traceback" not in err
    assert err.startswith(f"{out}: cannot use it as the sweep's directory: ")

def test_grid_runs_in_process_and_is_tabled(scene_file, tmp_path, fake_solvers, capsys):
    out = tmp_path / "out"
    code = main(["sweep", str(scene_file), "--out", str(out), "--workers", "0",
                 "--vary", "near_field.dt_s=0.01,0.005", "--vary", "near_field.duration_s=0.02,0.04"])
    assert code == 0
    rows = _table(out)
    assert [r["member"] for r in rows] == ["m000", "m001", "m002", "m003"]
    assert [(r["near_field.dt_s"], r["near_field.duration_s"]) for r in rows] == [
        ("0.01", "0.02"), ("0.01", "0.04"), ("0.005", "0.02"), ("0.005", "0.04")]
    assert all(r["status"] == "ok" and r["exit_code"] == "0" for r in rows)
    for k, r in enumerate(rows):
        member = yaml.safe_load((out / "scenes" / f"m{k:03d}.yaml").read_text())
        assert member["near_field"]["dt_s"] == float(r["near_field.dt_s"])
        assert (out / f"m{k:03d}" / "probes.nc").is_file()
        assert (out / f"m{k:03d}" / "scene.resolved.yaml").is_file()
    # a member's scene runs again on its own
    assert main(["run", str(out / "scenes" / "m003.yaml"), "--out", str(tmp_path / "again"), "--quiet"]) == 0
    assert "m003 near_field.dt_s=0.005 near_field.duration_s=0.04: ok" in capsys.readouterr().out


def test_diverging_member_is_recorded_and_the_rest_runs(scene_file, tmp_path, fake_solvers):
    out = tmp_path / "out"
    code = run_sweep(str(scene_file), out, ["near_field.diverge_at_step=null,2,null"], workers=0, quiet=True)
    assert code == 3
    rows = _table(out)
    assert [r["status"] for r in rows] == ["ok", "diverged", "ok"]
    assert rows[1]["exit_code"] == "3" and "pressure is NaN" in rows[1]["message"]
    assert (out / "m001" / "scene.resolved.yaml").is_file()  # the diverged run keeps what it wrote


def test_dask_path_with_threads(scene_file, tmp_path, fake_solvers):
    out = tmp_path / "out"
    code = run_sweep(str(scene_file), out, ["near_field.dt_s=0.01,0.02"], workers=1, quiet=True, processes=False)
    assert code == 0
    assert [r["status"] for r in _table(out)] == ["ok", "ok"]
    assert (out / "m001" / "probes.nc").is_file()


def test_dask_worker_processes_run_real_members(tmp_path):
    """Two worker processes, two 3-step members of the real hydrostatic tank."""
    out = tmp_path / "out"
    code = run_sweep(str(ROOT / "cases" / "hydrostatic_tank.yaml"), out,
                     ["near_field.duration_s=0.003", "near_field.numerics.dt_max_s=0.001,0.0009"], workers=2,
                     quiet=True)
    rows = _table(out)
    assert code == 0, rows
    assert [r["status"] for r in rows] == ["ok", "ok"]
    for k in range(2):
        assert (out / f"m{k:03d}" / "probes.nc").is_file()


def test_resume_goes_on_with_an_interrupted_sweep(scene_file, tmp_path, fake_solvers, capsys):
    """--resume: the members that ended ok stay as they are, a member stopped without a checkpoint runs again over
    what it left, one that never started runs; another --vary is refused in one line."""
    import os

    from coupling.sweep import _how_to_run

    out = tmp_path / "out"
    vary = ["near_field.dt_s=0.01,0.005,0.0025"]
    assert run_sweep(str(scene_file), out, vary, workers=0, quiet=True) == 0
    rows = _table(out)
    # as an interrupted sweep leaves it: m001 stopped part-way (no probes.nc yet), m002 never started
    (out / "m001" / "probes.nc").unlink()
    for p in sorted((out / "m002").rglob("*"), reverse=True):
        p.rmdir() if p.is_dir() else p.unlink()
    (out / "m002").rmdir()
    rows[1].update(status="interrupted", exit_code="130")
    rows[2].update(status="pending", exit_code="", wall_s="")
    with open(out / "sweep.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    kept = (out / "m000" / "probes.nc").stat().st_mtime_ns
    assert [_how_to_run(out / f"m{k:03d}", {"status": r["status"]}) for k, r in enumerate(rows)] == [None, "force", ""]
    (out / "m001" / "checkpoint.pkl").write_bytes(b"")
    assert _how_to_run(out / "m001", {"status": "interrupted"}) == "resume"
    (out / "m001" / "checkpoint.pkl").unlink()

    capsys.readouterr()
    assert main(["sweep", str(scene_file), "--out", str(out), "--workers", "0", "--vary",
                 "near_field.dt_s=0.01,0.005", "--resume"]) == 2
    assert capsys.readouterr().err.strip() == f"{out}/sweep.csv: 3 members, this sweep has 2"
    assert main(["sweep", str(scene_file), "--out", str(out), "--workers", "0", "--vary",
                 "near_field.dt_s=0.01,0.005,0.002", "--resume"]) == 2
    assert "m002.yaml: not the member this sweep makes" in capsys.readouterr().err

    assert main(["sweep", str(scene_file), "--out", str(out), "--workers", "0", "--vary", vary[0], "--resume"]) == 0
    printed = capsys.readouterr().out
    assert "m000" not in printed and "m001" in printed and "m002" in printed
    assert [r["status"] for r in _table(out)] == ["ok", "ok", "ok"]
    assert (out / "m001" / "probes.nc").is_file() and (out / "m002" / "probes.nc").is_file()
    assert (out / "m000" / "probes.nc").stat().st_mtime_ns == kept
    assert not os.path.exists(out / "m001" / ".flume-nest-previous")


def test_a_member_the_solver_refuses_is_bad_input_before_anything_is_written(scene_file, tmp_path, fake_solvers,
                                                                             monkeypatch, capsys):
    """Members are checked as run checks a scene before it writes (the solver's from_options too), not only by
    the schema: exit 2, one line naming the member, no sweep directory."""
    def refuse(opts):
        raise ValueError("the fluid column does not fit in the tank")

    monkeypatch.setattr(fake_solvers, "from_options", staticmethod(refuse))
    out = tmp_path / "out"
    assert main(["sweep", str(scene_file), "--out", str(out), "--vary", "near_field.dt_s=0.01", "--workers", "0"]) == 2
    o, err = capsys.readouterr()
    assert o == "" and err.strip().splitlines() == [err.strip()]
    assert err.strip() == "--vary near_field.dt_s=0.01: near_field: the fluid column does not fit in the tank"
    assert not out.exists()



def test_a_file_key_given_by_vary_is_relative_to_the_scene_folder(scene_file, tmp_path, fake_solvers, monkeypatch):
    """``--vary near_field.bathymetry_file=bed.csv`` names the file beside the scene, as the key in the scene file
    would, whatever the working directory; the member scene holds its absolute path."""
    (tmp_path / "bed.csv").write_text("0,0\n1,0\n")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    out = tmp_path / "out"
    assert run_sweep(str(scene_file), out, ["near_field.bathymetry_file=bed.csv"], workers=0, quiet=True) == 0
    member = yaml.safe_load((out / "scenes" / "m000.yaml").read_text())
    assert member["near_field"]["bathymetry_file"] == str(tmp_path / "bed.csv")


def test_ctrl_c_in_an_in_process_sweep_stops_it_with_130(scene_file, tmp_path, fake_solvers, monkeypatch):
    """--workers 0: a Ctrl-C (a real SIGINT) in the first member stops that member (exit 130, recorded) and the
    sweep: the other members are not started."""
    import os
    import signal

    real = fake_solvers.step

    def step(self):
        if self.step_count == 2:
            os.kill(os.getpid(), signal.SIGINT)
        return real(self)

    monkeypatch.setattr(fake_solvers, "step", step)
    out = tmp_path / "out"
    assert run_sweep(str(scene_file), out, ["near_field.dt_s=0.01,0.005,0.0025"], workers=0, quiet=True) == 130
    rows = _table(out)
    assert [(r["status"], r["exit_code"]) for r in rows] == [("interrupted", "130"), ("pending", ""), ("pending", "")]
    assert (out / "m000" / "scene.resolved.yaml").is_file()
    assert not (out / "m001").exists() and not (out / "m002").exists()


def test_a_member_whose_worker_dies_is_failed_not_retried(scene_file, tmp_path, fake_solvers, monkeypatch):
    """A dask worker process that dies while running a member (kill -9, the OOM killer): the member is recorded
    ``failed`` (KilledWorker), not run again by dask into its own partial directory (which ``run`` refuses: it
    would be recorded as ``bad input``).  Worker processes; the stand-in member dies at its first attempt and
    answers as run does to a non-empty DIR at any later one."""
    import coupling.sweep

    def member(scene_file, out_dir, how=""):
        import os
        from pathlib import Path

        d = Path(out_dir)
        if d.exists():
            return 2, 0.0, f"{d}: output directory is not empty (use --force to replace its previous results)"
        d.mkdir(parents=True)
        os._exit(1)

    monkeypatch.setattr(coupling.sweep, "run_member", member)
    out = tmp_path / "out"
    assert run_sweep(str(scene_file), out, ["near_field.dt_s=0.01"], workers=1, quiet=True) == 3
    (row,) = _table(out)
    assert row["status"] == "failed" and row["exit_code"] == "-1", row
    assert row["message"].startswith("KilledWorker: the worker process running this member died")
    assert float(row["wall_s"]) >= 0.0  # the time since submission, not nan


def test_a_vary_value_read_as_a_date_is_one_line(scene_file, tmp_path, fake_solvers, capsys):
    out = tmp_path / "out"
    assert main(["sweep", str(scene_file), "--out", str(out), "--vary", "description=2026-12-25",
                 "--workers", "0"]) == 2
    o, err = capsys.readouterr()
    assert o == "" and err.strip().splitlines() == [err.strip()] and "Traceback" not in err
    assert err.startswith("--vary description=2026-12-25: description: ")
    assert not out.exists()


def test_vary_values_are_read_as_scene_files_are_yaml_1_2_booleans(scene_file, tmp_path, fake_solvers, capsys):
    """yes/no/on/off are strings in a scene file (YAML 1.2) and so in --vary; true is a boolean, which a number key
    refuses in one line (coupling.scene._boolean_for_number)."""
    assert parse_vary("name=no,on,yes,off,true") == ("name", ["no", "on", "yes", "off", True])
    out = tmp_path / "out"
    assert run_sweep(str(scene_file), out, ["name=no,off"], workers=0, quiet=True) == 0
    assert [yaml.safe_load((out / "scenes" / f"m{k:03d}.yaml").read_text())["name"] for k in (0, 1)] == ["no", "off"]
    for value, problem in (("yes", "near_field.dt_s: must be a valid number, unable to parse string as a number (got 'yes')"),
                           ("true", "near_field.dt_s: must be a number, not true")):
        capsys.readouterr()
        assert main(["sweep", str(scene_file), "--out", str(tmp_path / value), "--vary", f"near_field.dt_s={value}",
                     "--workers", "0"]) == 2
        err = capsys.readouterr().err
        assert err.strip().splitlines() == [err.strip()] and problem in err, err
        assert not (tmp_path / value).exists()
