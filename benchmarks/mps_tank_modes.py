"""First sloshing mode of a closed MPS tank of any length and depth: frequency and damping against linear theory,
and the velocity noise of still water.  A study tool (nothing asserted), beside benchmarks/mps_standing_wave_study.py,
whose tank is fixed to the test's 1 m x 0.3 m.

    python benchmarks/mps_tank_modes.py mode L_M H_M D0_M A_M [--periods 3] [--settle S] [--set KEY=VALUE ...]
    python benchmarks/mps_tank_modes.py still [--length 1.0] [--depth 0.3] [--d0 0.02] [--duration 4] [--set ...]
    python benchmarks/mps_tank_modes.py split L_M H_M D0_M A_M [--periods 3] [--set ...]

``mode``: still water h deep in a tank L long (walls both sides and below, default numerics), optionally held
still for ``--settle`` s, then given the linear first mode's velocity field at eta = 0 (amplitude a):
u = -s sin(kx) cosh(kz), w = s cos(kx) sinh(kz), s = a omega / sinh(kh), k = pi / L.  The mode amplitude
A(t) = sum u_i phi_i / sum phi_i^2 (phi = sin(kx) cosh(kz)) is fitted over the whole record with
A = exp(-sigma t) (c cos(w t) + d sin(w t)) + e (scipy curve_fit from w = omega_lin); the line gives w/omega_lin and
the amplitude ratio per period exp(-2 pi sigma / w).  ``still``: no wave; the rms fluid speed of the top three
rows, the interior and the bottom five rows every second (the noise the scheme keeps in still water).
``split``: the same mode, and every quarter period the kinetic energy of the fitted first mode and of the rest of
the velocity field, against a still twin (same tank, no wave).

Where the mode's energy goes (2026-12-22, ``split 2.0 0.3 0.02 0.03``, defaults, one thread): the mode's kinetic
energy at its velocity peaks falls 9.98 -> 9.08 -> 8.30 -> 7.60 -> 6.78 -> 6.30 (unit masses, half periods 0.5-3
T: ~0.91 per period in amplitude, ``mode`` fits 0.926), while the rest of the velocity field grows from 0.74 to
1.5-1.96 in the wave run against 0.36-0.79 in the still twin: about 1.2 of the ~3.7 lost reappears as incoherent
kinetic energy (its potential part not counted).  The total mechanical energy of the wave run (scripted budget around
explicit.predict, gradient.correct and shifting.shift) is +0.17 / +0.07 / +0.03 of the wave's energy after 1 / 2 / 3
periods: the scheme does not dissipate the wave, it scatters it into particle-scale motion, which shifting then
evens out (shifting moves the particles up by +0.97 of the wave's energy in potential energy per period, the
pressure stage takes it back; without shifting the total grows by +1.73 over 3 periods and the mode keeps 0.893 per
period).  Not gravity-wave nonlinearity: the loss per period does not depend on the amplitude (below).  Shifting's
strength is not it either: coefficient 0.5 / 2 (default) 0.922 / 0.926 per period; collisions off 0.926.
A wider kernel scatters less (same day, ``mode 2.0 0.3 0.02 0.03 --set numerics.re_density=R --set
numerics.re_laplacian=R``, one thread): R 3.1 (default) 0.926 / 0.938 / 0.919 per period at dt_max 1 / 0.99 / 1.01 ms,
w/omega_lin 1.014-1.018; R 3.3 0.952; R 3.5 0.971 / 0.969 / 0.971, w/omega_lin 1.006-1.009; R 3.7 0.957; R 4.0 0.931
(3.5 adds the lattice's (3, 1) shell, 8 more neighbours).  Not adopted: at R 3.5 the hydrostatic tank
(benchmarks/mps_standing_wave_study.py --hydrostatic) reads p/rho g h 0.9717 (std 0.0030), outside the 2 % target
(0.9817 at 3.1), with surface_beta 0.93 / 0.95 0.9710 / 0.9717 (and the wave back to 0.945 / 0.940), and the 1 m
standing wave of that script keeps 0.957 per period (0.970-0.976 at 3.1); the Laplacian alone at 3.5 (density and
gradient at 3.1) gains nothing (0.925) and makes the tank noisy (std 0.039).  The gain comes with the gradient and
density radius.  Where the hydrostatic deficit sits (cases/hydrostatic_tank.yaml, h/d0 50, rows averaged over
1.0-1.5 s, /tmp script): p/(rho g) is 0.0032 m on the second row at 3.5 against 0.0091 m at 3.1 (hydrostatic
0.015 m below the water line), the top particle settles to z = 0.4929 m against 0.4942 m (0.495 m at the start),
and at the floor the column reads 0.67 d0 below rho g h against 0.39 d0: p follows the top particle's actual height,
so the wider kernel both lowers the second row's pressure (presumably as its Laplacian sees more of the empty
side) and lets the column settle (but see the evening's study below: the settling is a packing of the whole column).  The probe's radius (r_e by default) is not it: with the same 0.021 / 0.031 /
0.035 m radius the floor reads 0.9771 / 0.9739 / 0.9718 at 3.5 against 0.9836 / 0.9814 / 0.9809 at 3.1.  Not surface_beta, and
not simply the density term (mixed_gamma 0 at 3.5: tank 0.9736, and the wave back to 0.936); its target is, see below.  What r_e 3.5 would buy (same day, one thread,
``benchmarks/mps_standing_wave_study.py --set numerics.re_density=3.5 --set numerics.re_laplacian=3.5``): the CI
nest (flexible wall) 0.963 / 1.027 of the far field at 1 L / 2 L (defaults 0.906 / 0.952; mean level -3.3 / -2.3
mm), the dam-break front 0.176 / 0.156 (0.183 / 0.168).

What the r_e 3.5 gain is made of (2026-12-22 evening, one thread each, a /tmp worktree whose model.py took
environment switches: nothing of it is in mps/).  Hydrostatic tank (cases/hydrostatic_tank.yaml, 2 s, bottom probe
at its default radius r_e) with fluid particles counted in 4 cm slabs of 0.05 < x < 0.25 m (80 on the lattice), and
``mode 2.0 0.3 0.02 0.03`` (ratio per period, w/omega_lin):
  3.1 everywhere (default): slabs 79-82, top slab 46; tank 0.9816; wave 0.919-0.938, 1.014-1.018
  3.5 everywhere: slabs 80-84 (82 typical), top slab 34: the shifted column packs ~1.5 % closer than the lattice,
    0.3-0.4 d0 of water height lost at h/d0 50 (gauge eta -0.47 d0 against -0.19 d0); tank 0.9717; wave 0.971, 1.006
  3.5, shifting off: top slab 38, tank 0.9714; 3.5, mixed_gamma 0: top slab 40, tank 0.9736 (wave 0.936 earlier)
  3.5, the free-surface flag from the 3.1 kernel (n < beta n0 with 3.1's n and n0): tank 0.9713; wave 0.962, 1.009
  3.5, the source's density term n^k from the 3.1 kernel (scaled to the 3.5 lattice n0): top slab 46, tank 0.9792
    (std 0.0048); wave 0.943, 1.016
  3.5, that density term's n^k times 1.007 (i.e. its target n0 / 1.007): top slab 50, tank 0.9813 (std 0.0033);
    wave 0.950, 1.009; times 1.015: the column swells (eta +0.31 d0) and rings (tank std 0.162); wave 0.960
  density 3.1, gradient and Laplacian 3.5: tank 0.9807; wave 0.949, 1.023; with the divergence at 3.5 too 0.9809 /
    0.932; with shifting at 3.5 too 0.9800 / 0.938 (single runs: +-0.01 of scatter)
So at 3.5 the density term's lattice target compacts the shifted packing (the 3.5 lattice has no neighbour between
3.16 and 3.61 d0, so a disordered packing at the lattice's area reads a different n than the lattice), and that volume
loss comes with half the wave gain: without it the mode keeps 0.943-0.950 per period against 0.926-0.938 at 3.1, a
gain of about one realisation's scatter.  A calibrated target (n0 / 1.007) would be a fitted constant for one kernel
radius and one shifting strength, so r_e 3.5 stays an option and nothing of this went into mps/.
Two more script-level leads, same evening and measure (``mode 2.0 0.3 0.02 0.03``, one thread; this realisation of
the defaults 0.926, w/omega_lin 1.018): a hysteresis on the free-surface flag (once free, a particle stays free
until n* > 0.99 n0) cuts the flag switches from 2.19 to 0.26 per step and gives 0.938 (1.011), and in ``still``
the top rows' rms speed stays 0.04-0.06 m/s as without it: the switches feed neither the loss nor the jitter.  The
repulsion of the corrected gradient against a constant background instead of the local pressure range (p_hat_i =
p_i - P_b, P_b = 0.3 / 1 / 3 rho g d0; 3 also as min(p_hat_i, p_i - P_b)): 0.932 / 0.928 / 0.869 (0.868).

Measured 2026-12-18 (one thread, two runs at a time; defaults; "x / y" = dt_max 1.0 / 0.99 ms, i.e. two
realisations):
  L 2 m, h 0.3 m (kh 0.47), d0 0.02 m (h/d0 15), amplitude a / d0 = 0.25: 0.919 / 0.566 per period; 0.375: 0.645;
  0.5: 0.804 / 0.774 (0.800 at 1.01 ms; 0.833 after 2 s of settling); 0.75: 0.923; 1.0: 0.929 (0.938 settled);
  1.5: 0.931 / 0.932 (0.942 at 1.01 ms); 2.0: 0.932.  So two regimes: below a ~ 0.75 d0 (H < 1.5 d0) an
  amplitude-independent loss (the velocity amplitude falls by ~0.005 m/s per half period whatever a) dominates and
  single runs scatter widely; above a ~ d0 the loss is linear, ~6.5 % per period at kh 0.47.
  The same long wave at a = 1.5 d0: dt_max 0.5 / 2 ms 0.935 / 0.916; mixed_gamma 0 / 0.03 0.917 / 0.931;
  corrected_stabiliser 0.25 / 0.5 / 1.5: 0.935, 0.944 / 0.944, 0.946, 0.942 / 0.921 (s = 1 default: 0.931, 0.932,
  0.942); surface_beta 0.8 0.917; clamp_negative false 0.928; shifting null 0.893; viscosity false 0.927 / 0.916.
  corrected_eigen_floor 0.25 / 0.75 / 1.0: 0.938 / 0.883 / 0.861 (w/omega_lin 1.017 / 1.020 / 1.065), gradient
  standard 0.828 (1.069): the less the corrective matrix may amplify at the cut neighbourhoods of the surface, the
  more the wave is damped and the faster it runs -- the surface gradient is where both errors live, but below the
  default floor 0.5 nothing more is gained.  A script-level PPE variant that counts the empty part of a near-surface
  particle's Laplacian neighbourhood as p = 0 on the diagonal (a ghost Dirichlet beyond the top row, instead of the
  zero flux that the missing neighbours imply): 0.938, w/omega_lin 1.021 (and 0.972, 1.023 at kh 0.94 against
  0.965, 1.023), still water as before -- not the cause either; not kept.
  The small-amplitude loss and the clamp of negative pressures (a = d0/2, dt_max 0.97 / 0.98 / 0.99 / 1.0 / 1.01 /
  1.02 / 1.03 ms, i.e. realisations): defaults 0.800 / 0.773 / 0.774 / 0.804 / 0.800 / 0.848 / 0.773 (mean 0.796,
  sd 0.027); ``--set pressure.clamp_negative=false`` 0.905 / 0.839 / 0.866 / 0.829 / - / 0.880 / 0.876 (mean 0.866,
  sd 0.028) -- 0.07 less loss per period, ~4.5 standard errors: the clamp, a rectifier on the small pressures of
  the surface rows, feeds the amplitude-independent loss (at a = 1.5 d0 it changes nothing: 0.928).  First
  probes with the clamp off (one run each): standing wave of benchmarks/mps_standing_wave_study.py R 0.993 over 3
  periods (0.981), T/T_lin 0.979; ``--biesel 2 15`` 0.949 (0.928); ``--dam-break`` through, front 0.183 / 0.161
  (0.168 / 0.157); ``--dam-break-wall`` through, max 6.28 m/s, P1 mean 0.342 (0.364); cases/harbour.yaml
  (``flume-nest sweep cases/harbour.yaml --out D --vary near_field.pressure.clamp_negative=false`` + ``flume-nest
  report D/m000 --freeboard 1.5``) through, q_crest 9.4e-2 m3/s/m (95 % 4.7e-2 ... 1.5e-1; 0.47 of EurOtop, 0.77
  of Goda; defaults 8.75e-2); ``--dam-break --set numerics.courant=`` 0.19 / 0.195 / 0.20 / 0.205 / 0.21 all
  through, front 0.183 / 0.186 / 0.183 / 0.189 / 0.179 (defaults 0.162-0.172); cases/goda_vertical_wall.yaml (sweep
  as above, ``report --freeboard 0.025 --skip 4.8``) through, q_crest 7.0e-3 m3/s/m, 1.33 of EurOtop, 1.76 of Goda
  (7.25e-3, 1.37, 1.82).  Adopted as the default on 2026-12-19 after the CI nest (five realisations per
  setting: no difference beyond the scatter), the weir, inflow, low-crest and absorption tests (mps/README.md "Why no
  clamp"); every "defaults" in this docstring before that line had the clamp on.
  The fast wave at kh 1.88 (2026-12-19, clamp off; ``mode 0.501 0.3 0.02 0.02 [--set ...]``, 3 periods, 3-9 s
  each; the tank is 25 spacings long and its walls act at 0 and 0.50 m, so the 0.2 % length offset is not it):
  defaults w/omega_lin 1.044, ratio 0.934 per period; eigen floor 0.25 / 0.1 1.041 / 1.041 (0.874); stabiliser
  s 0.5 1.039 (0.939); surface_beta 0.93 / 0.99 1.047 / 1.049 (0.859 / 0.957); mixed_gamma 0 1.053 (0.931);
  shifting null 1.049; collision null 1.044; viscosity false 1.047 (0.905); re_density 2.1 1.045 (0.855); standard
  gradient 1.105 (0.719) -- no option removes the 4-5 %.  dt_max (the celerity bound, 0.2 d0 / sqrt(g h) = 2.33
  ms, does not bind below it): 0.25 / 0.5 / 1 / 1.5 / 2 / 2.1 ms 1.128 / 1.030 / 1.044 / 1.035 / 1.050 / 1.039
  (ratio 0.623 / 0.913 / 0.934 / 0.960 / 0.969 / 0.947): a step well below the celerity bound is noisier (0.25 ms
  with mixed_gamma 0 / 0.000115 / 0.00107: 1.038 / 1.092 / 1.022, ratio 0.847 / 0.894 / 0.745 -- not the gamma
  term alone: every projection of the disordered lattice's divergence error adds noise, and a smaller step makes
  more of them), so this tank at dt_max 1 ms (and the damping numbers above) is pessimistic against the
  production cases, which run at the celerity bound.  Resolution (dt_max = d0 / 10 m/s): d0 0.04 / 0.02 / 0.01
  w/omega_lin 0.978 / 1.050 (1.039 at 2.1 ms) / 1.027 (1.030 at 1.05 ms; ratio 0.78-0.83 / 0.947-0.969 /
  0.948-0.984): from h/d0 15 to 30
  the excess falls by ~1.6x, like kh 0.47's 1.7 % -> 1.2 %.  The dispersion error is the scheme's, converging
  slowly; its cause is not isolated.  Options 2026-12-19 (dt_max 2 ms): re_laplacian 4.0 1.040; re_density 2.5
  1.032 (0.890); both 4.0 1.036 (0.980); pressure_stage_theta 1 1.036 -- within the +-0.007 of a realisation.
  Two script-level experiments, not kept: (1) the PPE Laplacian made exact for the hydrostatic field on cut
  neighbourhoods (b_i -= rho g sum_j a_ij (z_i - z_j)): 1.042 (0.928) against 1.050 (0.969), and still water's
  top rows jitter more (0.059-0.066 against 0.040-0.044 m/s); (2) the gradient of a free-surface particle taken
  as the least-squares slope of its non-surface fluid neighbours (its own Dirichlet p = 0 left out): particles
  leave through the top within 0.15-0.18 s -- the own p_i = 0 in (p_j - p_i) is what ties a surface particle
  to the water below (it is the free surface's restoring force in this scheme), so any surface-gradient change
  has to keep it.  In still water at t = 0.02 s the default gradient gives the surface rows 0.75-0.96 of rho g
  (two rows flagged free at h/d0 15: z = 0.27 and 0.29 m; after 0.5 s only the top row, n/n0 0.65-0.96, the second
  row sits at 0.975-1.001).  surface_beta, five realisations each (dt_max 1.96-2.04 ms): 0.93 / 0.95 / 0.97 /
  0.98 / 0.99: w/omega_lin 1.048 / 1.044 / 1.045 / 1.041 / 1.042 (sd 0.001-0.007), ratio 0.924 / 0.935 / 0.945 /
  0.961 / 0.954 (sd 0.02-0.05) -- no effect beyond the scatter; still water's top rows at 2-4 s 0.083-0.087 /
  0.049-0.057 / 0.040-0.044 / - / 0.039-0.054 m/s: 0.97 is the quietest.  Gravity halved / doubled
  (``--set fluid.gravity_m_s2=``, dt_max 2 / 1.98 ms): w / (omega_lin sqrt(g / 9.81)) 1.039 / 1.037 and 1.033 /
  1.033 -- the excess scales with sqrt(g), so it is a dispersion (geometry) error, not a stiffness added to
  gravity's (a lattice spring would weigh more at low g).  Repulsion s 0.25 / 0.5 / 1.5 (three realisations
  each): 1.044 / 1.035 / 1.040 (s 1: 1.045) -- not the p_hat term either.
  2026-12-19 (second session), four realisations each (dt_max 1.96-2.04 ms unless said), script-level, not kept:
  (1) surface_beta below the second row's lattice n/n0 = 0.918 (r_e 3.1; at 0.97 both top rows of the perfect
  lattice start as Dirichlet): 0.90 1.040 (one run), 0.85 1.038-1.052 (ratio 0.76-0.82), 0.75 1.060-1.090 (ratio
  0.59-0.63) against 0.97's 1.033-1.049 (0.89-0.98): no gain in frequency, more damping; (2) the mixed source's
  divergence with the corrective matrix C_i of the gradient (first-order consistent on cut neighbourhoods):
  1.032-1.046 (mean 1.041, ratio 0.946-0.970) against 1.033-1.048 (1.044, 0.891-0.982); at kh 0.47, a = 1.5 d0,
  dt_max 0.97-1.03 ms: ratio 0.924-0.942 (mean 0.937) against 0.925-0.957 (0.935); (3) the PPE Laplacian made
  first-order consistent on every fluid row (b_ij = c [w_ij - a_ij (C_i m_i).r_ij / n0], m_i = sum_j w_ij r_ij;
  non-symmetric, direct solve): 1.036-1.045 (1.041) against the same direct solve's 1.033-1.049 (1.044).  None
  moves the frequency beyond the scatter.  A truncation check on the perfect half-lattice (r_e 3.1, floor 0.5):
  the corrected gradient of cos(kx) e^(kz) at the surface row is 0.95 (vertical, at a crest) / 0.96 (horizontal,
  at a node) of the exact value at k d0 = 0.125, 0.98 / 0.99 one row down, exact below (the cut neighbourhood's
  Hessian term, ~0.4 k d0): it *weakens* the dynamic restoring force (a slower wave), so the fast error sits
  elsewhere and this one hides part of it.  A twin experiment (two runs, one with a first mode of amplitude
  0.05 d0 added, response = the difference) does not isolate the linear response: the twins decorrelate within
  about one period (fit residual 0.34-0.42).
  At d0 0.01 m (h/d0 30): a = 1.5 / 3 d0 0.950 / 0.945, w/omega_lin 1.012 / 1.013 (1.014-1.027 at h/d0 15):
  the linear loss falls slowly with d0 (6.5 -> 5 % per period) and no option tried removes it.
  Frequency at h/d0 15 (d0 0.02 m, a 0.01 m, one run each): w/omega_lin 1.017 / 1.025 / 1.029 / 1.035 / 1.059 /
  1.040 at kh 0.47 / 0.63 / 0.94 / 1.57 / 1.88 / 3.14 (L x h 2 x 0.3, 1 x 0.2, 1 x 0.3, 1 x 0.5, 0.5 x 0.3, 0.6 x
  0.6 m): the MPS wave is 2-6 % fast at this resolution, as the nest's 19-gauge phase fit says (3.7 %).
  ``still`` (L 1 m, h 0.3 m, d0 0.02 m, 4 s): rms speed top three rows / interior / bottom five at 2-4 s: defaults
  0.057-0.069 / 0.014-0.018 / 0.009-0.014 m/s (0.13-0.16 sqrt(g d0) at the surface); shifting null 0.099-0.121 /
  0.038-0.051; surface_beta 0.8 0.036-0.043; clamp_negative false 0.040-0.044; corrected_stabiliser 0 0.31-0.36;
  2: 0.074-0.081; gradient standard 0.092-0.111; viscosity false, dt_max 0.5 ms, tolerance 1e-9, mixed_gamma 0 /
  0.03, eigen floor 0.25 / 1, shifting coefficient 1 / 4, r_e 2.6 all within 0.040-0.125; repulsion s 0.5
  0.056-0.074.  The surface rows of still water keep a jitter of ~0.15 sqrt(g d0): a wave whose orbital speed is
  not well above it (H of a spacing or two) loses a fixed amount per period to it, which is why the Biesel runs at
  H = 1-2 d0 scatter by +-10 % (tests/validation/test_mps_piston_biesel.py).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import yaml
from scipy.optimize import curve_fit

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from coupling.sweep import set_dotted  # noqa: E402
from mps.kernels.kinds import FLUID  # noqa: E402
from mps.model import MPSModel  # noqa: E402
from mps.options import NearField  # noqa: E402
from tests.validation.test_mps_standing_wave import mode_amplitude  # noqa: E402

G = 9.81


def tank(length: float, depth: float, d0: float, duration: float, sets: list[str]) -> NearField:
    top = 2 * depth + 0.1
    d = {"duration_s": duration, "particle_spacing_m": d0,
         "domain": {"x_min_m": 0.0, "x_max_m": length, "z_min_m": 0.0, "z_max_m": top},
         "fluid_regions": [{"box_m": [0.0, length, 0.0, depth]}],
         "walls": [{"box_m": [-0.1, 0.0, -0.1, top]}, {"box_m": [length, length + 0.1, -0.1, top]},
                   {"box_m": [-0.1, length + 0.1, -0.1, 0.0]}],
         "probes": [{"kind": "count", "name": "n_fluid"}]}
    for s in sets:
        key, _, val = s.partition("=")
        set_dotted(d, key, yaml.safe_load(val), f"--set {s}")
    return NearField.model_validate(d)


def first_mode(length, depth):
    """(k, omega) of the tank's first sloshing mode in linear theory."""
    k = np.pi / length
    return k, np.sqrt(G * k * np.tanh(k * depth))


