"""The paddle's room behind it and its rest level.

* The room behind the paddle is the bed it slides on: ``max_back_m`` was taken on trust, and a stroke that fitted it
  took the face past the end of the bed (bed from x = -0.055 m, face at -0.005 m, max_back_m 0.2, a 0.15 m retreat:
  accepted, then 'fluid particle(s) escaped the domain').  The stroke (near field and nest), the absorber's and
  the make-up's corrections and ``validate``'s notes now see :func:`mps.wavemaker.scene_back_room`.
* A still-water offset at the paddle (the declared level vs the surface the lattice builds, allowed up to d0/2) is
  no wave: the absorber's running mean of the error starts at the first reading.  It started at 0 and the absorber
  integrated the offset for about tau (5 periods): -72.9 mm with still_water_level_m 0.096 over 0.1 m of water,
  +30 mm (clipped) with 0.104.
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from coupling.errors import SceneError
from coupling.pipeline import run_nest
from mps.model import MPSModel
from mps.options import NearField
from mps.wavemaker import absorption_velocity, scene_flat_room
from test_coupling_pipeline import FakeFar, FakeNear, make_scene

G = 9.81


def _stroke_file(path, t, X, eta=None, h=None):
    X = np.asarray(X, float)
    V = np.gradient(X, t)
    ds = xr.Dataset({"z_layer": ("layer", [-0.05]), "X": (("time", "layer"), X[:, None]),
                     "V": (("time", "layer"), V[:, None]),
                     "eta_target": ("time", np.zeros_like(t) if eta is None else eta)}, coords={"time": t})
    if h is not None:
        ds.attrs["h"] = h
    ds.to_netcdf(path)
    return str(path)


def _retreat(tmp_path, depth_m, name="back.nc"):
    """The coupler review's stroke: a cosine retreat to -depth_m over 1.5 s, then held (2 s)."""
    t = np.linspace(0, 2.0, 2001)
    X = np.where(t < 1.5, -depth_m * 0.5 * (1 - np.cos(np.pi * t / 1.5)), -depth_m)
    return _stroke_file(tmp_path / name, t, X)


def _back_scene(stroke_file=None, bed_x0=-0.06, max_back_m=0.2, duration_s=0.05, **wavemaker):
    """The coupler review's scene: the bed ends at x = -0.055 m (its last particle), 5 cm behind the paddle's
    face (its front particles at -0.005 m), and the paddle is given max_back_m = 0.2 m."""
    return NearField.model_validate(dict(
        duration_s=duration_s, particle_spacing_m=0.01,
        domain=dict(x_min_m=-0.5, x_max_m=0.4, z_min_m=-0.2, z_max_m=0.3),
        fluid_regions=[dict(box_m=[0.0, 0.4, 0.0, 0.1])],
        walls=[dict(box_m=[bed_x0, 0.5, -0.06, 0.0]), dict(box_m=[0.4, 0.46, -0.06, 0.3])],
        wavemaker=dict(region=dict(box_m=[-0.06, 0.0, 0.0, 0.3]), still_water_level_m=0.1, max_back_m=max_back_m,
                       max_forward_m=0.03, stroke_file=stroke_file, **wavemaker)))


# ------------------------------------------------------------------ D1: the room behind the paddle

def test_the_room_behind_the_paddle_is_the_bed_under_it():
    """From the face (-0.005 m) back to the last fixed particle of the row under the paddle's bottom row."""
    from mps.wavemaker import scene_back_room

    assert scene_back_room(_back_scene()) == pytest.approx(0.05)  # -0.005 - (-0.055)
    assert scene_back_room(_back_scene(bed_x0=-0.3)) == pytest.approx(0.29)
    assert scene_flat_room(_back_scene()) == pytest.approx(0.40)  # the forward room is as it was


def test_a_stroke_past_the_end_of_the_bed_is_refused(tmp_path):
    """The coupler review's case: a 0.15 m retreat fits max_back_m = 0.2 but the bed goes on 0.05 m behind the face;
    it was accepted and the run stopped with 'fluid particle(s) escaped the domain'."""
    opt = _back_scene(_retreat(tmp_path, 0.15))
    with pytest.raises(ValueError) as e:
        MPSModel(opt)
    msg = str(e.value)
    assert msg.startswith("near_field.wavemaker.max_back_m") and "\n" not in msg
    assert "0.15 m back" in msg and "only 0.05 m" in msg and "0.1 m more bed" in msg


