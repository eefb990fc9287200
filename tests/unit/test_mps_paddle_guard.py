"""The paddle guard (mps/kernels/paddle_guard.py): equal to its numpy twin on random input; a fluid particle in
the seam under the paddle or inside its slab is put back on the nearer face with at least the paddle's speed;
particles in ordinary contact, above the paddle or behind it are left alone; the model assembles the guard only
with a wavemaker and the wall guard."""

from __future__ import annotations

import numpy as np
import pytest

from mps.kernels import reference as ref
from mps.kernels.kinds import DUMMY, FLUID, WALL
from mps.kernels.paddle_guard import paddle_guard

D0 = 1.0
ROWS = 6
FACE = np.full(ROWS, 0.0) + np.linspace(0.0, 0.5, ROWS)  # a flexible paddle: each row a little further on
BACK = FACE - 3.0  # four columns
V = np.linspace(-0.2, 0.3, ROWS)
Z0 = 0.5  # bottom row centre d0/2 above the bed face z = 0


def _run(x, vx, z, kind):
    x, vx = np.array(x, float), np.array(vx, float)
    n = paddle_guard(x, vx, np.asarray(z, float), np.asarray(kind, np.int64), FACE, BACK, V, Z0, D0)
    return x, vx, n


def test_kernel_equals_numpy_twin():
    rng = np.random.default_rng(4)
    n = 4000
    x = rng.uniform(-5.0, 3.0, n)
    z = rng.uniform(-0.6, ROWS + 1.0, n)
    vx = rng.normal(0.0, 0.5, n)
    kind = rng.choice(np.array([FLUID, WALL, DUMMY], np.int64), n)
    xr, vxr, nr = ref.paddle_guard(x, vx, z, kind, FACE, BACK, V, Z0, D0)
    xk, vxk, nk = _run(x, vx, z, kind)
    assert nk == nr and nk > 100  # the random input reaches every branch
    np.testing.assert_array_equal(xk, xr)
    np.testing.assert_array_equal(vxk, vxr)


def test_seam_particle_goes_back_in_front_of_the_paddle():
    # in the seam under the bottom row (z = 0, between it and the bed's top row), just behind the face column,
    # moving back with the retreating paddle more slowly than it
    x, vx, n = _run([-0.3], [-0.5], [0.0], [FLUID])
    assert n == 1
    assert x[0] == FACE[0] + 0.5 * D0 and vx[0] == V[0]


def test_particle_inside_slab_goes_to_nearer_face():
    x, vx, n = _run([FACE[3] - 0.4, BACK[3] + 0.4], [0.0, 0.0], [Z0 + 3, Z0 + 3], [FLUID, FLUID])
    assert n == 2
    assert x[0] == FACE[3] + 0.5 * D0 and vx[0] == V[3]  # front: at least the paddle's speed (V[3] > 0)
    assert x[1] == BACK[3] - 0.5 * D0 and vx[1] == min(0.0, V[3])  # rear


def test_contact_above_and_behind_left_alone():
    # at rest against the face (~d0 in front), above the top row, well behind the back, and a wall particle
    x0 = [FACE[2] + 1.0, FACE[0] - 1.0, BACK[1] - 1.0, FACE[1] - 1.0]
    z = [Z0 + 2, Z0 + ROWS + 0.2, Z0 + 1, Z0 + 1]
    kind = [FLUID, FLUID, FLUID, WALL]
    x, vx, n = _run(x0, [0.1, -0.1, 0.0, 0.0], z, kind)
    assert n == 0
    np.testing.assert_array_equal(x, x0)


@pytest.mark.parametrize("wavemaker, wall_guard, expected", [(True, True, True), (True, False, False),
                                                              (False, True, False)])
def test_model_assembles_guard_with_wavemaker_and_wall_guard(wavemaker, wall_guard, expected):
    from mps.model import MPSModel
    from mps.options import NearField

    d = dict(duration_s=0.01, particle_spacing_m=0.02,
             domain=dict(x_min_m=-0.2, x_max_m=0.6, z_min_m=-0.1, z_max_m=0.4),
             fluid_regions=[dict(box_m=[0.0, 0.5, 0.0, 0.1])],
             walls=[dict(box_m=[-0.2, 0.6, -0.1, 0.0]), dict(box_m=[0.5, 0.6, 0.0, 0.3])])
    if wavemaker:
        d["wavemaker"] = dict(region=dict(box_m=[-0.08, 0.0, 0.0, 0.3]), still_water_level_m=0.1, max_back_m=0.1,
                              max_forward_m=0.1)
    if not wall_guard:
        d["wall_guard"] = None
    m = MPSModel.from_options(NearField.model_validate(d))
    assert m.paddle_guard is expected
    m.step()
    ds = m.outputs()["probes.nc"]
    assert ("paddle_guard_hits" in ds.attrs) is expected
    if expected:
        face, back, v, z0 = m.wavemaker.guard_rows()
        # the 4-column paddle is padded behind to the wall thickness, 7 columns (mps/geometry.py)
        assert z0 == pytest.approx(0.01) and np.allclose(face, -0.01) and np.allclose(back, -0.13)
        assert np.all(v == 0.0)
