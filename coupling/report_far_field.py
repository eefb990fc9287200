"""``flume-nest report DIR`` for a far-field-only run (a scene without a near field: its ``DIR/probes.nc`` holds
the far field's gauges on dims ``gauge`` x ``time``).

Per gauge over the window t >= t_skip (default: the larger of the wavemaker's ramp and 10 % of the record): the
spectral Hm0, T_m-1,0 and Tp (``coupling.formulas.spectral_parameters``, all frequencies above zero), the mean
level (set-down / set-up), Hm0/h and the wave shape, skewness and asymmetry (``boussinesq.validation.wave_shape``).
Written into ``DIR/report/``: ``far_field_gauges.csv``, ``summary.md`` (the same table and the run's cost),
``gauges.png`` (the last ten peak periods of every gauge) and ``profile.png`` (Hm0, mean level and the bed along
the transect).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import xarray as xr

from coupling.formulas import spectral_parameters

#: make_report's overtopping arguments and the CLI options that set them (refused for a far-field-only run)
OVERTOPPING_OPTIONS = {"toe": "--toe", "freeboard_m": "--freeboard", "toe_depth_m": "--toe-depth",
                       "seabed_slope": "--slope", "wave_height_m": "--wave-height", "period_s": "--period",
                       "regular": "--regular/--irregular", "hm0_m": "hm0_m", "tm10_s": "tm10_s"}

COLUMNS = ["gauge", "x_m", "h_m", "Hm0_m", "Tm10_s", "Tp_s", "mean_level_m", "Hm0_over_h", "skewness", "asymmetry"]


def refuse_overtopping_options(where, **kw) -> None:
    """One-line ValueError if any overtopping argument of make_report is set for a far-field-only run."""
    given = [OVERTOPPING_OPTIONS.get(k, k) for k, v in kw.items() if v is not None and k != "skip_s"]
    if given:
        raise ValueError(f"{where}: a far-field-only run has no overtopping; {given[0]} does not apply")


def is_far_field_run(probes: xr.Dataset) -> bool:
    """A far-field run's probes file: gauges on a ``gauge`` dimension with elevation ``eta``."""
    return "gauge" in probes.dims and "eta" in probes.data_vars


def gauge_table(probes: xr.Dataset, t_skip: float) -> list[list]:
    """One row per gauge (COLUMNS) over t >= t_skip."""
    from boussinesq.validation import wave_shape

    t = probes["time"].values.astype(float)
    sel = t >= t_skip - 1e-9
    if sel.sum() < 16:
        raise ValueError(f"report: fewer than 16 gauge samples after --skip {t_skip:g} s (record ends at {t[-1]:g} s)")
    dt = float(np.median(np.diff(t[sel])))
    rows = []
    for k, name in enumerate(probes["gauge"].values):
        e = probes["eta"].values[k, sel].astype(float)
        x, h = float(probes["x"].values[k]), float(probes["h"].values[k])
        sp = spectral_parameters(e, dt)
        sk, asym = wave_shape(e) if np.std(e) > 0 else (math.nan, math.nan)
        rows.append([str(name), x, h, sp.Hm0_m, sp.Tm10_s, sp.Tp_s, float(np.mean(e)),
                     sp.Hm0_m / h if h > 0 else math.nan, sk, asym])
    return rows


def default_skip(probes: xr.Dataset) -> float:
    """The window's start: the larger of the far-field wavemaker's ramp and 10 % of the record."""
    from coupling import report as R

    ramp = float((((R._scene(probes).get("far_field") or {}).get("wavemaker") or {}).get("ramp_s")) or 0.0)
    return max(ramp, 0.1 * float(probes["time"].values[-1]))


def write_far_field_report(out_dir: str | Path, probes: xr.Dataset, skip_s: float | None = None) -> list[Path]:
    """The report of one far-field-only run (module docstring); returns the files written."""
    return _write_report(out_dir, probes, skip_s)[0]


