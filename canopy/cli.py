"""``canopy`` command line: a thin shell over scenario -> plan -> run -> files.

    canopy run SCENARIO.toml [-o out.nc] [--plot out.png] [--quiet]

Other modules add subcommands by exposing ``register(subparsers)`` (an ``argparse`` subparsers
action) and being listed in :data:`SUBCOMMAND_MODULES`, or by calling :func:`add_subcommands`
themselves; each registered parser sets ``func`` (called with the parsed args, returns an exit
code). Exit codes: 0 success, 2 bad input (nothing written), 1 failure during the run.
"""
from __future__ import annotations

import argparse
import importlib
import sys
import warnings
from pathlib import Path

#: modules that may register further subcommands (``compare``, ``calibrate``); missing ones are
#: skipped so that ``canopy run`` works without them
SUBCOMMAND_MODULES = ["canopy.compare", "canopy.calibrate"]

_EXTRA_REGISTRARS = []


def add_subcommands(registrar):
    """Register a callable ``registrar(subparsers)`` that adds subcommands to the parser."""
    _EXTRA_REGISTRARS.append(registrar)
    return registrar


def register(subparsers):
    """Add ``run`` to ``subparsers``."""
    p = subparsers.add_parser("run", help="integrate a scenario along its transect",
                              description="Run a scenario TOML file: write the output Dataset "
                                          "(netCDF) and optionally a figure.")
    p.add_argument("scenario", type=Path, help="scenario TOML file (schema: docs/scenarios.md)")
    p.add_argument("-o", "--output", type=Path, default=None,
                   help="output netCDF file (default: <scenario name>.nc in the current directory)")
    p.add_argument("--plot", type=Path, default=None, help="also write a figure (PNG/PDF/SVG)")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing on success")
    p.set_defaults(func=cmd_run)
    return p


def cmd_run(args):
    from .errors import ScenarioError, print_warnings
    from .output import write_dataset_and_figure
    from .plots import plot_transect
    from .scenario import load_scenario

    out_path = args.output or Path(args.scenario.stem + ".nc")
    for target in [out_path] + ([args.plot] if args.plot else []):
        if target.exists() and target.is_dir():
            print(f"canopy: error: output path {target} is a directory", file=sys.stderr)
            return 2
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            plan = load_scenario(args.scenario)
        except ScenarioError as err:
            print_warnings(caught)
            print(f"canopy: error: {err}", file=sys.stderr)
            return 2
    print_warnings(caught)
    if not args.quiet:
        print(plan.summary())
    from .transect import run

    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            ds = run(plan)
        print_warnings(caught)
        write_dataset_and_figure(ds, out_path, args.plot,
                                 lambda d: plot_transect(d, title=d.attrs.get("title")))
    except (RuntimeError, ValueError, OSError) as exc:
        print(f"canopy: error: {exc}", file=sys.stderr)
        return 1
    if not args.quiet:
        if "hs" in ds:
            print(f"Hs: {float(ds.hs[0]):.4g} m at x = {float(ds.x[0]):g} m -> "
                  f"{float(ds.hs[-1]):.4g} m at x = {float(ds.x[-1]):g} m")
        else:
            print(f"H: {float(ds.height[0]):.4g} m -> {float(ds.height[-1]):.4g} m")
        print(f"wrote {out_path}" + (f" and {args.plot}" if args.plot else ""))
    return 0


def build_parser():
    parser = argparse.ArgumentParser(
        prog="canopy", description="Wave-energy dissipation by seagrass and salt-marsh canopies "
                                   "along a cross-shore transect.")
    from . import __version__
    parser.add_argument("--version", action="version", version=f"canopy {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    register(sub)
    for name in SUBCOMMAND_MODULES:
        try:
            mod = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name == name:
                continue
            _broken(sub, name, exc)
            continue
        except Exception as exc:  # a broken optional module must not take `canopy run` down
            _broken(sub, name, exc)
            continue
        reg = getattr(mod, "register", None)
        if callable(reg):
            reg(sub)
    for registrar in _EXTRA_REGISTRARS:
        registrar(sub)
    return parser


def _broken(sub, modname, exc):
    cmd = modname.rsplit(".", 1)[-1]
    p = sub.add_parser(cmd, help=f"(unavailable: {type(exc).__name__})")

    def fail(args, exc=exc):
        print(f"canopy: error: the '{cmd}' command cannot load ({exc})", file=sys.stderr)
        return 1

    p.set_defaults(func=fail)


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    return int(args.func(args) or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
