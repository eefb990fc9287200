"""The nest pipeline (coupling.pipeline.run_nest) with small fake far/near-field models.

The fakes follow the Model protocol; the far-field fake records a linear (Airy) section in the
``sections.nc`` contract format, so the real coupler, the real runner and the real writers run.
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from coupling.errors import SceneError
from coupling.pipeline import (check_far_field_isolated, check_nest, near_field_depth_at_paddle, run_nest,
                              wall_layers_for)
from coupling.scene import Scene
from coupling.stroke import linear_section

H = 0.3
T = 1.2
AMP = 0.01
D0 = 0.02


def scene_dict(**over):
    far = dict(duration_s=20.0, x_min_m=0.0, x_max_m=20.0, dx_m=0.05,
               bathymetry=[[0.0, H], [20.0, H]],
               wavemaker=dict(type="regular", x_m=3.0, period_s=T, height_m=2 * AMP),
               sponges=dict(left=dict(width_m=2.0), right=dict(width_m=4.0)),
               sections=[dict(name="toe", x_m=14.0)])
    near = dict(duration_s=6.0, particle_spacing_m=D0,
                domain=dict(x_min_m=-0.3, x_max_m=2.1, z_min_m=-0.1, z_max_m=0.6),
                fluid_regions=[dict(box_m=[0.0, 2.0, 0.0, H])],
                walls=[dict(box_m=[-0.3, 2.1, -0.1, 0.0]), dict(box_m=[2.0, 2.1, 0.0, 0.45])],
                wavemaker=dict(region=dict(box_m=[-0.1, 0.0, 0.0, 0.45]), still_water_level_m=H,
                               max_back_m=0.2, max_forward_m=0.2))
    nest = dict(section="toe", wavemaker="flexible", t_start_s=4.0, ramp_s=2 * T, absorption=True)
    for k, v in over.items():
        part, _, key = k.partition("__")
        {"far": far, "near": near, "nest": nest}[part][key] = v
    return dict(name="nest_test", far_field=far, near_field=near, nest=nest)


def make_scene(**over):
    return Scene.model_validate(scene_dict(**over))


class FakeFar:
    """Steps at 0.02 s; its sections.nc holds an Airy wave at each section (exact Nwogu fields)."""

    def __init__(self, far, scene_json, diverge_at=None):
        self.opt = far
        self.t, self.t_end, self.step_count = 0.0, far.duration_s, 0
        self.snapshot_interval = None
        self.diverge_at = diverge_at

    def step(self):
        if self.diverge_at is not None and self.t + 0.02 > self.diverge_at:
            from boussinesq.errors import Diverged

            raise Diverged(f"fake far field blew up at t={self.t}")
        self.t += 0.02
        self.step_count += 1
        return 0.02

    def status(self):
        return "fake"

    def outputs(self):
        n = self.step_count + 1
        t = np.arange(n) * 0.02
        s = self.opt.sections[0]
        return {"sections.nc": linear_section(H, [AMP], [T], t=t, x=s.x_m, name=s.name)}

    def snapshot(self):
        return None

    def vtk_points(self):
        return None


class FakeNear:
    seen = []

    def __init__(self, nf):
        FakeNear.seen.append(nf)
        self.opt = nf
        with xr.open_dataset(nf.wavemaker.stroke_file) as ds:
            self.stroke = ds.load()
        self.t, self.t_end, self.step_count = 0.0, nf.duration_s, 0
        self.snapshot_interval = None

    def step(self):
        self.t += 0.05
        self.step_count += 1
        return 0.05

    def status(self):
        return ""

    def outputs(self):
        X = self.stroke.X.interp(time=self.t).values
        return {"probes.nc": xr.Dataset({"paddle_X": ("layer", X, {"units": "m", "long_name": "paddle X"})})}

    def snapshot(self):
        return None

    def vtk_points(self):
        return None


def _run(scene, tmp_path, **kw):
    return run_nest(scene, tmp_path, scene.model_dump_json(), progress=False, scene_path="nest.yaml",
                    far_factory=kw.pop("far_factory", FakeFar), near_factory=FakeNear, **kw)


def test_run_nest_end_to_end_with_fakes(tmp_path):
    FakeNear.seen.clear()
    scene = make_scene()
    s = _run(scene, tmp_path)
    assert s["diverged"] is None
    assert (tmp_path / "far_field" / "sections.nc").is_file()
    assert (tmp_path / "stroke.nc").is_file() and (tmp_path / "probes.nc").is_file()
    nf = FakeNear.seen[-1]
    assert nf.wavemaker.stroke_file == tmp_path / "stroke.nc" and nf.wavemaker.absorption is True
    assert scene.near_field.wavemaker.stroke_file is None  # the scene itself is untouched
    with xr.open_dataset(tmp_path / "stroke.nc") as st:
        assert st.attrs["kind"] == "flexible" and st.attrs["h"] == pytest.approx(H)
        assert st.attrs["x_section"] == pytest.approx(14.0)
        assert "scene" in st.attrs and st.attrs["Conventions"].startswith("CF")
        z = st.z_layer.values
        # one layer per particle row, from the bed to the top of the paddle
        assert z[0] == pytest.approx(-H + D0 / 2) and np.allclose(np.diff(z), D0)
        assert z[-1] == pytest.approx(0.43 - H)  # last lattice row (i + 1/2) d0 inside the paddle (top 0.45)
        assert st.time.values[-1] == pytest.approx(6.0 + 2 * 1e-3)  # duration + 2 dt_max_s (last-step overshoot)
        # the stroke is the Airy wave of the section, after the ramp: amplitude of the top wet layer
        assert float(np.abs(st.X).max()) > 0.5 * AMP
    assert set(s["wall_split_s"]) == {"far_field", "coupler", "near_field"}
    assert s["coupler"]["layers"] == len(z)
    assert s["steps"] == 120 and s["sim_s"] == pytest.approx(6.0)


def test_far_field_divergence_stops_before_the_coupler(tmp_path):
    scene = make_scene()
    s = _run(scene, tmp_path, far_factory=lambda far, js: FakeFar(far, js, diverge_at=3.0))
    assert s["diverged"] and "blew up" in s["diverged"]
    assert not (tmp_path / "stroke.nc").exists()
    assert (tmp_path / "far_field" / "sections.nc").is_file()  # outputs up to the last good state


@pytest.mark.parametrize("over, words", [
    (dict(far__sponges=dict(left=dict(width_m=2.0))), "far_field.sponges.right: missing"),
    (dict(far__sponges=dict(right=dict(width_m=8.0))), "seaward of the coupling section"),
    (dict(nest__section="harbour"), "nest.section: 'harbour' is not one of far_field.sections (toe)"),
    (dict(nest__t_start_s=16.0), "ends after the far field"),
    # the window ends at 14 s, T_d = 8 T = 9.6 s: 3.6 s short
    (dict(nest__t_start_s=8.0), "far_field.duration_s: 20 s leaves 5.998 s of record after the stroke window "
                                "(8 … 14.002 s), and the stroke's zero-phase filters (drift, Biesel) need T_d = 9.6 "
                                "s there"),
    (dict(nest__t_start_s=8.0, nest__drift_period_s=7.0), "(drift, Biesel) need T_d = 7 s there"),
    # the Biesel filter needs the record past the window too, with the drift filter off
    (dict(nest__t_start_s=8.0, nest__drift_correction=False, nest__wavemaker="piston",
          nest__piston_correction="biesel"), "(drift, Biesel) need T_d = 9.6 s there"),
    (dict(far__wavemaker=dict(type="regular", x_m=15.0, period_s=T, height_m=0.02)), "not seaward"),
    # a solitary wave has no period for T_d: the window's own length was taken, and the drift filter cut its crest
    (dict(far__wavemaker=dict(type="solitary", x_m=3.0, height_m=0.02)),
     "nest.drift_correction: the far field's wavemaker ('solitary') has no wave period"),
    # the section record's last sample (every T/40 = 0.03 s) is at 10.02 s: the coupler refused the window after
    # the far field had run
    (dict(far__duration_s=10.045, near__duration_s=6.04, nest__drift_correction=False),
     "the section record ends at its last sample, t = 10.02 s"),
    (dict(near__wavemaker=dict(region=dict(box_m=[-0.1, 0.0, 0.0, 0.45]), still_water_level_m=0.2,
                               max_back_m=0.2, max_forward_m=0.2)), "differs from the far-field depth"),
])
def test_bad_nest_refused_before_anything_is_written(tmp_path, over, words):
    scene = make_scene(**over)
    with pytest.raises(SceneError) as e:
        _run(scene, tmp_path / "out")
    msg = str(e.value)
    assert msg.startswith("nest.yaml: ") and words in msg and "\n" not in msg
    assert not (tmp_path / "out").exists()


def test_the_stroke_is_filtered_with_the_scenes_drift_period(tmp_path):
    """T_d = 8 x the wavemaker's period (9.6 s), the period the margin is checked with -- not 8 x the peak of the
    window's periodogram, whose bins (1 / 6.002 s apart here) miss the period."""
    _run(make_scene(), tmp_path)
    with xr.open_dataset(tmp_path / "stroke.nc") as st:
        assert st.attrs["drift_period_s"] == pytest.approx(8 * T)