def test_a_stroke_that_stays_over_the_bed_is_accepted(tmp_path):
    m = MPSModel(_back_scene(_retreat(tmp_path, 0.04)))
    assert m.wavemaker.back_room == pytest.approx(0.05)
    # and with the bed long enough for the declared room, the 0.15 m retreat too
    MPSModel(_back_scene(_retreat(tmp_path, 0.15, "b2.nc"), bed_x0=-0.3))


def test_the_nests_stroke_check_refuses_a_stroke_past_the_bed(tmp_path):
    from coupling.stroke import check_stroke_back_room

    t = np.linspace(0, 2.0, 201)
    X = -0.15 * np.sin(np.pi * t / 4)[:, None] * np.ones(3)[None, :]
    st = xr.Dataset({"X": (("time", "layer"), X)}, coords={"time": t, "z_layer": ("layer", [-0.08, -0.05, -0.02])})
    check_stroke_back_room(st, 0.2)
    check_stroke_back_room(st, np.inf)
    with pytest.raises(ValueError) as e:
        check_stroke_back_room(st, 0.05)
    msg = str(e.value)
    assert "near_field.wavemaker.max_back_m" in msg and "\n" not in msg
    assert "moves 0.15 m back (t = 2 s, layer z = -0.08 m)" in msg and "only 0.05 m" in msg
    assert "needs 0.1 m more bed behind the paddle" in msg


def test_absorption_stops_at_the_end_of_the_bed_behind_the_paddle(tmp_path):
    """A surplus at the face for ever pulls the absorbing paddle back: to the bed's end (0.05 m), not to
    max_back_m (0.2 m), and the clipped steps are counted."""
    t = np.linspace(0, 1.0, 201)
    opt = _back_scene(_stroke_file(tmp_path / "s.nc", t, 0.0 * t, h=0.1), absorption=True)
    m = MPSModel(opt)
    wm = m.wavemaker
    assert wm._clip_correction(-0.1, np.array([0.0])) == (pytest.approx(-0.05), True)
    assert wm._clip_correction(-0.1, np.array([-0.03])) == (pytest.approx(-0.02), True)
    assert wm._clip_correction(-0.01, np.array([-0.03])) == (-0.01, False)
    wm._measure_eta = lambda P: 0.05  # 5 cm of surplus for ever: u_c = -0.5 m/s
    x_rest = wm.x_rest.copy()
    for k in range(400):
        wm.move(1e-3 * (k + 1))
        X = m.particles.x[wm._indices(m.particles)] - x_rest
        assert X.min() >= -0.05 - 1e-12
    assert wm.x_corr == pytest.approx(-0.05) and wm.absorption_clipped_steps > 100


def test_a_room_longer_than_the_bed_behind_the_paddle_is_noted():
    """validate's note (coupling.cli._scene_notes), as for max_forward_m beyond the flat bed in front."""
    from mps.wavemaker import scene_back_room_notes

    (note,) = scene_back_room_notes(_back_scene())
    assert note.startswith("near_field.wavemaker.max_back_m = 0.2 m is more than the bed behind the paddle's face "
                           "(0.05 m)") and "\n" not in note
    assert scene_back_room_notes(_back_scene(max_back_m=0.05)) == []
    assert scene_back_room_notes(_back_scene(bed_x0=-0.3)) == []


# the nest, with tests/unit/test_coupling_pipeline.py's fakes and scene: the real coupler and checks run
def _nest_scene(bed_x0):
    """test_coupling_pipeline's nest with its bed starting at x = bed_x0."""
    walls = [dict(box_m=[bed_x0, 2.1, -0.1, 0.0]), dict(box_m=[2.0, 2.1, 0.0, 0.45])]
    return make_scene(near__walls=walls)


def test_the_nest_refuses_a_stroke_past_the_bed_before_writing_it(tmp_path):
    from mps.wavemaker import scene_back_room

    ok, short = _nest_scene(-0.3), _nest_scene(-0.02)  # bed on 0.28 m behind the face (-0.01 m); none
    assert scene_back_room(ok.near_field) == pytest.approx(0.28)
    assert scene_back_room(short.near_field) == pytest.approx(0.0)
    run = dict(progress=False, scene_path="nest.yaml", far_factory=FakeFar, near_factory=FakeNear)
    run_nest(ok, tmp_path / "ok", ok.model_dump_json(), **run)
    assert (tmp_path / "ok" / "stroke.nc").is_file()
    with pytest.raises(SceneError) as e:
        run_nest(short, tmp_path / "short", short.model_dump_json(), **run)
    msg = str(e.value)
    assert msg.startswith("nest.yaml: nest: ") and "near_field.wavemaker.max_back_m" in msg and "\n" not in msg
    assert "continues only 0 m behind its face" in msg and "m more bed behind the paddle" in msg
    assert not (tmp_path / "short" / "stroke.nc").exists()