def _write_report(out_dir: str | Path, probes: xr.Dataset, skip_s: float | None) -> tuple[list[Path], list[list]]:
    """(files written, the gauge table) of one run's report."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from coupling import report as R

    out_dir = Path(out_dir)
    scene = R._scene(probes)
    t = probes["time"].values.astype(float)
    t_skip = skip_s if skip_s is not None else default_skip(probes)
    rows = gauge_table(probes, t_skip)
    rep = out_dir / "report"
    rep.mkdir(exist_ok=True)
    written: list[Path] = []
    R._write_csv(rep / "far_field_gauges.csv", COLUMNS, rows, written)

    # gauges: the last ten peak periods of each
    Tp = np.nanmedian([r[5] for r in rows])
    span = 10 * Tp if math.isfinite(Tp) else t[-1] - t_skip
    sel = t >= max(t_skip, t[-1] - span)
    n = len(rows)
    fig, axes = plt.subplots(n, 1, figsize=(9, max(2.0, 1.1 * n)), sharex=True, squeeze=False)
    for k, ax in enumerate(axes[:, 0]):
        ax.plot(t[sel], probes["eta"].values[k, sel], lw=0.8)
        ax.set_ylabel(f"{rows[k][0]}\n[m]", fontsize=7)
        ax.tick_params(labelsize=7)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(f"{scene.get('name', out_dir.name)}: far-field gauges", fontsize=9)
    R._save_figure(fig, rep / "gauges.png", written)

    # along the transect: Hm0, mean level, bed
    x = np.array([r[1] for r in rows])
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    a1.plot(x, [r[3] for r in rows], "o-", label="Hm0")
    a1.set_ylabel("Hm0 [m]")
    a1b = a1.twinx()
    a1b.plot(x, [1000 * r[6] for r in rows], "s--", color="tab:orange", label="mean level")
    a1b.set_ylabel("mean level [mm]")
    a1.set_title(f"over t = {t_skip:g} … {t[-1]:g} s", fontsize=9)
    farfield = R._open(out_dir / "farfield.nc")
    if farfield is not None and "h" in farfield:
        a2.plot(farfield["x"].values, -farfield["h"].values, "k-", lw=1)
    a2.plot(x, -np.array([r[2] for r in rows]), "kv", ms=4)
    a2.axhline(0.0, color="tab:blue", lw=0.6)
    a2.set_ylabel("bed [m]")
    a2.set_xlabel("x [m]")
    R._save_figure(fig, rep / "profile.png", written)

    lines = [f"# {scene.get('name', out_dir.name)}: far field", "",
             f"Gauges over t = {t_skip:g} … {t[-1]:g} s (Hm0 = 4 sqrt(m0) of the periodogram, all frequencies above "
             "zero; skewness and asymmetry as Kennedy et al. 2000):", "",
             "| gauge | x [m] | h [m] | Hm0 [m] | T_m-1,0 [s] | Tp [s] | mean level [mm] | Hm0/h | skewness | asymmetry |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r[0]} | {r[1]:.4g} | {r[2]:.4g} | {R._fmt(r[3])} | {R._fmt(r[4])} | {R._fmt(r[5])} | "
                     f"{R._fmt(1000 * r[6], '.3g')} | {R._fmt(r[7], '.3g')} | {R._fmt(r[8], '+.2f')} | "
                     f"{R._fmt(r[9], '+.2f')} |")
    lines += R._cost_lines([c for c in (R.run_cost("far field", probes),) if c is not None])
    (rep / "summary.md").write_text("\n".join(lines) + "\n")
    written.append(rep / "summary.md")
    return written, rows


def write_far_field_sweep_report(sweep_dir: str | Path, dirs: list[Path], skipped: list[str],
                                 skip_s: float | None = None) -> list[Path]:
    """A sweep of far-field-only runs (e.g. over ``far_field.dx_m`` or the breaking model): each member's report
    as :func:`write_far_field_report`, and in ``SWEEP_DIR/report`` the members side by side: ``far_field_members.csv``
    (one row per member and gauge: the values it was given, then COLUMNS, then its wall time) and ``summary.md``
    (Hm0 per gauge and member, and each member's cost).  Members must carry the same gauges."""
    from coupling import report as R

    sweep_dir = Path(sweep_dir)
    varied = R.sweep_varied(sweep_dir)
    members = []
    for d in dirs:
        probes = R._open(d / "probes.nc")
        if probes is None or not is_far_field_run(probes):
            raise ValueError(f"{d}: not a far-field-only run (members of one sweep must be of one kind)")
        members.append((d, probes))
    names = [list(map(str, p["gauge"].values)) for _, p in members]
    if any(n != names[0] for n in names):
        raise ValueError(f"{sweep_dir}: the members' far-field gauges differ; compare members with the same gauges")
    written: list[Path] = []
    tables = []
    for d, probes in members:
        files, table = _write_report(d, probes, skip_s)
        written += files
        tables.append(table)
    keys = sorted({k for v in varied.values() for k in v})
    rdir = sweep_dir / "report"
    rdir.mkdir(parents=True, exist_ok=True)
    cost = [R.run_cost("far field", p) for _, p in members]
    rows = [[d.name, *[varied.get(d.name, {}).get(k, "") for k in keys], *r, c["wall_s"] if c else None]
            for (d, _), tab, c in zip(members, tables, cost) for r in tab]
    R._write_csv(rdir / "far_field_members.csv", ["member", *keys, *COLUMNS, "wall_s"], rows, written)
    label = [d.name + (" (" + ", ".join(f"{k} = {varied[d.name][k]}" for k in keys if k in varied.get(d.name, {}))
                       + ")" if keys else "") for d, _ in members]
    lines = [f"# {R._scene(members[0][1]).get('name', sweep_dir.name)}: far field, {len(members)} members", "",
             "Hm0 [m] per gauge (columns: the members):", "",
             "| gauge | x [m] | h [m] | " + " | ".join(label) + " |", "|---|---|---|" + "---|" * len(members)]
    for k, g in enumerate(names[0]):
        r0 = tables[0][k]
        lines.append(f"| {g} | {r0[1]:.4g} | {r0[2]:.4g} | " + " | ".join(R._fmt(tab[k][3]) for tab in tables) + " |")
    lines += ["", "| member | steps | wall [s] | wall per simulated s |", "|---|---|---|---|"]
    for (d, _), c in zip(members, cost):
        if c:
            lines.append(f"| {d.name} | {c['steps']} | {R._fmt(c['wall_s'])} | {R._fmt(c['wall_per_sim_s'])} |")
    lines += ["", "Per member: mNNN/report/summary.md; all gauges' columns: far_field_members.csv."]
    if skipped:
        lines += ["", "Not included (did not end ok): " + "; ".join(skipped)]
    (rdir / "summary.md").write_text("\n".join(lines) + "\n")
    written.append(rdir / "summary.md")
    return written
