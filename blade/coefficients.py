"""Force coefficients of the Morison model for a flat blade in oscillatory flow.

Each law is a pure function of the Keulegan-Carpenter number ``KC = U_w T_w / b``.
"""
from __future__ import annotations

import numpy as np

#: steady-flow drag coefficient of a flat plate normal to the flow (Luhar & Nepf 2011)
CD_STEADY_FLAT_PLATE = 1.95
#: default skin-friction coefficient (Luhar & Nepf 2016, §2.2; upper end for flat plates)
CF_DEFAULT = 0.1


def drag_coefficient_graham(KC):
    """Flat-plate drag coefficient in oscillatory flow, ``C_D = max(10 KC^(-1/3), 1.95)``.

    Graham (1980) gives ``C_D = 10 KC^(-1/3)`` for sharp-edged bodies at low KC; the floor is the
    steady flat-plate value so that ``C_D -> 1.95`` as ``KC -> inf`` (Luhar & Nepf 2016, §2.2).

    Parameters
    ----------
    KC : float or array_like
        Keulegan-Carpenter number [-], > 0.

    References
    ----------
    Graham, J.M.R. (1980) J. Fluid Mech. 97, 331-346. Luhar, M. & Nepf, H.M. (2016) J. Fluids
    Struct. 61, 20-41.
    """
    KC = np.asarray(KC, dtype=float)
    out = np.maximum(10.0 * KC ** (-1.0 / 3.0), CD_STEADY_FLAT_PLATE)
    return out if out.ndim else float(out)


def added_mass_coefficient_keulegan_carpenter(KC):
    """Flat-plate added-mass coefficient with the dip near KC = 18 (smooth fit).

    ``C_M = min(1 + 0.35 KC^(2/3), 1 + (KC - 18)^2 / 49)`` for ``KC < 20`` and
    ``C_M = min(1 + 0.15 KC^(2/3), 1 + (KC - 18)^2 / 49)`` for ``KC >= 20``: a smooth stand-in for
    the spline Luhar & Nepf (2016, Fig. 2b) drew through the flat-plate data of Keulegan &
    Carpenter (1958) and Sarpkaya & O'Keefe (1996). The dip reaches ``C_M = 1`` at ``KC = 18``,
    where a single eddy is shed each half cycle.

    Parameters
    ----------
    KC : float or array_like
        Keulegan-Carpenter number [-], > 0.
    """
    KC = np.asarray(KC, dtype=float)
    rise = np.where(KC < 20.0, 1.0 + 0.35 * KC ** (2.0 / 3.0), 1.0 + 0.15 * KC ** (2.0 / 3.0))
    out = np.minimum(rise, 1.0 + (KC - 18.0) ** 2 / 49.0)
    return out if out.ndim else float(out)


def added_mass_coefficient_constant(KC, value=1.0):
    """Constant added-mass coefficient (the paper's alternative, ``C_M = 1``)."""
    KC = np.asarray(KC, dtype=float)
    out = np.full_like(KC, float(value))
    return out if out.ndim else float(out)


def resolve_coefficients(KC, CD=None, CM=None, CF=None):
    """Return ``(C_D, C_M, C_F)`` for a case: ``None`` takes the default law, a number overrides it,
    a callable is evaluated at ``KC``.

    Defaults: ``C_D`` from :func:`drag_coefficient_graham`, ``C_M`` from
    :func:`added_mass_coefficient_keulegan_carpenter`, ``C_F = 0.1``.
    """
    def pick(value, default):
        if value is None:
            return float(default(KC))
        if callable(value):
            return float(value(KC))
        return float(value)

    cd = pick(CD, drag_coefficient_graham)
    cm = pick(CM, added_mass_coefficient_keulegan_carpenter)
    cf = pick(CF, lambda kc: CF_DEFAULT)
    for name, v in (("CD", cd), ("CM", cm), ("CF", cf)):
        if not np.isfinite(v) or v < 0:
            raise ValueError(f"{name} = {v!r}: must be a finite number >= 0")
    return cd, cm, cf


def describe_models(CD=None, CM=None, CF=None):
    """Short text naming the coefficient models, for metadata attributes."""
    def name(value, default):
        if value is None:
            return default
        if callable(value):
            return getattr(value, "__name__", "callable")
        return f"constant {float(value):g}"
    return (f"CD: {name(CD, 'max(10 KC^-1/3, 1.95) (Graham 1980)')}; "
            f"CM: {name(CM, 'flat-plate fit with dip at KC=18 (Keulegan & Carpenter 1958)')}; "
            f"CF: {name(CF, '0.1')}")