# ------------------------------------------------------------------ D2: a still-water offset at the paddle

def _settle_model(tmp_path, swl):
    """The coupler review's rest-level scene: 0.1 m of water at rest, a paddle that only absorbs (tau = 5 s)."""
    t = np.linspace(0.0, 12.0, 2401)
    f = _stroke_file(tmp_path / f"still_{swl}.nc", t, 0 * t, eta=1e-6 * np.sin(2 * np.pi * t), h=0.1)
    opt = NearField.model_validate(dict(
        duration_s=10, particle_spacing_m=0.01,
        domain=dict(x_min_m=-0.3, x_max_m=0.4, z_min_m=0.0, z_max_m=0.3),
        fluid_regions=[dict(box_m=[0.0, 0.4, 0.0, 0.1])],
        walls=[dict(box_m=[-0.3, 0.5, -0.06, 0.0]), dict(box_m=[0.4, 0.46, -0.06, 0.3])],
        wavemaker=dict(region=dict(box_m=[-0.06, 0.0, 0.0, 0.3]), still_water_level_m=swl, max_back_m=0.2,
                       max_forward_m=0.03, stroke_file=f, absorption=True)))
    return MPSModel(opt)


def _drive(wm, reading, n, dt=1e-3):
    """The absorber alone, fed ``reading(t)`` at its calls (t: where the particles stand), n steps of dt."""
    xs, us = [], []
    wm._measure_eta = lambda P: reading(wm._t_last)
    for k in range(n):
        wm.move(dt * (k + 1))
        xs.append(wm.x_corr)
        us.append(wm.u_corr)
    return np.array(xs), np.array(us)


@pytest.mark.parametrize("swl", [0.096, 0.104])
def test_a_still_water_offset_at_the_paddle_does_not_walk_it(tmp_path, swl):
    """Water at rest reads e0 = 0.1 - swl (+-4 mm, within the d0/2 allowed) for 10 s = 2 tau; the
    absorber had walked -72.9 mm (swl 0.096, at t = tau) and +30 mm (0.104, clipped to max_forward_m)."""
    m = _settle_model(tmp_path, swl)
    wm = m.wavemaker
    e0 = wm._measure_eta(m.particles)
    assert e0 == pytest.approx(0.1 - swl, abs=1e-9) and wm.tau == pytest.approx(5.0)
    xs, _ = _drive(wm, lambda t: e0, 10000)
    assert np.abs(xs).max() < 1e-3
    assert wm.absorption_clipped_steps == 0


def test_a_stroke_starting_inside_the_wave_does_not_walk_the_paddle(tmp_path):
    """nest.ramp_s = 0 with t_start_s > 0: the target's first value is a wave's elevation (5 mm here) while the water
    is at rest; a perfect face that reads the target from then on must leave the absorber at rest (taking
    eta_target(0) for a standing offset walked it -91 mm; the session review)."""
    t = np.linspace(0.0, 12.0, 4801)
    eta = 0.005 * np.sin(2 * np.pi * t + 0.5 * np.pi)
    f = _stroke_file(tmp_path / "inside.nc", t, 0 * t, eta=eta, h=0.1)
    opt = NearField.model_validate(dict(
        duration_s=10, particle_spacing_m=0.01,
        domain=dict(x_min_m=-0.3, x_max_m=0.4, z_min_m=0.0, z_max_m=0.3),
        fluid_regions=[dict(box_m=[0.0, 0.4, 0.0, 0.1])],
        walls=[dict(box_m=[-0.3, 0.5, -0.06, 0.0]), dict(box_m=[0.4, 0.46, -0.06, 0.3])],
        wavemaker=dict(region=dict(box_m=[-0.06, 0.0, 0.0, 0.3]), still_water_level_m=0.1, max_back_m=0.2,
                       max_forward_m=0.03, stroke_file=f, absorption=True)))
    wm = MPSModel(opt).wavemaker
    xs, _ = _drive(wm, lambda tl: float(np.interp(tl, t, eta)) if tl > 0 else 0.0, 10000)
    assert np.abs(xs).max() < 1e-3


