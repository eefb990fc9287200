"""Far-field outputs follow the contract (farfield.nc, probes.nc, sections.nc) and the rebuilt profile u(z, t)
is the linear wave's: amplitudes at z = 0, -h/2, -h against Airy (kh = 1, a/h = 0.01) within 5 %."""

import math

import numpy as np
import pytest
import xarray as xr

from boussinesq import dispersion
from boussinesq.model import BoussinesqModel
from boussinesq.section import velocity_profile
from boussinesq.options import FarField

H = 0.5


@pytest.fixture(scope="module")
def run():
    k = 1.0 / H
    om = float(dispersion.omega_airy(k, H))
    T = 2 * math.pi / om
    L = 2 * math.pi / k
    x1 = 9 * L
    opt = FarField(duration_s=12 * T, x_min_m=0, x_max_m=x1, dx_m=L / 40, bathymetry=[[0, H], [x1, H]],
                   wavemaker={"type": "regular", "x_m": 2.5 * L, "period_s": T, "height_m": 0.01 * H, "ramp_s": T},
                   sponges={"left": {"width_wavelengths": 1.5}, "right": {"width_wavelengths": 1.5}},
                   gauges=[{"name": "g1", "x_m": 4 * L}, {"name": "g2", "x_m": 5 * L}],
                   sections=[{"name": "wall", "x_m": 5 * L}], output_interval_s=T / 4)
    m = BoussinesqModel.from_options(opt)
    m.run()
    return m, m.outputs(), T, om, k


def test_contract_variables_and_attrs(run, tmp_path):
    m, out, T, om, k = run
    assert set(out) == {"farfield.nc", "probes.nc", "sections.nc"}
    s = out["sections.nc"]
    for v in ("x", "h", "z_alpha"):
        assert s[v].dims == ("section",)
    for v in ("eta", "U", "u_alpha", "dSdx", "dTdx"):
        assert s[v].dims == ("section", "time")
    assert s.attrs["equations"] == "nwogu"
    assert float(s.z_alpha.sel(section="wall")) == pytest.approx(-0.531 * H)
    assert np.all(np.diff(s.time.values) > 0)
    assert (s.time.values[1] - s.time.values[0]) <= T / 20  # >= 20 samples per period
    for ds in out.values():
        for v in ds.data_vars:
            assert "units" in ds[v].attrs and "long_name" in ds[v].attrs, v
        ds.to_netcdf(tmp_path / "x.nc")
        back = xr.open_dataset(tmp_path / "x.nc")
        assert set(back.data_vars) == set(ds.data_vars)
        back.close()
    f = out["farfield.nc"]
    assert f.eta.dims == ("time", "x") and f.h.dims == ("x",)
    p = out["probes.nc"]
    assert list(p.gauge.values) == ["g1", "g2"]
    # the section at the same x as gauge g2 records the same elevation
    np.testing.assert_allclose(p.eta.sel(gauge="g2").values, s.eta.sel(section="wall").values, atol=1e-12)


def test_velocity_profile_is_airy_like(run):
    m, out, T, om, k = run
    s = out["sections.nc"]
    sel = s.time.values > s.time.values[-1] - 3 * T
    zs = np.array([0.0, -0.25 * H, -0.5 * H, -H])
    u = velocity_profile(s.isel(time=sel), "wall", zs)
    assert u.shape == (int(sel.sum()), 4)
    a = 0.5 * (s.eta.sel(section="wall").values[sel].max() - s.eta.sel(section="wall").values[sel].min())
    amp = 0.5 * (u.max(axis=0) - u.min(axis=0))
    airy = a * om * np.cosh(k * (H + zs)) / np.sinh(k * H)
    print("u amplitude / Airy at z = 0, -h/4, -h/2, -h:", amp / airy)
    np.testing.assert_allclose(amp / airy, 1.0, atol=0.05)
    # U in the file is the depth average of the rebuilt profile over [-h, 0] (Nwogu 1993 eq. 2.12):
    # (1/h) int u dz = u_a + (z_a^2/2 - h^2/6) dSdx + (z_a + h/2) dTdx
    zz = np.linspace(-H, 0.0, 401)
    w = s.sel(section="wall")
    za = float(w.z_alpha)
    uu = (w.u_alpha.values[:, None] + (0.5 * za**2 - 0.5 * zz[None, :] ** 2) * w.dSdx.values[:, None]
          + (za - zz[None, :]) * w.dTdx.values[:, None])
    ubar = np.trapezoid(uu, zz, axis=1) / H
    np.testing.assert_allclose(ubar, w.U.values, rtol=0, atol=1e-6 * np.abs(w.U.values).max())
    assert np.abs(w.U.values - w.u_alpha.values).max() > 1e-3 * np.abs(w.U.values).max()  # not trivially equal


def test_unknown_section_name(run):
    m, out, *_ = run
    with pytest.raises(KeyError, match="not in the file"):
        velocity_profile(out["sections.nc"], "nope", [0.0])


def test_breaking_cells_write_their_shallow_water_velocity_as_U():
    """In a Tonelli-Petti (or shoreline) cell u = P/H is the nonlinear shallow water velocity, depth-uniform: the
    sections' U and the profile's u_xx, (h u)_xx terms must not add Nwogu's dispersive correction to it (they did:
    U = 1.057 u at kh = 1, over-driving a piston fed from such a section)."""
    import numpy as np

    from boussinesq.kernels.fv import NG
    from boussinesq.model import BoussinesqModel
    from boussinesq.options import FarField

    far = FarField(duration_s=1.0, x_min_m=0.0, x_max_m=20.0, dx_m=0.05, bathymetry=[[0.0, 0.5], [20.0, 0.5]],
                   breaking={"type": "tonelli_petti"}, sections=[{"name": "s", "x_m": 10.02}])
    m = BoussinesqModel.from_options(far)
    x = m.grid.x_all
    k = 2.0  # kh = 1
    m.u[:] = 0.1 * np.cos(k * x)
    m.eta[:] = 0.0
    disp = m.rec.sp.values(m.eta, m.u)
    assert abs(disp[4, 0] - disp[1, 0]) > 0.03 * abs(disp[1, 0])  # dispersive cells: U differs from u_alpha
    m.brk[:] = 1.0
    e, ua, sxx, txx, U = m.rec.sp.values(m.eta, m.u)
    assert U[0] == ua[0] and sxx[0] == 0.0 and txx[0] == 0.0
    np.testing.assert_array_equal(m.depth_averaged_velocity(), m.u[NG:-NG])
