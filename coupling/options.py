"""The scene's ``nest:`` sub-schema: how a far-field section drives the near-field wavemaker.

One-way nesting after the seed, §4.1 ("格子法との境界接続"): the near field's moving-wall
wavemaker is driven by the far-field (Boussinesq) solution at a coupling section.  At least the
depth and the depth-averaged velocity are needed (a rigid *piston*, velocity = U(t)); a more
faithful boundary bends the wall layer by layer with the vertical profile u(z, t)
("造波壁を撓らせる", a *flexible* wall).

The stroke history itself is built by :func:`coupling.stroke.build_stroke`; the methods behind
the keys below (ramp, drift correction, smoothing, resampling) are documented there.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

__all__ = ["Nest"]


class Nest(BaseModel):
    """Coupling between the far-field section and the near-field wavemaker (scene key ``nest``)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    section: str = Field(
        description="Name of the far-field coupling section (one of far_field's section names) "
        "whose time series drives the near-field wavemaker.",
        min_length=1,
    )
    wavemaker: Literal["piston", "flexible"] = Field(
        default="flexible",
        description="'piston': rigid wall, velocity = depth-averaged U(t) (flux matching). "
        "'flexible': the wall is split into layers one particle spacing thick, each moving with "
        "the Boussinesq profile u(z_k, t) at the section (seed §4.1).",
    )
    piston_correction: Literal["none", "biesel"] = Field(
        default="none",
        description="Piston only. 'none': V = U (flux matching; in linear theory the piston then makes "
        "F(kh)/kh of the section's wave height, F = Biesel's H/S: 0.943 at kh 1.4, 0.84 at kh 2). "
        "'biesel': U filtered per frequency by kh/F(kh) (k from linear dispersion at the section "
        "depth, gain held above kh = pi), so the piston makes the section's height "
        "(coupling.stroke.biesel_filter).",
    )
    t_start_s: float = Field(
        default=0.0,
        ge=0.0,
        description="Far-field time [s] that becomes near-field t = 0.",
    )
    duration_s: float | None = Field(
        default=None,
        gt=0.0,
        description="Length [s] of the stroke history. None = the near field's duration_s. "
        "t_start_s + duration_s must lie inside the far-field section record.",
    )
    ramp_s: float = Field(
        default=0.0,
        ge=0.0,
        description="Length [s] of the ramp-up applied to the wall velocity from near-field "
        "t = 0 (0 = none). A few wave periods is typical.",
    )
    ramp_shape: Literal["cosine", "tanh"] = Field(
        default="cosine",
        description="Ramp factor r(t) on the wall velocity: 'cosine' r = (1 - cos(pi t/ramp_s))/2 "
        "for t < ramp_s, 1 after; 'tanh' r = tanh(3 t/ramp_s) (0.995 at ramp_s, smooth for all t). "
        "See coupling.stroke.ramp.",
    )
    drift_correction: bool = Field(
        default=True,
        description="Remove the mean mass flux and the slow drift from the wall velocity before "
        "integrating it, so the wall does not walk away: zero-phase 2nd-order Butterworth "
        "high-pass (scipy.signal.sosfiltfilt) of V(t, z_k) with cut-off period drift_period_s, "
        "then X = integral of V dt (trapezoid). Removes the mean flux and infragravity motion "
        "slower than drift_period_s; the mass the far field carries on average is not delivered.",
    )
    drift_period_s: float | None = Field(
        default=None,
        gt=0.0,
        description="Cut-off period [s] of the drift-correction high-pass. None = 8 x the far field's "
        "wave period (regular), tp_s (irregular) or the record's peak period (time_series) "
        "(coupling.pipeline.drift_period). The far field must run on by it after the stroke window.",
    )
    layer_smoothing: int = Field(
        default=1,
        ge=1,
        description="Width, in layers, of a centred running mean of the layer velocities over z "
        "(flexible wall; 1 = no smoothing; even values are rounded up to the next odd). "
        "Damps layer-to-layer jumps that would shear the wall particles.",
    )
    resample_dt_s: float | None = Field(
        default=None,
        gt=0.0,
        description="Sampling interval [s] of stroke.nc (the MPS interpolates it linearly in "
        "time). None = T_p/200 (T_p = peak period of eta at the section), but never coarser "
        "than the section's own sampling: linear interpolation of a sinusoid sampled at T/200 "
        "errs by at most (pi/200)^2/2 = 1.2e-4 of its amplitude, well below the MPS step error.",
    )
    absorption: bool = Field(
        default=False,
        description="Active absorption at the wall: the near field adds the linear long-wave "
        "correction u_corr = -(eta_measured - eta_target) sqrt(g/h) to the wall velocity (a surplus "
        "of water at the face pulls the paddle back; mps/wavemaker.py), with eta_target from stroke.nc.",
    )

    @model_validator(mode="after")
    def _correction_needs_piston(self) -> "Nest":
        if self.piston_correction != "none" and self.wavemaker != "piston":
            raise ValueError(f"piston_correction: '{self.piston_correction}' applies to wavemaker: piston only "
                             f"(wavemaker is '{self.wavemaker}')")
        return self

    @field_validator("section")
    @classmethod
    def _section_not_blank(cls, v: str) -> str:
        if not v.strip():
            raise ValueError("must name a far-field section")
        return v

    def window_s(self, near_field_duration_s: float) -> tuple[float, float]:
        """Far-field time window [t0, t1] [s] the stroke needs for a near field running
        ``near_field_duration_s``; raises ValueError if ``duration_s`` is shorter."""
        dur = self.duration_s if self.duration_s is not None else float(near_field_duration_s)
        if dur < near_field_duration_s:
            raise ValueError(
                f"nest.duration_s: {dur:g} s is shorter than near_field.duration_s "
                f"({near_field_duration_s:g} s)"
            )
        return self.t_start_s, self.t_start_s + dur