def test_with_the_declared_level_right_the_absorber_is_unchanged(tmp_path):
    """SWL 0.1 m: the first reading is 0, the running mean starts where it did (0), and the absorber follows the
    recurrence it always did, on a reading that then varies."""
    m = _settle_model(tmp_path, 0.1)
    wm = m.wavemaker
    assert wm._measure_eta(m.particles) == pytest.approx(0.0, abs=1e-12)
    still, _ = _drive(wm, lambda t: 0.0, 2000)
    assert np.abs(still).max() < 1e-5  # the target's 1e-6 m ripple only
    m = _settle_model(tmp_path, 0.1)
    wm = m.wavemaker
    reading = lambda t: 0.003 * np.sin(2 * np.pi * t / 0.7) - 0.001 * t  # noqa: E731  (0 at the first call)
    xs, _ = _drive(wm, reading, 3000)
    gamma, tau, x, em, ref, tl = np.sqrt(G / 0.1), wm.tau, 0.0, 0.0, [], 0.0
    for k in range(3000):
        t = 1e-3 * (k + 1)
        err = reading(tl) - np.interp(t, wm.t, wm.eta_target)  # the particles at t_last + theta dt u*, theta 1
        em += (err - em) * 1e-3 / tau
        x += (-gamma * (err - em) - x / tau) * 1e-3
        x = min(max(x, -0.2), 0.03)
        ref.append(x)
        tl = t
    np.testing.assert_allclose(xs, ref, rtol=1e-9, atol=1e-12)


def test_the_absorber_still_swallows_a_wave_after_the_start(tmp_path):
    """With the offset of swl 0.096 standing from the start, a wave of 5 mm that reaches the face at 0.2 s is
    corrected at -sqrt(g/h) (eta - eta_target), as without the offset (the old mean from 0 added -gamma e0 = -4 cm/s
    to it)."""
    m = _settle_model(tmp_path, 0.096)
    wm = m.wavemaker
    e0 = wm._measure_eta(m.particles)
    a, Tw = 0.005, 0.5
    wave = lambda t: a * np.sin(2 * np.pi * (t - 0.2) / Tw) * (t > 0.2)  # noqa: E731
    xs, us = _drive(wm, lambda t: e0 + wave(t), 700)
    t = 1e-3 * np.arange(1, 701)
    expect = -np.sqrt(G / 0.1) * np.array([wave(tk - 1e-3) for tk in t])
    late = t > 0.2
    # the correction follows the wave within 10 % of its size (the leak -X_c/tau and the high-pass, tau = 5 s, take
    # up to 6.5 %; the mean from 0 was 74 % off)
    assert np.abs(us[late] - expect[late]).max() < 0.1 * np.sqrt(G / 0.1) * a
    assert np.abs(us[~late]).max() < 1e-4 and abs(xs[int(0.2 / 1e-3) - 1]) < 1e-5  # the target's ripple only
    # a surplus pulls the paddle back, a deficit pushes it forward
    k = np.argmin(np.abs(t - (0.2 + Tw / 4 + 1e-3)))
    assert us[k] < 0 and us[np.argmin(np.abs(t - (0.2 + 3 * Tw / 4 + 1e-3)))] > 0
    assert us[k] == pytest.approx(absorption_velocity(a, 0.0, 0.1, G), rel=0.1)


def test_on_the_particles_the_offset_changes_nothing(tmp_path):
    """The closed loop on real particles (0.4 s): with still_water_level_m 0.096 the absorbing paddle moves as with
    0.1 (the lattice's own settling, the same in both, is left to the high-pass); with the mean from 0 the two were
    8.7 mm apart at 0.4 s."""
    runs = {}
    for swl in (0.1, 0.096):
        m = _settle_model(tmp_path, swl)
        rec = []
        while m.t < 0.4:
            m.step()
            rec.append((m.t, m.wavemaker.x_corr))
        runs[swl] = np.array(rec)
    a, b = runs[0.1], runs[0.096]
    assert a.shape == b.shape and np.allclose(a[:, 0], b[:, 0])
    assert np.abs(a[:, 1] - b[:, 1]).max() < 1e-4
