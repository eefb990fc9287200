"""Checkpoint and resume (coupling/checkpoint.py, ``flume-nest run --resume``): a run stopped by Ctrl-C and
resumed writes the same probes.nc, bit for bit, and the same snapshots as one that never stopped; a checkpoint
of another scene or other code is refused in one line with nothing touched."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from coupling import checkpoint
from coupling.cli import main

CASES = Path(__file__).resolve().parents[2] / "cases"


def _dam_break(tmp_path: Path, **near) -> Path:
    sc = yaml.safe_load((CASES / "dam_break.yaml").read_text())
    sc["near_field"].update(duration_s=0.06, snapshot_interval_s=0.02, **near)
    p = tmp_path / "dam.yaml"
    p.write_text(yaml.safe_dump(sc))
    return p


def _interrupt_at(monkeypatch, cls, step: int) -> None:
    """Ctrl-C (a real SIGINT) in the middle of ``cls``'s step number ``step``."""
    real = cls.step

    def step_(self):
        if self.step_count == step:
            os.kill(os.getpid(), signal.SIGINT)
        return real(self)

    monkeypatch.setattr(cls, "step", step_)


def _same_run(a: Path, b: Path) -> None:
    with xr.open_dataset(a / "probes.nc") as x, xr.open_dataset(b / "probes.nc") as y:
        assert list(x.data_vars) == list(y.data_vars)
        np.testing.assert_array_equal(x.time.values, y.time.values)
        for v in x.data_vars:
            np.testing.assert_array_equal(x[v].values, y[v].values, err_msg=v)
        for k in ("run_steps", "max_fluid_speed_m_s", "run_ppe_iterations"):
            if k in x.attrs:
                assert x.attrs[k] == y.attrs[k], k
    snaps = sorted(p.name for p in (a / "snapshots").iterdir())
    assert snaps == sorted(p.name for p in (b / "snapshots").iterdir()) and len(snaps) >= 4
    with xr.open_dataset(a / "snapshots" / snaps[-1]) as x, xr.open_dataset(b / "snapshots" / snaps[-1]) as y:
        np.testing.assert_array_equal(x.x.values, y.x.values)
    assert (a / "vtk" / "particles.pvd").read_text() == (b / "vtk" / "particles.pvd").read_text()


def test_near_field_resumed_after_ctrl_c_is_the_same_run(tmp_path, monkeypatch, capsys):
    from mps.model import MPSModel

    scene = _dam_break(tmp_path)
    straight, stopped = tmp_path / "straight", tmp_path / "stopped"
    assert main(["run", str(scene), "--out", str(straight), "--quiet"]) == 0
    assert not (straight / checkpoint.CHECKPOINT_NAME).exists()
    with monkeypatch.context() as mp:
        _interrupt_at(mp, MPSModel, 30)
        assert main(["run", str(scene), "--out", str(stopped), "--quiet"]) == 130
    assert "--resume" in capsys.readouterr().err
    state = checkpoint.load(stopped, _scene_json(stopped))
    assert state["step"] == 31 and state["label"] == "near field"
    assert main(["run", str(scene), "--out", str(stopped), "--resume"]) == 0
    assert not (stopped / checkpoint.CHECKPOINT_NAME).exists()
    _same_run(straight, stopped)
    with xr.open_dataset(straight / "probes.nc") as ds:
        total = int(ds.attrs["run_steps"])
    assert f"near field: {total - 31} steps" in capsys.readouterr().out  # went on from step 31, not from 0


def _scene_json(out: Path) -> str:
    import pickle

    with open(out / checkpoint.CHECKPOINT_NAME, "rb") as f:
        return pickle.load(f)["scene_json"]


def test_nest_resumed_in_either_model_is_the_same_run(tmp_path, monkeypatch):
    """Stopped in the far field (its checkpoint in far_field/) or in the near field: the resumed nest writes
    what the uninterrupted one does."""
    from boussinesq.model import BoussinesqModel
    from mps.model import MPSModel

    sc = yaml.safe_load((CASES / "goda_vertical_wall.yaml").read_text())
    sc["near_field"].update(duration_s=0.12, snapshot_interval_s=0.03)
    sc["output"] = {"vtk": True}
    scene = tmp_path / "goda.yaml"
    scene.write_text(yaml.safe_dump(sc))
    straight = tmp_path / "straight"
    assert main(["run", str(scene), "--out", str(straight), "--quiet"]) == 0
    for cls, step in ((MPSModel, 40), (BoussinesqModel, 50)):
        out = tmp_path / cls.__name__
        with monkeypatch.context() as mp:
            _interrupt_at(mp, cls, step)
            assert main(["run", str(scene), "--out", str(out), "--quiet"]) == 130
        where = out if cls is MPSModel else out / "far_field"
        assert (where / checkpoint.CHECKPOINT_NAME).is_file()
        loaded, real_load = [], checkpoint.load
        with monkeypatch.context() as mp:
            mp.setattr(checkpoint, "load", lambda d, js: loaded.append(Path(d)) or real_load(d, js))
            assert main(["run", str(scene), "--out", str(out), "--resume", "--quiet"]) == 0
        assert loaded == [where]  # went on from that checkpoint
        _same_run(straight, out)
        for a, b in (("", ""), ("far_field", "far_field")):
            with xr.open_dataset(straight / a / "probes.nc") as x, xr.open_dataset(out / b / "probes.nc") as y:
                assert x.attrs["run_steps"] == y.attrs["run_steps"]
        with xr.open_dataset(straight / "far_field" / "probes.nc") as x, \
                xr.open_dataset(out / "far_field" / "probes.nc") as y:
            np.testing.assert_array_equal(x.eta.values, y.eta.values)
        assert not list(out.rglob(checkpoint.CHECKPOINT_NAME))


