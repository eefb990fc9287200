"""Linear dispersion relations of the far-field equations, and their inversion.

Nwogu (1993), eq. (2.23)-(2.25) with alpha = (z_a/h)^2/2 + z_a/h, written as in Wei & Kirby (1995) eq. (8):

    omega^2 / (g k^2 h) = [1 - (alpha + 1/3) (kh)^2] / [1 - alpha (kh)^2]

For z_a = -0.531 h: alpha = -0.390. Nonlinear shallow water: omega^2 = g k^2 h. Airy: omega^2 = g k tanh(kh).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

G = 9.81
ZA_NWOGU = -0.531  # z_alpha / h  (Nwogu 1993)


def alpha_of(za_over_h: float = ZA_NWOGU) -> float:
    """alpha = (z_a/h)^2 / 2 + z_a/h."""
    return 0.5 * za_over_h**2 + za_over_h


def omega_model(k, h, equations: str = "nwogu", g: float = G):
    """Angular frequency of the continuous model equations for wavenumber k, depth h."""
    k = np.asarray(k, dtype=float)
    kh2 = (k * h) ** 2
    if equations == "nswe":
        return k * np.sqrt(g * h)
    a = alpha_of()
    return k * np.sqrt(g * h * (1.0 - (a + 1.0 / 3.0) * kh2) / (1.0 - a * kh2))


def omega_airy(k, h, g: float = G):
    k = np.asarray(k, dtype=float)
    return np.sqrt(g * k * np.tanh(k * h))


def k_airy(omega: float, h: float, g: float = G) -> float:
    """Airy wavenumber for angular frequency omega (Newton on omega^2 = g k tanh kh)."""
    k = omega**2 / g / np.sqrt(np.tanh(omega**2 * h / g))  # Eckart-type first guess
    for _ in range(50):
        f = g * k * np.tanh(k * h) - omega**2
        df = g * np.tanh(k * h) + g * k * h / np.cosh(k * h) ** 2
        dk = f / df
        k -= dk
        if abs(dk) < 1e-14 * k:
            break
    return float(k)


def k_model(omega: float, h: float, equations: str = "nwogu", g: float = G) -> float:
    """Wavenumber of the model equations for angular frequency omega (root below the Nwogu singularity)."""
    if equations == "nswe":
        return omega / np.sqrt(g * h)
    # for Nwogu's alpha (-0.39) both brackets stay positive: omega_model is monotone in k
    hi = 200.0 / h
    return float(brentq(lambda k: float(omega_model(k, h, equations, g)) - omega, 1e-12, hi, xtol=1e-14))


def k_model_array(omega, h, equations: str = "nwogu", g: float = G) -> np.ndarray:
    """:func:`k_model` for arrays of omega and h (broadcast), in closed form: with K = (kh)^2, W = omega^2 h / g,
    A1 = -(alpha + 1/3), A2 = -alpha, the relation above reads W (1 + A2 K) = K (1 + A1 K), whose positive root is
    K = [-(1 - A2 W) + sqrt((1 - A2 W)^2 + 4 A1 W)] / (2 A1)  (nswe: K = W)."""
    h = np.asarray(h, dtype=float)
    W = np.asarray(omega, dtype=float) ** 2 * h / g
    if equations == "nswe":
        return np.sqrt(W) / h
    a = alpha_of()
    A1, A2 = -(a + 1.0 / 3.0), -a
    b = 1.0 - A2 * W
    K = 2.0 * W / (b + np.sqrt(b * b + 4.0 * A1 * W))  # the root above, rationalised (no cancellation for small W)
    return np.sqrt(K) / h


def phase_speed_error(omega: float, h: float, equations: str = "nwogu", g: float = G) -> float:
    """Relative phase-speed error (c_model - c_airy)/c_airy at angular frequency omega, depth h."""
    ka = k_airy(omega, h, g)
    try:
        km = k_model(omega, h, equations, g)
    except ValueError:
        return float("inf")
    return (omega / km - omega / ka) / (omega / ka)


# kh (Airy) up to which each equation set is treated as valid (phase-speed error vs Airy in brackets)
KH_VALID = {"nwogu": 3.0, "fully_nonlinear": 3.0, "nswe": 0.5}
