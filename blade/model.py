"""Dimensionless groups of the Luhar & Nepf (2016) blade model from dimensional inputs.

The groups, exactly as the paper defines them (its Eqs. Ca, B, L and §2.1):

``Ca``
    Cauchy number, ``rho b U_w^2 l^3 / (E I)``: hydrodynamic forcing over stiffness.
    Unlike Luhar & Nepf (2011) it does *not* include ``C_D``.
``B``
    Buoyancy parameter, ``(rho - rho_v) g b d l^3 / (E I)``: buoyancy over stiffness.
``KC``
    Keulegan-Carpenter number, ``U_w T_w / b``.
``L``
    Blade length over wave orbital excursion, ``l / A_w`` with ``A_w = U_w / omega``.
``S``
    Slenderness, ``d / b``.
``rho_ratio``
    Blade to water density ratio, ``rho_v / rho`` (the paper's ``rho'``).

All dimensional quantities are SI.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, asdict

from ._validate import require_positive, require_finite

GRAVITY = 9.81  # m s-2
RHO_SEAWATER = 1025.0  # kg m-3
RHO_FRESHWATER = 1000.0  # kg m-3

#: factor ``c`` in ``I = c b d^3`` for common cross-sections
SECTION_FACTORS = {"flat": 1.0 / 12.0, "curved-hdpe": 1.0 / 6.0}


def second_moment_of_area(width, thickness, section="flat"):
    """Second moment of area of a blade cross-section, ``I = c b d^3`` [m^4].

    Parameters
    ----------
    width : float
        Blade width ``b`` [m].
    thickness : float
        Blade thickness ``d`` [m].
    section : {"flat", "curved-hdpe"} or float
        ``"flat"`` gives ``c = 1/12`` (rectangle); ``"curved-hdpe"`` gives ``c = 1/6``, the value
        Luhar & Nepf (2016, §3.1) measured for their slightly curved HDPE blades; a number is used
        as ``c`` directly.
    """
    c = SECTION_FACTORS[section] if isinstance(section, str) else float(section)
    require_positive("section factor", c)
    return c * width * thickness**3


@dataclass(frozen=True)
class Groups:
    """The six dimensionless groups that set a blade's response (see module docstring)."""

    Ca: float
    B: float
    KC: float
    L: float
    S: float
    rho_ratio: float

    def as_dict(self):
        return asdict(self)


def dimensionless_groups(length, width, thickness, youngs_modulus, density, period,
                         velocity, second_moment=None, section="flat",
                         rho=RHO_FRESHWATER, g=GRAVITY) -> Groups:
    """Map a dimensional blade in an oscillatory flow to ``(Ca, B, KC, L, S, rho_ratio)``.

    Parameters
    ----------
    length, width, thickness : float
        Blade length ``l``, width ``b`` and thickness ``d`` [m].
    youngs_modulus : float
        Young's modulus ``E`` [Pa].
    density : float
        Blade material density ``rho_v`` [kg m-3].
    period : float
        Wave period ``T_w`` [s].
    velocity : float
        Horizontal orbital velocity amplitude ``U_w`` at the blade base [m s-1].
    second_moment : float, optional
        ``I`` [m^4]; default from ``section`` via :func:`second_moment_of_area`.
    section : str or float
        Cross-section factor when ``second_moment`` is not given.
    rho : float
        Water density [kg m-3].
    g : float
        Gravitational acceleration [m s-2].

    Returns
    -------
    Groups
        ``Ca = rho b U^2 l^3/(EI)``, ``B = (rho-rho_v) g b d l^3/(EI)``, ``KC = U T/b``,
        ``L = l omega/U``, ``S = d/b``, ``rho_ratio = rho_v/rho``.
    """
    for name, v in (("length", length), ("width", width), ("thickness", thickness),
                    ("youngs_modulus", youngs_modulus), ("density", density),
                    ("period", period), ("velocity", velocity), ("rho", rho)):
        require_positive(name, v)
    I = second_moment if second_moment is not None else second_moment_of_area(width, thickness, section)
    require_positive("second_moment", I)
    EI = youngs_modulus * I
    omega = 2.0 * math.pi / period
    return Groups(
        Ca=rho * width * velocity**2 * length**3 / EI,
        B=(rho - density) * g * width * thickness * length**3 / EI,
        KC=velocity * period / width,
        L=length * omega / velocity,
        S=thickness / width,
        rho_ratio=density / rho,
    )


def natural_frequency(length, width, thickness, youngs_modulus, density, CM=1.0,
                      second_moment=None, section="flat", rho=RHO_FRESHWATER):
    """Undamped first natural frequency of a cantilevered blade in still water [Hz].

    ``f_n = C_n sqrt(E I / (l^4 (rho_v b d + rho C_M pi b^2 / 4)))`` with
    ``C_n = 1.875^2 / (2 pi) = 0.5596`` (Luhar & Nepf 2016, Eq. natfreq; Blevins 1984).
    """
    I = second_moment if second_moment is not None else second_moment_of_area(width, thickness, section)
    m = density * width * thickness + rho * CM * math.pi * width**2 / 4.0
    return 1.875104068711961**2 / (2.0 * math.pi) * math.sqrt(youngs_modulus * I / (length**4 * m))


def check_groups(Ca, B, KC, L, S, rho_ratio):
    """Validate dimensionless inputs; raise ``ValueError`` naming the bad one and its valid range."""
    for name, v in (("Ca", Ca), ("KC", KC), ("L", L), ("S", S), ("rho_ratio", rho_ratio)):
        require_positive(name, v)
    require_finite("B", B)
    if S > 1.0:
        raise ValueError(f"S = {S!r}: slenderness d/b must be <= 1 for a blade (thickness <= width); "
                         "swap width and thickness?")
    return float(Ca), float(B), float(KC), float(L), float(S), float(rho_ratio)


def excursion(velocity, period):
    """Wave orbital excursion amplitude ``A_w = U_w / omega`` [m]."""
    return velocity * period / (2.0 * math.pi)


__all__ = ["Groups", "dimensionless_groups", "second_moment_of_area", "natural_frequency",
           "check_groups", "excursion", "GRAVITY", "RHO_SEAWATER", "RHO_FRESHWATER"]
