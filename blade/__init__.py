"""blade: large-deflection dynamics of a flexible blade in waves (Luhar & Nepf 2016) and the
effective-length tables built from it.

Public API
----------
solve(...)                      run one blade to a periodic state -> BladeResult (.summary, .to_dataset())
solve_dimensional(...)          the same from blade and wave properties in SI units
effective_length(Ca, B, L, KC)  l_e/l from the shipped table (vectorised; scaling laws outside it)
dimensionless_groups(...)       (Ca, B, KC, L, S, rho_ratio) from dimensional inputs
solve_small_deflection(...)     the same blade from the small-deflection theory (frequency domain;
                                blade.linear: an independent check for stiff blades)
forcing                          flow fields: sinusoid, harmonics, linear_wave, measured_field
"""
from . import coefficients, forcing, model
from .model import dimensionless_groups, second_moment_of_area, natural_frequency, Groups

__version__ = "0.1.0"


def __getattr__(name):
    # the solver and the tables pull in numba/xarray; import them on first use so that
    # `import blade` stays cheap for the canopy layer and the CLI's --help
    import importlib
    if name in ("solve", "solve_dimensional", "BladeResult", "SolverError", "DivergenceError",
                "SlenderBladeWarning"):
        return getattr(importlib.import_module(".solver", __name__), name)
    if name in ("solve_small_deflection", "natural_frequency_ratio"):
        return getattr(importlib.import_module(".linear", __name__), name)
    if name in ("effective_length", "effective_length_dimensional"):
        return getattr(importlib.import_module(".table", __name__), name)
    if name in ("table", "solver", "linear", "plots", "cli"):
        return importlib.import_module("." + name, __name__)
    raise AttributeError(f"module 'blade' has no attribute {name!r}")