def test_periodic_checkpoint_and_resume_refusals(tmp_path, monkeypatch, capsys):
    """A checkpoint every step's worth of wall time; a resume with another scene, other code, --force, or
    nothing to resume is one line, exit 2, and leaves the checkpoint as it was."""
    scene = _dam_break(tmp_path)
    sc = yaml.safe_load(scene.read_text())
    sc["output"] = {"checkpoint_interval_min": 1e-9}
    scene.write_text(yaml.safe_dump(sc))
    out = tmp_path / "run"
    # as if the process had been killed near its end: the last periodic checkpoint, not removed
    from coupling import runner

    saved = []
    with monkeypatch.context() as mp:
        mp.setattr(checkpoint, "remove", saved.append)
        assert main(["run", str(scene), "--out", str(out), "--quiet"]) == 0
    assert saved == [out] and (out / checkpoint.CHECKPOINT_NAME).is_file()
    assert checkpoint.load(out, _scene_json(out))["step"] > 40  # written at the end of (nearly) every step
    assert runner.DEFAULT_CHECKPOINT_MIN == 10.0
    before = (out / checkpoint.CHECKPOINT_NAME).read_bytes()
    capsys.readouterr()

    other = tmp_path / "other.yaml"
    sc["near_field"]["fluid"] = {"kinematic_viscosity_m2_s": 2e-6}
    other.write_text(yaml.safe_dump(sc))
    assert main(["run", str(other), "--out", str(out), "--resume"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (f"{out / checkpoint.CHECKPOINT_NAME}: written for another scene (first difference at "
                   "'near_field.fluid.kinematic_viscosity_m2_s'); resume with the scene that wrote it or start "
                   "again with --force")
    assert main(["run", str(scene), "--out", str(out), "--resume", "--force"]) == 2
    assert "--resume and --force: use one" in capsys.readouterr().err
    assert main(["run", str(scene), "--out", str(tmp_path / "empty"), "--resume"]) == 2
    assert capsys.readouterr().err.strip().endswith("holds no flume-nest run to resume (scene.resolved.yaml missing)")
    assert not (tmp_path / "empty").exists()
    assert (out / checkpoint.CHECKPOINT_NAME).read_bytes() == before


def test_other_code_is_refused(tmp_path, monkeypatch):
    scene = _dam_break(tmp_path)
    out = tmp_path / "run"
    from mps.model import MPSModel

    with monkeypatch.context() as mp:
        _interrupt_at(mp, MPSModel, 5)
        assert main(["run", str(scene), "--out", str(out), "--quiet"]) == 130
    monkeypatch.setattr(checkpoint, "run_hash", lambda: "0" * 64)  # this process runs other code
    with pytest.raises(Exception, match="written by other solver code"):
        checkpoint.load(out, _scene_json(out))


def test_every_checkpoint_of_a_run_has_the_hash_of_the_code_it_started_with(tmp_path, monkeypatch):
    """The code hash is taken once per process, not at each save: files edited while a run goes on (the source
    hash changing between two saves) do not lend their hash to the old code's state."""
    import pickle
    import types

    model = types.SimpleNamespace(t=0.0, step_count=0)
    checkpoint.save(tmp_path, "{}", "near field", model, {})
    first = pickle.loads((tmp_path / checkpoint.CHECKPOINT_NAME).read_bytes())["source_hash"]
    assert first == checkpoint.source_hash()
    monkeypatch.setattr(checkpoint, "source_hash", lambda: "f" * 64)  # the code on disk is edited
    model.t, model.step_count = 0.5, 50
    checkpoint.save(tmp_path, "{}", "near field", model, {})
    state = pickle.loads((tmp_path / checkpoint.CHECKPOINT_NAME).read_bytes())
    assert state["step"] == 50 and state["source_hash"] == first
