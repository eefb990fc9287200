"""The pooled report of a sweep (coupling.report.make_sweep_report / pool) on synthetic member runs."""

from __future__ import annotations

import csv

import numpy as np
import pytest
import xarray as xr

from coupling.cli import main
from coupling.formulas import eurotop2018_vertical, goda_wall_pressure
from coupling.report import analyse_run, make_sweep_report, pool, pool_wall_forces, wall_force_stats
from test_coupling_report import SWL, _write_run


def _member(root, name, per_wave, toe_scale=1.0, crest=None):
    d = root / name
    d.mkdir(parents=True)
    _write_run(d, per_wave)
    if toe_scale != 1.0:  # another sea state at the toe: the far-field record scaled
        f = d / "far_field" / "probes.nc"
        with xr.open_dataset(f) as ds:
            ds = ds.load()
        ds["eta"] = ds["eta"] * toe_scale
        ds.to_netcdf(f)
    if crest is not None:  # another structure: the counter's crest moved
        f = d / "probes.nc"
        with xr.open_dataset(f) as ds:
            ds = ds.load()
        ds["crest"].attrs["crest_z_m"] = crest
        ds.to_netcdf(f)
    return d


def _sweep_table(root, statuses):
    with open(root / "sweep.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["member", "far_field.wavemaker.seed", "status", "exit_code", "wall_s", "message"])
        for k, st in enumerate(statuses):
            w.writerow([f"m{k:03d}", k + 1, st, 0 if st == "ok" else 2, 1.0, "" if st == "ok" else "stroke too long"])


def test_pool_is_one_long_record(tmp_path):
    a = _member(tmp_path, "m000", np.where(np.arange(37) % 3 == 0, 2e-4, 0.0))
    b = _member(tmp_path, "m001", np.where(np.arange(37) % 2 == 0, 5e-4, 0.0), toe_scale=1.5)
    A, B = analyse_run(a), analyse_run(b)
    (p,) = pool([A, B])
    ra, rb = A.rows[0]["rate"], B.rows[0]["rate"]
    windows = (ra.t_to_s - ra.t_from_s) + (rb.t_to_s - rb.t_from_s)
    assert p["q"] == pytest.approx((ra.volume_m3_m + rb.volume_m3_m) / windows, rel=1e-12)
    assert min(ra.q_m3_s_m, rb.q_m3_s_m) < p["q"] < max(ra.q_m3_s_m, rb.q_m3_s_m)
    assert p["n_waves"] == ra.n_waves + rb.n_waves and p["n_overtopping"] == ra.n_overtopping + rb.n_overtopping
    assert p["q_low"] < p["q"] < p["q_high"]
    # energy pooling over equal windows: Hm0^2 averaged, T_m-1,0 weighted by the members' energy
    assert B.Hm0 == pytest.approx(1.5 * A.Hm0, rel=1e-9)
    assert p["Hm0"] == pytest.approx(np.sqrt((A.Hm0**2 + B.Hm0**2) / 2), rel=1e-12)
    assert p["Tm10"] == pytest.approx((A.Hm0**2 * A.Tm10 + B.Hm0**2 * B.Tm10) / (A.Hm0**2 + B.Hm0**2), rel=1e-12)
    eo = eurotop2018_vertical(p["H_used"], p["T_used"], p["h_toe"], p["Rc"])
    assert p["eurotop"].q_m3_s_m == pytest.approx(eo.q_m3_s_m, rel=1e-12)
    assert p["member_eurotop_mean"] == pytest.approx(
        (A.rows[0]["eurotop"].q_m3_s_m + B.rows[0]["eurotop"].q_m3_s_m) / 2, rel=1e-12)


def test_pool_of_one_member_is_its_report(tmp_path):
    a = _member(tmp_path, "m000", np.where(np.arange(37) % 4 == 1, 3e-4, 0.0))
    A = analyse_run(a)
    (p,) = pool([A])
    r = A.rows[0]
    assert p["q"] == pytest.approx(r["rate"].q_m3_s_m, rel=1e-12)
    assert p["Hm0"] == pytest.approx(A.Hm0, rel=1e-12) and p["Tm10"] == pytest.approx(A.Tm10, rel=1e-12)
    assert p["eurotop"].q_m3_s_m == pytest.approx(r["eurotop"].q_m3_s_m, rel=1e-12)


def _steady(d, q):
    """Overwrite the member's counter with a steady rate: V = q t."""
    f = d / "probes.nc"
    with xr.open_dataset(f) as ds:
        ds = ds.load()
    ds["crest"].values[:] = q * ds["time"].values
    ds.to_netcdf(f)


def test_pool_of_steady_overtopping_has_no_spread(tmp_path):
    a = _member(tmp_path, "m000", np.zeros(37))
    b = _member(tmp_path, "m001", np.zeros(37), toe_scale=1.2)
    _steady(a, 1e-4)
    _steady(b, 1e-4)
    (p,) = pool([analyse_run(a), analyse_run(b)])
    assert p["q"] == pytest.approx(1e-4, rel=1e-9)
    assert p["q_low"] == pytest.approx(p["q"], rel=1e-6) and p["q_high"] == pytest.approx(p["q"], rel=1e-6)


def test_members_of_different_structure_are_not_pooled(tmp_path):
    a = _member(tmp_path, "m000", np.full(37, 1e-4))
    b = _member(tmp_path, "m001", np.full(37, 1e-4), crest=0.2)
    with pytest.raises(ValueError, match="counter crest: freeboard .* differs"):
        pool([analyse_run(a), analyse_run(b)])


def test_sweep_report_and_cli(tmp_path, capsys):
    _member(tmp_path, "m000", np.where(np.arange(37) % 3 == 0, 2e-4, 0.0))
    _member(tmp_path, "m001", np.where(np.arange(37) % 2 == 0, 1e-4, 0.0), toe_scale=0.8)
    _sweep_table(tmp_path, ["ok", "ok", "bad input"])  # m002 never ran
    assert main(["report", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    for f in ("m000/report/summary.md", "m001/report/summary.md", "report/summary.md", "report/summary.csv",
              "report/overtopping.png"):
        assert str(tmp_path / f) in out and (tmp_path / f).stat().st_size > 0
    md = (tmp_path / "report" / "summary.md").read_text()
    assert "2 members pooled" in md and "m002: bad input (stroke too long)" in md
    # the members' events pooled: m000 overtops every third wave with 2e-4, m001 every second with 1e-4
    n0, n1 = len(range(0, 37, 3)), len(range(0, 37, 2))
    ev = [ln for ln in md.splitlines() if ln.startswith("- crest: ") and "V_max" in ln]
    assert len(ev) == 1 and "V_max = 0.0002 m³/m (0.2 l/m, m000)" in ev[0]
    assert int(ev[0].split(": ")[1].split(" events")[0]) <= n0 + n1
    rows = list(csv.DictReader(open(tmp_path / "report" / "summary.csv")))
    assert [r["member"] for r in rows] == ["pooled", "m000", "m001"]
    assert int(rows[0]["waves"]) == int(rows[1]["waves"]) + int(rows[2]["waves"])
    files = make_sweep_report(tmp_path, freeboard_m=0.03)
    rows = list(csv.DictReader(open(tmp_path / "report" / "summary.csv")))
    assert float(rows[0]["freeboard_Rc_m"]) == 0.03
    # accuracy against cost, one row per member: the varied value, q and its EurOtop ratio (no cost attributes
    # in these synthetic files: empty cells)
    assert tmp_path / "report" / "accuracy_cost.csv" in files
    ac = list(csv.DictReader(open(tmp_path / "report" / "accuracy_cost.csv")))
    assert [r["member"] for r in ac] == ["m000", "m001"] and [r["far_field.wavemaker.seed"] for r in ac] == ["1", "2"]
    q0 = float(ac[0]["crest_q_m3_s_m"])
    assert q0 == pytest.approx(float(rows[1]["q_sim_m3_s_m"]), rel=1e-6)
    assert float(ac[0]["crest_ratio_eurotop"]) == pytest.approx(q0 / float(rows[1]["q_eurotop_m3_s_m"]), rel=1e-6)
    assert ac[0]["near_steps"] == ""
    assert "Accuracy against cost, per member" in (tmp_path / "report" / "summary.md").read_text()


def test_sweep_of_different_structures_is_refused_before_writing(tmp_path, capsys):
    _member(tmp_path, "m000", np.full(37, 1e-4))
    _member(tmp_path, "m001", np.full(37, 1e-4), crest=0.2)
    _sweep_table(tmp_path, ["ok", "ok"])
    assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "freeboard" in err and "pool members of the same structure" in err
    assert not any((tmp_path / m / "report").exists() for m in ("m000", "m001")) and not (tmp_path / "report").exists()


def test_sweep_report_without_a_finished_member(tmp_path, capsys):
    _sweep_table(tmp_path, ["bad input", "diverged"])
    assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "sweep.csv: no member ended ok" in err
    assert not (tmp_path / "report").exists()


def _add_force(d, scale):
    f = d / "probes.nc"
    with xr.open_dataset(f) as ds:
        ds = ds.load()
    t = ds["time"].values
    ds["F_wall"] = ("time", scale * (1000.0 + 400.0 * np.cos(2 * np.pi * t / 1.6)),
                    dict(units="N m-1", z_min_m=0.0, z_max_m=0.175))
    ds["M_wall"] = ("time", scale * (50.0 + 20.0 * np.cos(2 * np.pi * t / 1.6)),
                    dict(units="N m m-1", z_min_m=0.0, z_max_m=0.175, about_z_m=0.0))
    ds.to_netcdf(f, mode="w")


def test_wall_forces_pooled(tmp_path):
    a = _member(tmp_path, "m000", np.full(37, 1e-4))
    b = _member(tmp_path, "m001", np.full(37, 1e-4))
    _add_force(a, 1.0)
    _add_force(b, 2.0)
    A, B = analyse_run(a), analyse_run(b)
    f, fm = pool_wall_forces([A, B])
    assert not f["moment"] and fm["moment"] and fm["probe"] == "M_wall"
    assert fm["static_theory"] == pytest.approx(1000.0 * 9.81 * SWL ** 3 / 6.0, rel=1e-12)  # about the bed z = 0
    sa = wall_force_stats(A.t_nf, A.probes["F_wall"].values, A.t_skip, A.wave_T)
    sb = wall_force_stats(B.t_nf, B.probes["F_wall"].values, B.t_skip, B.wave_T)
    assert f["mean"] == pytest.approx((sa["mean"] * sa["samples"] + sb["mean"] * sb["samples"])
                                      / (sa["samples"] + sb["samples"]), rel=1e-12)
    assert f["max"] == pytest.approx(sb["max"]) and f["max_member"] == "m001"
    assert f["waves"] == sa["waves"] + sb["waves"]
    assert f["mean_wave_peak"] == pytest.approx(np.concatenate([sa["peaks"], sb["peaks"]]).mean(), rel=1e-12)
    # Goda's design force: none without the pooled H and T, at them with them (both members: the same span)
    assert f["goda_force"] is None and f["static"] == pytest.approx(A.forces["F_wall"]["static"], rel=1e-12)
    (pr,) = pool([A, B])
    fg, fgm = pool_wall_forces([A, B], pr["H_used"], pr["T_used"])
    gp = goda_wall_pressure(pr["H_used"], pr["T_used"], A.h_toe, pr["slope"], 1000.0)
    assert fg["goda_force"] == pytest.approx(gp.force(0.0 - SWL, 0.175 - SWL), rel=1e-12)
    _sweep_table(tmp_path, ["ok", "ok"])
    files = make_sweep_report(tmp_path)
    assert tmp_path / "report" / "forces.csv" in files
    md = (tmp_path / "report" / "summary.md").read_text()
    assert "Wall forces per unit width, members pooled" in md and "| F_wall |" in md and "m001" in md
    assert "Wall moments per unit width" in md and "| M_wall |" in md
    assert fgm["goda_force"] == pytest.approx(gp.moment(0.0 - SWL, 0.175 - SWL, 0.0 - SWL), rel=1e-12)


def test_pooled_waves_are_weighted_by_the_members_windows(tmp_path):
    """Hm0 and T_m-1,0 are each member's over its q window [t_skip, t_end]: the energy pooling weighs them by that
    window's length (it took t_end, so a member whose window starts later weighed as much as a full one)."""
    import dataclasses

    a = _member(tmp_path, "m000", np.where(np.arange(37) % 3 == 0, 2e-4, 0.0))
    b = _member(tmp_path, "m001", np.where(np.arange(37) % 2 == 0, 5e-4, 0.0), toe_scale=1.5)
    A, B = analyse_run(a), analyse_run(b)
    B = dataclasses.replace(B, t_skip=B.t_skip + 0.5 * (B.t_end - B.t_skip))
    (p,) = pool([A, B])
    wa, wb = A.t_end - A.t_skip, B.t_end - B.t_skip
    assert p["Hm0"] == pytest.approx(np.sqrt((wa * A.Hm0**2 + wb * B.Hm0**2) / (wa + wb)), rel=1e-12)
    assert p["Tm10"] == pytest.approx((wa * A.Hm0**2 * A.Tm10 + wb * B.Hm0**2 * B.Tm10)
                                      / (wa * A.Hm0**2 + wb * B.Hm0**2), rel=1e-12)
