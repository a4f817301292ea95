"""Bottom friction of random waves in SWAN's form
``S_fric(f) = -C_b sigma^2 / (g^2 sinh^2(k h)) E(f)``, and the laminar damping by the bed and
the side walls of a laboratory flume (Hunt 1952).

References
----------
Hasselmann, K. et al. (1973) Measurements of wind-wave growth and swell decay during the JONSWAP
project. Dtsch. Hydrogr. Z. A8(12) (``C_b = 0.038 m2 s-3``; Bouws & Komen 1983 for swell).
Madsen, O.S., Poon, Y.-K. & Graber, H.C. (1988) Spectral wave attenuation by bottom friction:
theory. Proc. 21st Int. Conf. Coastal Eng., ASCE, 492-504.
SWAN team (2023) SWAN scientific and technical documentation, §2.3.4 (bottom friction).
Hunt, J.N. (1952) Viscous damping of waves over an inclined bed in a channel of finite width.
La Houille Blanche 7(6), 836-842.
"""
from __future__ import annotations

import math

import numpy as np

from blade.constants import GRAVITY, NU_WATER, RHO_SEAWATER
from blade.wavetheory import wavenumber

from .._kernel import madsen_fw
from ..waves import frequency_weights

CF_JONSWAP = 0.038  # m2 s-3

__all__ = ["CF_JONSWAP", "inverse_sinh_squared", "bottom_orbital_velocity",
           "bottom_excursion", "madsen_friction_factor", "friction_jonswap", "friction_madsen",
           "flume_damping_hunt1952", "friction_flume_hunt1952"]


def inverse_sinh_squared(kh):
    """``1 / sinh^2(kh)`` without overflow: ``4 e^{-2kh} / (1 - e^{-2kh})^2``."""
    kh = np.asarray(kh, float)
    e2 = np.exp(-2.0 * kh)
    return 4.0 * e2 / (-np.expm1(-2.0 * kh)) ** 2


def bottom_orbital_velocity(freq, efth, depth, g=GRAVITY):
    """Root-mean-square near-bed orbital velocity ``U_rms = sqrt(int sigma^2 / sinh^2(kh) E df)``
    [m s-1] (SWAN's ``U_rms``)."""
    f = np.asarray(freq, float)
    sigma = 2 * np.pi * f
    k = np.asarray(wavenumber(sigma, depth, g))
    return math.sqrt(float(np.sum(frequency_weights(f) * sigma**2 * inverse_sinh_squared(k * depth)
                                  * np.asarray(efth, float))))


def bottom_excursion(freq, efth, depth, g=GRAVITY):
    """Near-bed excursion amplitude ``a_b = sqrt(2 int E / sinh^2(kh) df)`` [m] (SWAN)."""
    f = np.asarray(freq, float)
    k = np.asarray(wavenumber(2 * np.pi * f, depth, g))
    return math.sqrt(2.0 * float(np.sum(frequency_weights(f) * inverse_sinh_squared(k * depth)
                                        * np.asarray(efth, float))))


def madsen_friction_factor(excursion, roughness):
    """Wave friction factor ``f_w`` of Madsen et al. (1988) [-].

    ``1 / (4 sqrt(f_w)) + log10(1 / (4 sqrt(f_w))) = m_f + log10(a_b / K_N)``, ``m_f = -0.08``;
    ``f_w = 0.3`` for ``a_b / K_N < 1.57`` (Jonsson 1966). Solved by Newton in
    ``y = 1 / (4 sqrt f_w)`` (monotone, converges from ``y0 = max(rhs, 1)``).

    Parameters
    ----------
    excursion : float
        Near-bed excursion amplitude ``a_b`` [m].
    roughness : float
        Nikuradse roughness ``K_N`` [m] (SWAN default 0.05 m).
    """
    ab, kn = float(excursion), float(roughness)
    if not (kn > 0):
        raise ValueError(f"roughness = {roughness!r} m: must be > 0")
    # one implementation: the transect kernel's, which the integrator calls per node
    return float(madsen_fw(ab, kn))


