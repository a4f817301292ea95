"""Effective-length tables ``l_e/l(Ca, B, L, KC)``: build (local processes or dask.distributed),
store (netCDF), resume, and look up.

A table fixes ``S``, ``rho_ratio``, the coefficient models and the solver resolution (all stored
as attributes) and spans logarithmic axes of the four groups that matter most. Lookups interpolate
``log(l_e/l)`` over ``(log Ca, log B, log L, log KC)``, cubic Hermite with modified Akima slopes
along the first three and linear along KC (whose coefficient kinks sit on nodes): the paper's
asymptotes are power laws (``l_e/l ~ (Ca L)^(-1/4)``, ``~ Ca^(-1/3)``, ``-> 1``), which are
straight lines in log-log, so log-space interpolation is exact on them and its error is confined
to the transitions between regimes. Beyond the table, those power laws are continued from the
edge. Points where the solver failed are filled from the solved points around them
(:mod:`blade._inpaint`) and flagged.

Scene tables (:mod:`.scene`): the effective length of one element (its own blade, over the
conditions a scene visits) -- ``BladeProperties``, ``build_scene_table``, ``SceneTable``.
Families (:mod:`.family`): many blades that differ in a few properties, their tables blended
from a checked lattice of blades -- ``BladeFamily``, ``prepare_family``, ``BlendedSceneTable``;
``build_tables`` solves many blades' tables in parallel, one blade per task.

Modules: ``scene`` (scene tables), ``family`` (families of blades), ``spec`` (TableSpec, axes,
format), ``builder`` (build and resume), ``store`` (write, open, the shipped table, ``info``),
``lookup`` (``effective_length``), ``direct`` (direct solves with a table's settings, cached
direct lookups, the accuracy check), ``parallel`` (``parallel_map``: local processes or a
dask.distributed cluster, for the builders and canopy's sweeps and ensembles),
``_lookup_kernel`` (the numba interpolation), ``_inpaint`` (filling failed points). The figure
is :func:`blade.plots.plot_table`.
"""
from .builder import PartialBuildError, ReuseError, build
from .direct import check_accuracy, solve_with_table_settings
from .lookup import ExtrapolationWarning, effective_length, effective_length_dimensional, \
    node_slopes
from .family import BladeFamily, BlendedSceneTable, build_tables, prepare_family
from .parallel import parallel_map
from .scene import BladeProperties, SceneTable, build_scene_table
from .spec import KINDS, TABLE_FORMAT, VARIABLES, TableSpec, default_axis, kc_kinks
from .store import DEFAULT_TABLE, default, info, open_table, write_table

__all__ = ["BladeProperties", "SceneTable", "build_scene_table", "BladeFamily",
           "BlendedSceneTable", "build_tables", "prepare_family", "parallel_map", "TableSpec",
           "build", "PartialBuildError", "ReuseError", "effective_length",
           "effective_length_dimensional", "ExtrapolationWarning", "open_table", "write_table",
           "default", "info", "check_accuracy", "solve_with_table_settings", "node_slopes",
           "kc_kinks", "default_axis", "KINDS", "VARIABLES", "TABLE_FORMAT", "DEFAULT_TABLE"]