def add_mode_velocity(m, k, omega, depth, a) -> None:
    """Give the fluid the linear first mode's velocity field at eta = 0, amplitude a (module docstring)."""
    P = m.particles
    f = P.kind == FLUID
    s = a * omega / np.sinh(k * depth)
    P.vx[f] += -s * np.sin(k * P.x[f]) * np.cosh(k * P.z[f])
    P.vz[f] += s * np.cos(k * P.x[f]) * np.sinh(k * P.z[f])


def run_mode(length, depth, d0, a, periods, settle, sets) -> str:
    k, omega = first_mode(length, depth)
    m = MPSModel(tank(length, depth, d0, periods * 2 * np.pi / omega + settle, sets))
    c = time.perf_counter()
    while m.t < settle:
        m.step()
    add_mode_velocity(m, k, omega, depth, a)
    t, amp = [], []
    while m.t < m.t_end:
        m.step()
        t.append(m.t - settle)
        amp.append(mode_amplitude(m.particles, k))
    t, amp = np.array(t), np.array(amp)

    def model(t, w, sig, cc, dd, e):
        return np.exp(-sig * t) * (cc * np.cos(w * t) + dd * np.sin(w * t)) + e

    p, _ = curve_fit(model, t, amp, p0=[omega, 0.05, amp[0], 0.0, 0.0])
    return (f"mode L={length} h={depth} d0={d0} a={a} kh={k * depth:.3f} settle={settle} {' '.join(sets)} | "
            f"w/omega_lin {p[0] / omega:.4f} | ratio/period {np.exp(-2 * np.pi * p[1] / p[0]):.3f} | "
            f"steps {m.step_count} | wall {time.perf_counter() - c:.0f} s")