def friction_jonswap(freq, efth, depth, cf=CF_JONSWAP, rho=RHO_SEAWATER, g=GRAVITY):
    """JONSWAP bottom friction ``D(f) = rho g C_b sigma^2 / (g^2 sinh^2 kh) E(f)`` [W m-2 Hz-1]
    with constant ``C_b = cf`` [m2 s-3] (0.038, Hasselmann et al. 1973)."""
    f = np.asarray(freq, float)
    sigma = 2 * np.pi * f
    k = np.asarray(wavenumber(sigma, depth, g))
    return rho * g * cf * sigma**2 / g**2 * inverse_sinh_squared(k * depth) * np.asarray(efth, float)


def friction_madsen(freq, efth, depth, roughness=0.05, rho=RHO_SEAWATER, g=GRAVITY):
    """Madsen et al. (1988) bottom friction: as :func:`friction_jonswap` with
    ``C_b = f_w g U_rms / sqrt(2)``, ``f_w`` from :func:`madsen_friction_factor` at the excursion
    :func:`bottom_excursion` and roughness ``K_N`` [m]. Returns ``D(f)`` [W m-2 Hz-1]."""
    urms = bottom_orbital_velocity(freq, efth, depth, g)
    fw = madsen_friction_factor(bottom_excursion(freq, efth, depth, g), roughness)
    return friction_jonswap(freq, efth, depth, cf=fw * g * urms / math.sqrt(2.0), rho=rho, g=g)


def flume_damping_hunt1952(freq, depth, width, nu=NU_WATER, g=GRAVITY):
    """Amplitude decay rate ``k_i`` [m-1] of linear waves in a flume from the laminar (Stokes)
    boundary layers on its bed and side walls, ``a(x) = a_0 exp(-k_i x)`` (Hunt 1952):

    ``k_i = (2 k / b) sqrt(nu / (2 sigma)) (k b + sinh 2kh) / (2 k h + sinh 2kh)``.

    It follows from the mean dissipation ``rho U^2 sqrt(nu sigma / 8)`` per unit area of a
    laminar Stokes layer under a tangential velocity amplitude ``U``, summed over the bed
    (``u`` at the bed) and both walls (``u`` and ``w`` over the depth), against the energy flux
    ``E c_g b``. The bed term alone is the classical laminar bottom damping.

    Parameters
    ----------
    freq : float or array_like
        Frequency [Hz].
    depth : float
        Water depth ``h`` [m].
    width : float
        Flume width ``b`` [m] (``inf``: the bed alone).
    nu : float
        Kinematic viscosity [m2 s-1] (default :data:`blade.constants.NU_WATER`, water at 20 C).
    """
    sigma = 2 * np.pi * np.asarray(freq, float)
    k = np.asarray(wavenumber(sigma, depth, g))
    kh2 = np.minimum(2.0 * k * depth, 700.0)
    S = np.sinh(kh2)
    # 1 / (2kh + sinh 2kh) and sinh 2kh / (2kh + sinh 2kh): 0 and 1 in deep water
    q = np.where(kh2 >= 700.0, 0.0, 1.0 / (kh2 + S))
    s_ratio = np.where(kh2 >= 700.0, 1.0, S * q)
    walls = s_ratio / width if np.isfinite(width) else 0.0
    return 2.0 * k * np.sqrt(nu / (2.0 * sigma)) * (k * q + walls)


def friction_flume_hunt1952(freq, efth, depth, width, nu=NU_WATER, rho=RHO_SEAWATER,
                            g=GRAVITY):
    """Dissipation ``D(f) = 2 k_i c_g rho g E(f)`` [W m-2 Hz-1] of the flume damping
    :func:`flume_damping_hunt1952` (``k_i`` decays the amplitude, so the energy flux decays at
    ``2 k_i``). In rate form ``2 k_i c_g = sqrt(2 nu sigma) (1 / b + k / sinh 2kh)``."""
    from blade.wavetheory import group_velocity

    ki = flume_damping_hunt1952(freq, depth, width, nu, g)
    cg = np.asarray(group_velocity(np.asarray(freq, float), depth, g))
    return 2.0 * ki * cg * rho * g * np.asarray(efth, float)
