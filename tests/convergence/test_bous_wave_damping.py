"""Numerical damping of a linear progressive wave, and how fast it vanishes with dx (Nwogu, fixed CFL 0.4).

A periodic flat-bed channel one wavelength long holds the model's own linear wave (a/h = 0.002, the velocity of
the model's dispersion relation), run for five periods; the amplitude of its Fourier mode after the run against the
start gives the loss per period, which is the loss per wavelength travelled.  The scheme's loss comes from the
MUSCL reconstruction and the HLL flux (upwind dissipation, leading error ~ dx^3 u_xxxx): the observed order of the
loss p = log2(loss_N / loss_2N) is asserted > 2.5 at kh = 1 and 2 (measured, pytest -s: printed).

``reconstruction: weno5`` (fifth-order WENO-Z) is the second test.  It sets the resolution a scene needs (README
"The far field"): the same measurement on a flume with a source and
gauges at 2 ... 10 L (kh 2.08 / 0.77, 2026-12-24) lost 8.1 / 5.5 % of the height per wavelength at 20 cells per
wavelength, 1.1 / 0.74 % at 40 and 0.17 / 0.14 % at 80.
"""

import math

import numpy as np
import pytest

from boussinesq import dispersion
from boussinesq.model import BoussinesqModel
from boussinesq.options import FarField

H = 1.0
PERIODS = 5


def loss_per_period(kh: float, ncell: int, reconstruction: str = "muscl") -> float:
    k = kh / H
    L = 2 * math.pi / k
    om = float(dispersion.omega_model(k, H))
    T = 2 * math.pi / om
    opt = FarField(duration_s=PERIODS * T, x_min_m=0.0, x_max_m=L, dx_m=L / ncell, cfl=0.4,
                   bathymetry=[[0.0, H], [L, H]], boundary_left="periodic", boundary_right="periodic",
                   reconstruction=reconstruction)
    m = BoussinesqModel.from_options(opt)
    x, dx = m.grid.x, m.grid.dx
    a = 0.002 * H
    eta = a * (np.sin(k * (x + 0.5 * dx)) - np.sin(k * (x - 0.5 * dx))) / (k * dx)  # cell averages
    al1 = dispersion.alpha_of() + 1 / 3
    m.set_state(eta, om / (k * H * (1 - al1 * kh**2)) * eta)
    mode0 = abs(np.sum(m.grid.interior(m.eta) * np.exp(-1j * k * x)))
    m.run()
    mode1 = abs(np.sum(m.grid.interior(m.eta) * np.exp(-1j * k * x)))
    return 1.0 - (mode1 / mode0) ** (1.0 / (m.t / T))


@pytest.mark.parametrize("kh", [1.0, 2.0])
def test_damping_vanishes_at_third_order(kh):
    cells = (16, 32, 64)
    loss = [loss_per_period(kh, n) for n in cells]
    orders = [math.log2(loss[i] / loss[i + 1]) for i in range(2)]
    print(f"\nkh = {kh}: loss per wavelength at {cells} cells per wavelength: "
          + ", ".join(f"{100 * v:.3f} %" for v in loss) + "; observed orders " + ", ".join(f"{p:.2f}" for p in orders))
    assert all(v > 0 for v in loss)  # it damps, it does not amplify
    assert min(orders) > 2.5


@pytest.mark.parametrize("kh", [1.0, 2.0])
def test_weno5_damps_a_fiftieth(kh):
    """``reconstruction: weno5``: at 16 cells per wavelength the wave keeps what MUSCL keeps at ~50 (measured loss
    per wavelength at 8 / 16 / 32 / 64 cells, kh 1: 3.8 / 0.17 / 0.011 / 0.0011 %, against MUSCL's 49 / 9.4 /
    1.2 / 0.15 %; at fine grids the floor is SSP-RK3's own damping)."""
    cells = (8, 16, 32)
    weno = [loss_per_period(kh, n, "weno5") for n in cells]
    muscl = [loss_per_period(kh, n) for n in cells]
    print(f"\nkh = {kh}: loss per wavelength at {cells} cells, weno5 "
          + ", ".join(f"{100 * v:.4f} %" for v in weno) + "; muscl " + ", ".join(f"{100 * v:.4f} %" for v in muscl))
    assert all(v > 0 for v in weno)
    assert weno[1] < 0.005 and all(w < m / 20 for w, m in zip(weno[1:], muscl[1:]))
