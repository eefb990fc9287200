"""The report of a far-field-only run (coupling.report_far_field) on a synthetic probes.nc: gauges on a
``gauge`` dimension, as the far field writes them."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest
import xarray as xr

from coupling.cli import main


def _write_run(d, H=0.04, T=2.0, setup=0.003):
    t = np.arange(0.0, 200.0 + 1e-9, 0.05)
    w = 2 * math.pi / T
    eta = np.stack([0.5 * H * np.sin(w * t),                                              # linear, flat part
                    0.5 * H * np.cos(w * t) + 0.1 * H * np.cos(2 * w * t) + setup])      # peaked crests, set-up
    scene = {"name": "synthetic_far", "far_field": {"duration_s": 200.0, "wavemaker": {"type": "regular", "ramp_s": 10.0}}}
    ds = xr.Dataset({"x": ("gauge", [5.0, 15.0], {"units": "m", "long_name": "x"}),
                     "h": ("gauge", [0.5, 0.2], {"units": "m", "long_name": "depth"}),
                     "eta": (("gauge", "time"), eta, {"units": "m", "long_name": "elevation"})},
                    coords={"gauge": ["g1", "g2"], "time": ("time", t, {"units": "s", "long_name": "time"})},
                    attrs={"scene": json.dumps(scene), "run_steps": 4000, "run_wall_s": 2.0, "run_sim_s": 200.0})
    ds.to_netcdf(d / "probes.nc")


def test_far_field_report_table_and_plots(tmp_path, capsys):
    _write_run(tmp_path)
    assert main(["report", str(tmp_path)]) == 0
    rep = tmp_path / "report"
    for f in ("far_field_gauges.csv", "summary.md", "gauges.png", "profile.png"):
        assert (rep / f).is_file()
    rows = list(csv.DictReader(open(rep / "far_field_gauges.csv")))
    g1, g2 = rows
    assert float(g1["Hm0_m"]) == pytest.approx(math.sqrt(2) * 0.04, rel=0.01)  # Hm0 = sqrt(2) H for a sine
    assert float(g1["Tp_s"]) == pytest.approx(2.0, rel=0.01)
    assert abs(float(g1["mean_level_m"])) < 1e-4 and abs(float(g1["skewness"])) < 0.01
    assert float(g2["mean_level_m"]) == pytest.approx(0.003, abs=1e-4)
    assert float(g2["skewness"]) > 0.3 and float(g2["Hm0_over_h"]) == pytest.approx(float(g2["Hm0_m"]) / 0.2)
    md = (rep / "summary.md").read_text()
    assert "over t = 20 … 200 s" in md  # default skip: max(ramp 10 s, 10 % of 200 s)
    assert "| far field | 4000 | 200 |" in md


def test_far_field_report_refuses_overtopping_options(tmp_path, capsys):
    _write_run(tmp_path)
    assert main(["report", str(tmp_path), "--freeboard", "1.0"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.endswith("a far-field-only run has no overtopping; --freeboard does not apply") and "\n" not in err
    assert not (tmp_path / "report").exists()


def test_far_field_report_skip_beyond_the_record(tmp_path, capsys):
    _write_run(tmp_path)
    assert main(["report", str(tmp_path), "--skip", "500"]) == 2
    assert "fewer than 16 gauge samples after --skip 500 s" in capsys.readouterr().err
    assert not (tmp_path / "report").exists()


def test_far_field_sweep_report_side_by_side(tmp_path, capsys):
    for k, H in enumerate((0.04, 0.02)):
        (tmp_path / f"m{k:03d}").mkdir()
        _write_run(tmp_path / f"m{k:03d}", H=H)
    (tmp_path / "m002").mkdir()
    (tmp_path / "sweep.csv").write_text("member,far_field.dx_m,status,exit_code,wall_s,message\n"
                                        "m000,0.02,ok,0,2.0,\nm001,0.04,ok,0,1.0,\nm002,0.08,diverged,3,0.5,NaN\n")
    assert main(["report", str(tmp_path)]) == 0
    rows = list(csv.DictReader(open(tmp_path / "report" / "far_field_members.csv")))
    assert [(r["member"], r["far_field.dx_m"], r["gauge"]) for r in rows] == \
        [("m000", "0.02", "g1"), ("m000", "0.02", "g2"), ("m001", "0.04", "g1"), ("m001", "0.04", "g2")]
    assert float(rows[2]["Hm0_m"]) == pytest.approx(math.sqrt(2) * 0.02, rel=0.01)
    md = (tmp_path / "report" / "summary.md").read_text()
    assert "m000 (far_field.dx_m = 0.02)" in md and "Not included (did not end ok): m002: diverged (NaN)" in md
    assert (tmp_path / "m001" / "report" / "summary.md").is_file()
    assert main(["report", str(tmp_path), "--slope", "0.1"]) == 2
    assert capsys.readouterr().err.strip().endswith("a far-field-only run has no overtopping; --slope does not apply")