def test_the_drift_filters_margin_is_asked_only_of_a_drift_corrected_stroke(tmp_path):
    s = _run(make_scene(nest__t_start_s=8.0, nest__drift_correction=False), tmp_path)
    assert s["diverged"] is None and (tmp_path / "stroke.nc").is_file()


def test_stroke_that_does_not_fit_names_the_extra_room(tmp_path):
    near = scene_dict()["near_field"]
    near["wavemaker"]["max_forward_m"] = 0.001
    scene = make_scene(near__wavemaker=near["wavemaker"])
    with pytest.raises(SceneError) as e:
        _run(scene, tmp_path)
    msg = str(e.value)
    assert "nest.yaml: nest: stroke does not fit the wavemaker" in msg and "more room in front" in msg
    assert not (tmp_path / "stroke.nc").exists()


def test_stroke_over_a_rising_bed_names_the_flat_bed_needed(tmp_path):
    """A bed step one row high right in front of the paddle: no flat bed at all, so any forward stroke is refused
    (mps.wavemaker.scene_flat_room, coupling.stroke.check_stroke_flat_bed) before stroke.nc is written."""
    from mps.wavemaker import scene_flat_room

    near = scene_dict()["near_field"]
    # the paddle's front particles at -d0/2 may come to within d0 of the end wall's first particles at 2 + d0/2
    assert scene_flat_room(make_scene().near_field) == pytest.approx(2.0)
    near["walls"] = near["walls"] + [dict(box_m=[0.1, 2.0, 0.0, D0])]  # one row up from x = 0.1 m
    scene = make_scene(near__walls=near["walls"])
    assert scene_flat_room(scene.near_field) == pytest.approx(0.1)
    near["walls"][-1] = dict(box_m=[0.0, 2.0, 0.0, D0])
    scene = make_scene(near__walls=near["walls"])
    with pytest.raises(SceneError) as e:
        _run(scene, tmp_path)
    msg = str(e.value)
    assert "nest.yaml: nest: the wall moves" in msg and "flat for only 0 m" in msg and "m more flat bed" in msg
    assert "\n" not in msg and not (tmp_path / "stroke.nc").exists()