def run_still(length, depth, d0, duration, sets) -> str:
    m = MPSModel(tank(length, depth, d0, duration, sets))
    out = []
    nxt = 1.0
    while m.t < m.t_end:
        m.step()
        if m.t >= nxt:
            P = m.particles
            f = P.kind == FLUID
            z = P.z[f]
            v2 = P.vx[f] ** 2 + P.vz[f] ** 2
            top = z.max()
            rms = [np.sqrt(v2[sel].mean()) for sel in
                   (z > top - 3 * d0, (z <= top - 3 * d0) & (z >= 5 * d0), z < 5 * d0)]
            out.append(f"t={m.t:.1f}: top3 {rms[0]:.4f} mid {rms[1]:.4f} bot5 {rms[2]:.4f}")
            nxt += 1.0
    return f"still L={length} h={depth} d0={d0} {' '.join(sets) or 'defaults'} | " + " | ".join(out)


def _kinetic_split(m, k):
    """(KE of the first mode's velocity field fitted by least squares, KE of the rest), unit masses."""
    P = m.particles
    f = P.kind == FLUID
    x, z, u, w = P.x[f], P.z[f], P.vx[f], P.vz[f]
    bu, bw = -np.sin(k * x) * np.cosh(k * z), np.cos(k * x) * np.sinh(k * z)
    c = (u @ bu + w @ bw) / (bu @ bu + bw @ bw)
    return 0.5 * c * c * (bu @ bu + bw @ bw), 0.5 * np.sum((u - c * bu) ** 2 + (w - c * bw) ** 2)


