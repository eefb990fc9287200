"""Weir-type free outflow, overtopping counter and the exact particle ledger (seed §2.3.3)."""

import numpy as np
import pytest

from mps.kernels.kinds import FLUID
from mps.model import MPSModel
from mps.options import NearField

D0 = 0.01


@pytest.fixture(scope="module")
def run():
    opt = NearField.model_validate(dict(
        duration_s=0.6, particle_spacing_m=D0,
        domain=dict(x_min_m=0.0, x_max_m=0.5, z_min_m=0.0, z_max_m=0.5),
        fluid_regions=[dict(box_m=[0.0, 0.1, 0.0, 0.2])],
        walls=[dict(box_m=[-0.06, 0.0, -0.06, 0.5]), dict(box_m=[-0.06, 0.7, -0.06, 0.0])],
        outflows=[dict(name="end", region=dict(box_m=[0.5, 0.8, -0.2, 0.6]))],
        probes=[dict(kind="overtopping", name="q_line", x_m=0.4, crest_z_m=-0.01),
                dict(kind="count", name="n_fluid")],
        probe_interval_s=0.01))
    m = MPSModel(opt)
    n0 = m.n_fluid0
    ledger = []
    while m.t < m.t_end:
        m.step()
        nf = int(np.count_nonzero(m.particles.kind == FLUID))
        ledger.append(nf + m.removed["end"] - n0)
    return m, n0, ledger


def test_particles_leave_over_the_end_and_the_ledger_is_exact(run):
    m, n0, ledger = run
    assert m.removed["end"] > 0, "the surge should have reached the outflow"
    assert all(d == 0 for d in ledger)  # initial - outflow = current, at every step
    ds = m.outputs()["probes.nc"]
    assert ds.attrs["removed_by_outflow_end"] == m.removed["end"]
    assert ds["n_fluid"].values[-1] == n0 - m.removed["end"]
    assert ds.attrs["fluid_particles_final"] == n0 - m.removed["end"]
    assert ds.attrs["fluid_particles_final_time_s"] == m.t


def test_overtopping_volume_counts_every_particle_past_the_line(run):
    m, n0, _ = run
    P = m.particles
    beyond = int(np.count_nonzero((P.kind == FLUID) & (P.x >= 0.4)))
    vol = m.outputs()["probes.nc"]["q_line"]
    assert vol.attrs["units"] == "m3 m-1" and vol.attrs["crest_z_m"] == -0.01
    assert vol.values[-1] == pytest.approx((beyond + m.removed["end"]) * D0**2, rel=1e-12)
    assert np.all(np.diff(vol.values) >= -D0**2 * 5)  # mostly one way


def test_outflow_ledger_series_without_an_inflow(run):
    """probes.nc carries outflow_particles_<name> also when the scene has outflows but no inflow."""
    m, n0, _ = run
    assert m.inflows == []
    ds = m.outputs()["probes.nc"]
    out = ds["outflow_particles_end"].values
    assert out.shape == ds.time.shape and np.all(np.diff(out) >= 0) and 0 < out[-1] <= m.removed["end"]
    assert np.array_equal(ds["n_fluid"].values, n0 - out)  # initial - outflow = current at every sample