def test_layers_and_depth_helpers():
    nf = make_scene().near_field
    assert near_field_depth_at_paddle(nf) == pytest.approx(H)
    z = wall_layers_for(nf, H)
    assert len(z) == round(0.45 / D0)
    notes = check_far_field_isolated(make_scene().far_field, make_scene().nest)
    assert notes == []  # 4 m sponge > one wavelength (1.98 m)
    short = make_scene(far__sponges=dict(right=dict(width_m=1.0)))
    assert "wavelengths" in check_far_field_isolated(short.far_field, short.nest)[0]


def test_the_depth_at_the_paddle_is_the_waters_not_the_fluid_boxs():
    """A bed raised under an unchanged fluid box: the water in front of the paddle is 0.2 m deep, the far field's
    section 0.3 m; the bounding box's bottom read 0.3 m and the nest passed its depth check."""
    walls = scene_dict()["near_field"]["walls"] + [dict(box_m=[0.0, 2.0, 0.0, 0.1])]
    scene = make_scene(near__walls=walls)
    assert near_field_depth_at_paddle(scene.near_field) == pytest.approx(0.2)
    with pytest.raises(ValueError, match="near-field depth at the paddle 0.2 m differs from the far-field depth"):
        check_nest(scene)


@pytest.mark.parametrize("key, value, message", [
    ("absorption", True, "near_field.wavemaker.absorption: in a nest, active absorption is nest.absorption"),
    ("stroke_file", "s.nc", "near_field.wavemaker.stroke_file: a nest builds the stroke from the far field"),
])
def test_a_nest_refuses_the_paddles_own_stroke_and_absorber(tmp_path, key, value, message):
    """The nest writes the stroke and sets the absorber from nest.absorption: the near field's own settings were
    dropped without a word (a sweep varying near_field.wavemaker.absorption ran every member without it)."""
    wm = dict(scene_dict()["near_field"]["wavemaker"])
    if key == "stroke_file":
        (tmp_path / "s.nc").write_bytes(b"")
        value = str(tmp_path / value)
    wm[key] = value
    with pytest.raises(ValueError, match=message):
        check_nest(make_scene(near__wavemaker=wm))


@pytest.mark.parametrize("h_far, noted", [(H + D0, True), (H + 0.4 * D0, False), (H, False)])
def test_a_depth_mismatch_at_the_paddle_is_noted(h_far, noted):
    """Inside the refusal's tolerance (2 d0 or 5 %) the paddle still pushes the section's velocities over its own
    depth: one spacing more far-field depth (0.32 against 0.30 m) is a 6.3 % flux deficit, said by a note."""
    scene = make_scene(far__bathymetry=[[0.0, h_far], [20.0, h_far]])
    notes, *_ = check_nest(scene, near_field=False)
    hit = [n for n in notes if "differs from the far field's at section 'toe'" in n]
    assert bool(hit) == noted, notes
    if noted:
        assert "-6.3 %" in hit[0] and "sends 0.938 times the section's volume flux" in hit[0]


def test_validate_prints_the_nests_notes(tmp_path, capsys):
    """check_nest's notes (a depth mismatch at the paddle, a short sponge) were returned and never printed."""
    import yaml

    from coupling.cli import main

    d = scene_dict(far__bathymetry=[[0.0, H + D0], [20.0, H + D0]], far__sponges=dict(left=dict(width_m=2.0),
                                                                                       right=dict(width_m=1.0)))
    p = tmp_path / "nest.yaml"
    p.write_text(yaml.safe_dump(d))
    assert main(["validate", str(p)]) == 0
    out = capsys.readouterr().out
    assert "note: nest: the near field's depth at the paddle (0.3 m) differs from the far field's" in out
    assert "note: far-field right sponge is 1 m" in out
