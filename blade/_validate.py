"""Boundary checks shared by the public front doors: every message names the field, the value and
the valid range."""
from __future__ import annotations

import math


def require_finite(name, value):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: must be a real number") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} = {value!r}: must be finite (got NaN or infinity)")
    return v


def require_positive(name, value):
    v = require_finite(name, value)
    if v <= 0.0:
        raise ValueError(f"{name} = {value!r}: must be > 0")
    return v


def require_range(name, value, lo, hi, hint=""):
    v = require_finite(name, value)
    if not (lo <= v <= hi):
        msg = f"{name} = {value!r}: valid range is [{lo}, {hi}]"
        raise ValueError(msg + (f"; {hint}" if hint else ""))
    return v