def run_split(length, depth, d0, a, periods, sets) -> str:
    """Where the mode's energy goes: every quarter period the kinetic energy of the fitted first mode and of the
    rest of the velocity field, in the wave run and in a still twin (same tank, no wave)."""
    k, omega = first_mode(length, depth)
    T = 2 * np.pi / omega
    rows = []
    for amp in (a, 0.0):
        m = MPSModel(tank(length, depth, d0, periods * T, sets))
        add_mode_velocity(m, k, omega, depth, amp)
        out, nxt = [], 0.25 * T
        while m.t < m.t_end:
            m.step()
            if m.t >= nxt:
                out.append(_kinetic_split(m, k))
                nxt += 0.25 * T
        rows.append(out)
    lines = [f"split L={length} h={depth} d0={d0} a={a} {' '.join(sets) or 'defaults'}: t/T, KE mode, KE rest "
             f"(wave run), KE rest (still twin), unit masses"]
    for q, ((km, kr), (_, ks)) in enumerate(zip(*rows)):
        lines.append(f"  {0.25 * (q + 1):.2f}  {km:8.4f}  {kr:8.4f}  {ks:8.4f}")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    mo = sub.add_parser("mode")
    for name in ("length", "depth", "d0", "amplitude"):
        mo.add_argument(name, type=float)
    mo.add_argument("--periods", type=int, default=3)
    mo.add_argument("--settle", type=float, default=0.0)
    sp_ = sub.add_parser("split")
    for name in ("length", "depth", "d0", "amplitude"):
        sp_.add_argument(name, type=float)
    sp_.add_argument("--periods", type=int, default=3)
    st = sub.add_parser("still")
    st.add_argument("--length", type=float, default=1.0)
    st.add_argument("--depth", type=float, default=0.3)
    st.add_argument("--d0", type=float, default=0.02)
    st.add_argument("--duration", type=float, default=4.0)
    for p in (mo, sp_, st):
        p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="near_field override")
    a = ap.parse_args(argv)
    if a.cmd == "mode":
        print(run_mode(a.length, a.depth, a.d0, a.amplitude, a.periods, a.settle, a.set), flush=True)
    elif a.cmd == "split":
        print(run_split(a.length, a.depth, a.d0, a.amplitude, a.periods, a.set), flush=True)
    else:
        print(run_still(a.length, a.depth, a.d0, a.duration, a.set), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
