"""canopy: spectral wave-energy balance along a cross-shore transect over seagrass meadows and salt
marshes.

Public API
----------
load_scenario(path)            scenario TOML -> validated Plan (canopy.scenario)
make_plan(...)                 the same from Python objects (canopy.plan)
run(plan)                      integrate -> xarray.Dataset (canopy.transect)
waves                          dispersion, spectra, moments (canopy.waves)
dissipation                    vegetation, breaking, friction sinks (pure functions)
plots.plot_transect(ds)        Hs(x), dissipation by source, bathymetry with patches

The command line is ``canopy run SCENARIO.toml [-o out.nc] [--plot out.png]`` (canopy.cli).
"""
__version__ = "0.1.0"

_LAZY = {
    "load_scenario": ("scenario", "load_scenario"),
    "parse_scenario": ("scenario", "parse_scenario"),
    "make_plan": ("plan", "make_plan"),
    "Plan": ("plan", "Plan"),
    "Bathymetry": ("plan", "Bathymetry"),
    "VegetationComponent": ("plan", "VegetationComponent"),
    "BreakingModel": ("plan", "BreakingModel"),
    "FrictionModel": ("plan", "FrictionModel"),
    "run": ("transect", "run"),
    "ScenarioError": ("errors", "ScenarioError"),
    "CanopyInputWarning": ("errors", "CanopyInputWarning"),
}


def __getattr__(name):
    # keep `import canopy` cheap (the CLI's --help, other engineers' modules): import on first use
    if name in _LAZY:
        import importlib

        mod, attr = _LAZY[name]
        return getattr(importlib.import_module(f".{mod}", __name__), attr)
    raise AttributeError(f"module 'canopy' has no attribute {name!r}")
