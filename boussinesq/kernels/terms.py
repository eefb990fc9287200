"""Optional source/sink terms, each a kernel adding to the right-hand sides (reta, rP) of interior cells.

Index convention as in ``fv``: arrays carry NG ghost cells (kernels.fv.NG); ``i0`` is the first array index of a region.
"""

import numpy as np
from numba import njit

from .fv import NG


@njit(cache=True)
def add_sponge(eta, P, sig_eta, sig_p, i0, reta, rP):
    """Sponge (linear damping, e.g. Mayer et al. 1998): eta_t += -sig_eta eta, P_t += -sig_p P for the cells
    i0 .. i0+len(sig_p)-1 (sig_eta = 0 for a momentum-only sponge that leaves the mean level free)."""
    for j in range(sig_p.shape[0]):
        i = i0 + j
        reta[i] -= sig_eta[j] * eta[i]
        rP[i] -= sig_p[j] * P[i]


@njit(cache=True)
def add_source(eta, P, h, shape, amp, i0, h_dry, reta, rP):
    """Wei, Kirby & Sun (1999) internal source, eq. (13)/(22): f_i = sum_n amp_n shape_{n,i}, with
    shape_{n,i} = exp(-beta_n (x_i - x_s)^2) and amp_n = D_n sin(omega_n t + phi_n) (ramp included).
    eta_t += f; P_t += (P/H) f (the added mass carries the local velocity, so u is not forced), H = h + eta;
    a cell with H <= h_dry (wet-dry's min_depth_m; 0 without wet-dry) has u = 0, so P_t gets nothing there."""
    nc = shape.shape[0]
    m = shape.shape[1]
    for j in range(m):
        s = 0.0
        for k in range(nc):
            s += amp[k] * shape[k, j]
        i = i0 + j
        reta[i] += s
        H = h[i] + eta[i]
        if H > h_dry:
            rP[i] += s * P[i] / H


@njit(cache=True)
def add_friction(eta, u, h, cf, reta, rP):
    """Quadratic bottom friction: P_t += -cf |u| u (tau_b / rho)."""
    n = eta.shape[0]
    for i in range(NG, n - NG):
        rP[i] -= cf * abs(u[i]) * u[i]


@njit(cache=True)
def kennedy_viscosity(eta, eta_old, dt, h, t, t0, g, delta_b, et_i, et_f, tstar_f, nu):
    """Kennedy et al. (2000) eqs. 11-14: eta_t ~ (eta - eta_old)/dt (explicit, previous step);
    eta_t* = et_f sqrt(gh) if t - t0 >= T*, else et_i sqrt(gh) + (t - t0)/T* (et_f - et_i) sqrt(gh),
    T* = tstar_f sqrt(h/g); B = 1 (eta_t >= 2 eta_t*), eta_t/eta_t* - 1 (eta_t* < eta_t < 2 eta_t*), 0 otherwise;
    nu = B delta_b^2 H eta_t. t0[i] is the start of breaking at cell i (reset to -1 when B = 0).
    The eta_t estimate is capped at 2 sqrt(g H) (a bore of height ~H passing at its celerity): without the cap,
    wetting cells at the shoreline feed back (small dt -> large (eta - eta_old)/dt -> large nu -> small dt).
    Returns max(nu)."""
    n = eta.shape[0]
    numax = 0.0
    for i in range(NG, n - NG):
        c = np.sqrt(g * max(h[i], 0.0))
        H = h[i] + eta[i]
        et = min((eta[i] - eta_old[i]) / dt, 2.0 * np.sqrt(g * max(H, 0.0)))
        if t0[i] < 0.0:
            age = 0.0
        else:
            age = t - t0[i]
        ts = tstar_f * np.sqrt(max(h[i], 1e-12) / g)
        if age >= ts:
            thr = et_f * c
        else:
            thr = et_i * c + age / ts * (et_f - et_i) * c
        if thr <= 0.0:  # land (wet-dry): no breaking model
            B = 0.0
        elif et >= 2.0 * thr:
            B = 1.0
        elif et > thr:
            B = et / thr - 1.0
        else:
            B = 0.0
        if B > 0.0:
            if t0[i] < 0.0:
                t0[i] = t
        else:
            t0[i] = -1.0
        nu[i] = B * delta_b * delta_b * H * et
        if nu[i] > numax:
            numax = nu[i]
    return numax


@njit(cache=True)
def add_eddy_viscosity(eta, u, h, nu, dx, rP):
    """P_t += [nu (H u)_x]_x (Kennedy et al. 2000 eq. 10 times H, conservative): face nu = mean of the cells,
    flux_{i+1/2} = nu_{i+1/2} (H_{i+1} u_{i+1} - H_i u_i)/dx."""
    n = eta.shape[0]
    inv = 1.0 / (dx * dx)
    for i in range(NG, n - NG):
        qm = (h[i - 1] + eta[i - 1]) * u[i - 1]
        q0 = (h[i] + eta[i]) * u[i]
        qp = (h[i + 1] + eta[i + 1]) * u[i + 1]
        nup = 0.5 * (nu[i] + nu[i + 1])
        num = 0.5 * (nu[i] + nu[i - 1])
        rP[i] += (nup * (qp - q0) - num * (q0 - qm)) * inv
