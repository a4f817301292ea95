"""``canopy`` command line: parse, validate, call the library, print.

    canopy run SCENARIO.toml [-o out.nc] [--plot out.png] [--swan out.spec [--swan-at X,...]]
               [--max-memory GB] [--no-progress] [--quiet]
    canopy run A.toml B.toml ... [-o DIR] [--plot DIR] [-j N] [--quiet]
    canopy compare SCENARIO.toml [--methods a,b,...] [--observed obs.csv] [-o out.nc]
                   [--plot out.png] [--quiet]
    canopy calibrate SCENARIO.toml --observed obs.csv [--json] [--laws a,b,...|none]
                     [--bounds LO,HI] [--confidence 0.95] [--no-effective-length]
    canopy validate [SET ...] [--data DIR] [--sets DIR] [-o DIR] [--laws a,b,...|none]
                    [--option KEY=VALUE ...] [--no-flume-friction] [--no-calibration]
                    [--no-figures] [--quiet]
    canopy sweep SCENARIO.toml --vary KEY=V1,V2,... [--vary ...] [-o out.nc] [--summary CSV]
                 [-j N | --scheduler ADDRESS] [--blade-tables auto|exact|lattice]
                 [--retry-failed] [--keep-members] [--no-progress] [--quiet]
    canopy ensemble SCENARIO.toml --samples N --distribution KEY=KIND:PARAMS [...]
                    [--seed S] [--correlation KEY_A,KEY_B=RHO ...] [--method lhs|random]
                    [--bootstrap B] [--fan FIG] [--tornado FIG] [-o out.nc] [--summary CSV]
                    [-j N | --scheduler ADDRESS] [--blade-tables ...] [--retry-failed]
                    [--keep-members] [--no-progress] [--quiet]

Every subcommand is defined here; the work is done by :func:`canopy.run`,
:func:`canopy.compare`, :func:`canopy.calibrate`, :func:`canopy.batch.run_batch` and
:func:`canopy.validation.validate`, :func:`canopy.sweep` and :func:`canopy.ensemble`, the
summary by :mod:`canopy.summary`. Code outside the
package may add a subcommand with :func:`add_subcommands`. Exit codes: 0 success, 1 failure
during the run, 2 bad input or usage (nothing written), 130 interrupted (docs/cli.md).
"""
from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

from blade.console import positive_int

#: registrars added by :func:`add_subcommands`, called after the built-in subcommands
_EXTRA_REGISTRARS = []


def add_subcommands(registrar):
    """Add subcommands from outside the package.

    Parameters
    ----------
    registrar : callable
        Called as ``registrar(subparsers)`` (an ``argparse`` subparsers action) each time the
        parser is built; every parser it adds sets ``func`` (called with the parsed arguments,
        returns the exit code).

    Returns
    -------
    callable
        ``registrar`` (so this works as a decorator).
    """
    _EXTRA_REGISTRARS.append(registrar)
    return registrar


def _error(msg, code=2):
    print(f"canopy: error: {msg}", file=sys.stderr)
    return code


def _check_outputs(outputs, inputs, plot=None):
    """Every output path (and the figure format) checked before anything is computed: the
    error text, or None."""
    from blade.console import OutputPathError, check_figure_format, check_output_paths

    try:
        check_output_paths(outputs, inputs)
        if plot is not None:
            check_figure_format(plot)
    except OutputPathError as exc:
        return str(exc)
    return None


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose description may be computed only when the help is shown
    (``describe``: a callable), so that building the parser imports nothing heavy; usage errors
    are one line."""

    describe = None

    def error(self, message):
        # one line (argparse prints the whole usage block) and exit 2
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")

    def format_help(self):
        if callable(self.describe):
            self.description = self.describe()
            self.describe = None
        return super().format_help()


def _positive_float(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not v > 0 or v == float("inf"):
        raise argparse.ArgumentTypeError(f"{text} must be a finite number > 0")
    return v


def _positions(text):
    try:
        xs = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: give positions in m separated by commas, "
                                         "e.g. 5,25") from None
    if not xs:
        raise argparse.ArgumentTypeError("give at least one position in m")
    return xs


# --------------------------------------------------------------------------------------------
# canopy run
# --------------------------------------------------------------------------------------------
def _add_run(subparsers):
    p = subparsers.add_parser(
        "run", help="integrate one or more scenarios along their transects",
        description="Run a scenario TOML file: write the output Dataset (netCDF, with its "
                    "summary), optionally a figure and SWAN spectral files, and print the "
                    "summary (K_t over the transect and each patch, the share of the incoming "
                    "energy flux each source dissipated, the bulk vegetation inputs of SWAN "
                    "and XBeach). Several scenarios (or a glob) run in parallel into a folder "
                    "with one summary.csv. See docs/cli.md.")
    p.add_argument("scenario", type=Path, nargs="+",
                   help="scenario TOML file(s) or glob (schema: docs/scenarios.md)")
    p.add_argument("-o", "--output", type=Path, default=None,
                   help="output netCDF file (default: <scenario name>.nc in the current "
                        "directory); with several scenarios a folder (default: the current "
                        "one) for <name>.nc and summary.csv")
    p.add_argument("--plot", type=Path, default=None,
                   help="also write a figure (PNG/PDF/SVG/...); with several scenarios a "
                        "folder for <name>.png")
    p.add_argument("--swan", type=Path, default=None, metavar="FILE",
                   help="write the spectrum at --swan-at as a SWAN spectral file (spectral "
                        "runs; .gz is gzipped)")
    p.add_argument("--swan-at", type=_positions, default=None, metavar="X[,X...]",
                   help="positions along the transect [m] for --swan (default: the end of the "
                        "transect)")
    p.add_argument("--swan-direction", type=float, default=270.0, metavar="DEG",
                   help="nautical direction the waves come from [deg] in the SWAN file "
                        "(default 270: x points east)")
    p.add_argument("--swan-spread", type=float, default=20.0, metavar="DEG",
                   help="directional spread [deg] put on the normally incident transect "
                        "spectrum in the SWAN file (default 20)")
    p.add_argument("-j", "--jobs", type=positive_int, default=None,
                   help="processes for several scenarios (default: all cores)")
    p.add_argument("--max-memory", type=_positive_float, default=None, metavar="GB",
                   help="warn when a run needs more memory than this [GB] (default: "
                        "$CANOPY_MEMORY_LIMIT_GB, else 4 GB or half the memory available, "
                        "whichever is less)")
    p.add_argument("--no-progress", action="store_true",
                   help="no progress bar (shown only for runs longer than a few seconds)")
    p.add_argument("-q", "--quiet", action="store_true",
                   help="print nothing on success (warnings and errors still go to stderr)")
    p.set_defaults(func=cmd_run)
    return p


def _resource_lines(plan, limit_gb):
    """``(warning, note)``: the warning when ``plan``'s run needs more memory than the limit,
    else a note of its estimate when it is large or long (either may be None)."""
    from .resources import NOTE_MEMORY, NOTE_SECONDS, default_memory_limit, estimate

    est = estimate(plan)
    limit = limit_gb * 1e9 if limit_gb else default_memory_limit()
    size = f"{est.nodes} nodes x {est.frequencies} frequencies"
    if est.over(limit):
        return (f"this run needs {est.text()} ({size}), more than the {limit / 1e9:.3g} GB "
                f"limit; transect.dx = {est.dx_to_fit(limit):.3g} m would fit (now "
                f"{est.dx:g} m); the limit is --max-memory or $CANOPY_MEMORY_LIMIT_GB"), None
    if est.memory_bytes > NOTE_MEMORY or est.seconds > NOTE_SECONDS:
        return None, f"this run needs {est.text()} ({size})"
    return None, None


def cmd_run(args):
    """``canopy run``: scenario -> plan -> run -> netCDF (and figure, SWAN file), summary.
    Several scenarios: :func:`canopy.batch.run_batch`. Returns the exit code."""
    from .batch import expand_scenarios

    scenarios = expand_scenarios(args.scenario)
    if len(scenarios) > 1:
        return _cmd_run_batch(args, scenarios)
    scenario = scenarios[0]
    from .errors import ScenarioError, print_warnings
    from .scenario import load_scenario

    out_path = args.output or Path(scenario.stem + ".nc")
    why = _check_outputs({"-o": out_path, "--plot": args.plot, "--swan": args.swan},
                         {"the scenario": scenario}, args.plot)
    if why:
        return _error(why)
    if args.swan_at is not None and args.swan is None:
        return _error("--swan-at needs --swan FILE")
    if not (0.0 < args.swan_spread <= 90.0):
        return _error(f"--swan-spread {args.swan_spread:g}: give a spread in (0, 90] deg")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            plan = load_scenario(scenario)
        except ScenarioError as err:
            print_warnings(caught)
            return _error(err)
    print_warnings(caught)
    if args.swan is not None:
        if plan.monochromatic:
            return _error(f"--swan {args.swan}: the scenario has regular waves; a SWAN "
                          "spectral file needs a spectrum (waves.type = \"jonswap\", ...)")
        for x in args.swan_at or ():
            if not (plan.x[0] <= x <= plan.x[-1]):
                return _error(f"--swan-at {x:g}: outside the transect [{plan.x[0]:g}, "
                              f"{plan.x[-1]:g}] m")
    memory, note = _resource_lines(plan, args.max_memory)
    if memory:
        print(f"canopy: warning (memory): {memory}.", file=sys.stderr)
    elif note and not args.quiet:
        print(f"canopy: note: {note}.", file=sys.stderr)
    if not args.quiet:
        print(plan.summary())
    from .output import FigureError, write_dataset_and_figure
    from .transect import run

    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                # the fields, written without importing xarray, unless a figure or a SWAN
                # file asks for the Dataset (docs/cli.md, "Start-up")
                ds = run(plan, progress=not (args.quiet or args.no_progress),
                         as_fields=not (args.plot or args.swan is not None))
            finally:
                print_warnings(caught)      # also those of a run that failed
        make_figure = None
        if args.plot:
            from .plots import plot_transect

            def make_figure(d):
                return plot_transect(d, title=d.attrs.get("title"))
        write_dataset_and_figure(ds, out_path, args.plot, make_figure)
        if args.swan is not None:
            from .interop import write_swan

            write_swan(ds, args.swan, args.swan_at or [float(plan.x[-1])],
                       direction=args.swan_direction, spread=args.swan_spread)
    except FigureError as exc:
        return _error(exc, 1)
    except (RuntimeError, ValueError, OSError) as exc:
        return _error(exc, 1)
    if not args.quiet:
        _print_run_summary(ds)
        wrote = [str(out_path)] + [str(p) for p in (args.plot, args.swan) if p]
        print("wrote " + ", ".join(wrote))
    return 0


def _print_run_summary(ds):
    from .interop import vegetation_inputs
    from .summary import format_summary, read_summary

    for line in format_summary(read_summary(ds)):
        print(line)
    inputs = vegetation_inputs(ds)
    if inputs:
        print("bulk vegetation inputs for a 2-D model (rigid element of the effective length, "
              "dissipation-weighted over the patch):")
        for name, b in inputs.items():
            base = f", from {b['base']:g} m above the bed" if b["base"] > 0 else ""
            print(f"  {name}: height {b['height']:.4g} m (range {b['height_range'][0]:.3g}-"
                  f"{b['height_range'][1]:.3g}){base}, C_D {b['cd']:.4g} (range "
                  f"{b['cd_range'][0]:.3g}-{b['cd_range'][1]:.3g})")
            print(f"    SWAN:   {b['swan']}")
            print(f"    XBeach: {b['xbeach']}")


def _cmd_run_batch(args, scenarios):
    """``canopy run a.toml b.toml ... -o DIR``."""
    from .batch import batch_outputs, run_batch

    if args.swan is not None or args.swan_at is not None:
        return _error("--swan writes the spectrum of one run: give one scenario")
    out_dir = args.output or Path(".")
    if out_dir.exists() and not out_dir.is_dir():
        return _error(f"-o {out_dir}: with several scenarios -o names a folder, and this is a "
                      "file")
    if args.plot is not None and args.plot.exists() and not args.plot.is_dir():
        return _error(f"--plot {args.plot}: with several scenarios --plot names a folder, and "
                      "this is a file")
    try:
        outputs = batch_outputs(scenarios, out_dir, args.plot)
    except ValueError as exc:
        return _error(exc)
    from .batch import SUMMARY_CSV

    checks = {"-o": out_dir / SUMMARY_CSV}
    for s, (nc, fig) in outputs.items():
        checks[f"-o ({s.name})"] = nc
        if fig is not None:
            checks[f"--plot ({s.name})"] = fig
    why = _check_outputs(checks, {f"the scenario {s}": s for s in scenarios})
    if why:
        return _error(why)

    def on_done(scenario, res, seconds):
        for line in res["warnings"]:
            print(f"{line} [{scenario}]", file=sys.stderr)
        if res["status"] == "ok":
            if not args.quiet:
                kt = res["row"].get("kt_transect", float("nan"))
                print(f"ok      {scenario} -> {', '.join(res['outputs'])} (K_t = {kt:.4g}, "
                      f"{seconds:.1f} s)")
        else:
            print(f"canopy: {res['status']}: {scenario}: {res['message']}", file=sys.stderr)

    result = run_batch(scenarios, out_dir, args.plot, workers=args.jobs, on_done=on_done)
    if not args.quiet:
        print(_batch_table(result.frame))
        print(f"wrote {result.csv}")
    return {"ok": 0, "invalid": 2, "failed": 1}[result.worst_status]


def _batch_table(frame):
    cols = ["scenario", "status", "kt_transect", "h_in", "h_out", "share_transmitted"] + [
        c for c in ("share_vegetation", "share_breaking", "share_friction") if c in frame]
    cols += [c for c in frame.columns if c.startswith("kt_") and c != "kt_transect"]
    view = frame[[c for c in cols if c in frame]].copy()
    return view.to_string(index=False, float_format=lambda v: f"{v:.4g}", na_rep="-")


# --------------------------------------------------------------------------------------------
# canopy compare
# --------------------------------------------------------------------------------------------
def _compare_description():
    from .comparison import methods_text

    return ("Run a scenario once per drag method (sharing all wave physics), print a table and "
            "write a netCDF (and optionally a figure). Methods: " + methods_text()
            + ". See docs/compare.md.")


def _add_compare(subparsers):
    p = subparsers.add_parser(
        "compare", help="run a scenario under several drag methods and score them")
    # the method list needs the drag-law registry (numpy): computed only for --help
    p.describe = _compare_description
    p.add_argument("scenario", type=Path, help="scenario TOML file")
    p.add_argument("--methods", default=None,
                   help="comma-separated methods (default: effective-length and every registered "
                        "law)")
    p.add_argument("--observed", type=Path, default=None,
                   help="CSV with columns x and H (regular waves) or Hs/Hrms, optional sigma")
    p.add_argument("-o", "--output", type=Path, default=None,
                   help="output netCDF (default: <scenario name>_compare.nc in the current "
                        "directory)")
    p.add_argument("--plot", type=Path, default=None, help="also write a figure (PNG/PDF/SVG)")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing on success")
    p.set_defaults(func=cmd_compare)
    return p


def _default_methods():
    from . import drag_laws
    from .comparison import EFFECTIVE_LENGTH

    return ",".join((EFFECTIVE_LENGTH,) + tuple(drag_laws.available_laws()))


def cmd_compare(args):
    """``canopy compare``: validate all inputs, run every method, print the table, write the
    netCDF (and figure). Returns the exit code."""
    from .comparison import MethodError, ObservationError, compare, format_table, prepare
    from .errors import ScenarioError, print_warnings
    from .output import FigureError, write_dataset_and_figure
    from .plots import plot_compare

    out_path = args.output or Path(args.scenario.stem + "_compare.nc")
    why = _check_outputs({"-o": out_path, "--plot": args.plot},
                         {"the scenario": args.scenario, "--observed": args.observed}, args.plot)
    if why:
        return _error(why)
    methods = args.methods if args.methods is not None else _default_methods()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            plan, ms, _, obs = prepare(args.scenario, methods, args.observed)
        except (ScenarioError, MethodError, ObservationError) as err:
            print_warnings(caught)
            return _error(err)
    print_warnings(caught)
    for m in ms:
        if m.note:
            print(f"canopy: note: {m.note}", file=sys.stderr)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            ds = compare(plan, ms, obs)
        print_warnings(caught)
        write_dataset_and_figure(ds, out_path, args.plot, plot_compare)
    except FigureError as exc:
        return _error(exc, 1)
    except (RuntimeError, ValueError, OSError) as exc:
        return _error(exc, 1)
    if not args.quiet:
        print(f"{ds.attrs.get('title', '')} ({args.scenario})")
        print(f"shared physics: {ds.attrs['shared_physics']}; vegetation form "
              f"{ds.attrs['vegetation_form']}")
        print(format_table(ds))
        print(f"wrote {out_path}" + (f" and {args.plot}" if args.plot else ""))
    return 0


# --------------------------------------------------------------------------------------------
# canopy calibrate
# --------------------------------------------------------------------------------------------
def _add_calibrate(subparsers):
    p = subparsers.add_parser(
        "calibrate", help="fit a constant bulk C_D to observed wave heights",
        description="Least-squares constant bulk C_D (rigid formula on every vegetation "
                    "component) that best fits observed heights, with its confidence interval, "
                    "set against the published laws and the effective-length method. See "
                    "docs/compare.md.")
    p.add_argument("scenario", type=Path, help="scenario TOML file")
    p.add_argument("--observed", type=Path, required=True,
                   help="CSV with columns x and H (regular waves) or Hs/Hrms, optional sigma")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--laws", default=None,
                   help="comma-separated laws to compare with (default: all registered; "
                        "'none' for none)")
    p.add_argument("--bounds", default=None, help="search range LO,HI of C_D (default 0.001,50)")
    p.add_argument("--confidence", type=float, default=0.95, help="CI level (default 0.95)")
    p.add_argument("--no-effective-length", action="store_true",
                   help="do not compare with the effective-length method")
    p.set_defaults(func=cmd_calibrate)
    return p


def _parse_bounds(text):
    """``LO,HI`` -> (lo, hi) with 0 < lo < hi <= 50, or None if malformed."""
    try:
        bounds = tuple(float(v) for v in text.split(","))
    except ValueError:
        return None
    if len(bounds) != 2 or not (0 < bounds[0] < bounds[1] <= 50):
        return None
    return bounds


def cmd_calibrate(args):
    """``canopy calibrate``: validate the options and inputs, fit, print the report (or JSON).
    Returns the exit code."""
    import json

    from .calibration import DEFAULT_BOUNDS, calibrate
    from .comparison import MethodError, ObservationError, check_observations, parse_methods
    from .errors import ScenarioError, print_warnings
    from .scenario import load_scenario

    bounds = DEFAULT_BOUNDS
    if args.bounds:
        bounds = _parse_bounds(args.bounds)
        if bounds is None:
            return _error(f"--bounds {args.bounds!r}: give LO,HI with 0 < LO < HI <= 50")
    if not (0 < args.confidence < 1):
        return _error(f"--confidence {args.confidence!r}: give a level between 0 and 1")
    laws = None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            if args.laws is not None:
                ms = [] if args.laws.strip().lower() == "none" else parse_methods(args.laws)
                for m in ms:
                    if m.note:
                        print(f"canopy: note: {m.note}", file=sys.stderr)
                laws = [m.name for m in ms]
            plan = load_scenario(args.scenario)
            check_observations(args.observed, plan)
        except (ScenarioError, MethodError, ObservationError) as exc:
            print_warnings(caught)
            return _error(exc)
    print_warnings(caught)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            cal = calibrate(plan, args.observed, bounds=bounds, confidence=args.confidence,
                            laws=laws, effective_length=not args.no_effective_length)
    except (MethodError, ObservationError) as exc:
        return _error(exc)
    except (RuntimeError, ValueError) as exc:
        return _error(exc, 1)
    if args.json:
        print(json.dumps(cal.to_dict(), indent=2))
    else:
        print(f"{plan.meta.get('title', '')} ({args.scenario}); observations {args.observed}")
        print(cal.summary())
    return 0


# --------------------------------------------------------------------------------------------
# canopy validate
# --------------------------------------------------------------------------------------------
#: the measured sets (canopy.validation.sets.SETS, which imports numpy: the parser does not)
_VALIDATION_SETS = ("anderson_smith_2014", "zhu2021", "pinsky2013")


def _add_validate(subparsers):
    from .vegetation_options import OPTION_CHOICES

    options = "; ".join(f"{k}: {', '.join(v)}" for k, v in OPTION_CHOICES.items())
    p = subparsers.add_parser(
        "validate", help="predict the measured wave decay of published experiments",
        description="Run every measured set (or the SETs named) with the no-fit effective "
                    "length, every published bulk C_D law and a leave-one-out calibrated "
                    "constant C_D; print the skill tables and write them (CSV, markdown, one "
                    "figure per set) into the output folder. The measured values are not "
                    "shipped: give their folder with --data (docs/validation_canopy.md).")
    p.add_argument("sets", nargs="*", metavar="SET", help=f"sets to run (default all: "
                                                          f"{', '.join(_VALIDATION_SETS)})")
    p.add_argument("--data", type=Path, default=None,
                   help="folder of the measured CSV files (default $CANOPY_WAVES_MEASURED, then "
                        "../shared/data/measured beside the project)")
    p.add_argument("--sets", dest="set_files", type=Path, default=None,
                   help="folder of the set files (default the project's scenarios/measured)")
    p.add_argument("-o", "--output", type=Path, default=Path("validation"),
                   help="output folder (default ./validation)")
    p.add_argument("--laws", default=None,
                   help="comma-separated bulk laws to compare (default every law; 'none')")
    p.add_argument("--option", action="append", default=[], metavar="KEY=VALUE",
                   help=f"a vegetation modelling option for every scene ({options})")
    p.add_argument("--no-flume-friction", action="store_true",
                   help="leave out the laminar bed and side-wall damping of the flumes (Hunt "
                        "1952), which is added where the measured decay includes it")
    p.add_argument("--no-calibration", action="store_true",
                   help="skip the leave-one-out calibrated constant C_D (25 runs per case)")
    p.add_argument("--no-figures", action="store_true", help="write the tables only")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing on success")
    p.set_defaults(func=cmd_validate)
    return p


def _parse_options(items):
    from .vegetation_options import OPTION_CHOICES

    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        key, value = key.strip(), value.strip()
        if not sep or key not in OPTION_CHOICES:
            raise ValueError(f"--option {item!r}: write KEY=VALUE with KEY one of "
                             f"{', '.join(OPTION_CHOICES)}")
        if value not in OPTION_CHOICES[key]:
            raise ValueError(f"--option {item!r}: {key} must be one of "
                             f"{', '.join(OPTION_CHOICES[key])}")
        out[key] = value
    return out


def cmd_validate(args):
    """``canopy validate``: measured sets -> skill tables and figures. Returns the exit code."""
    from .errors import ScenarioError
    from .validation import MeasuredDataError, find_data_dir, validate
    from .validation.report import format_report, write_outputs
    from .validation.sets import SETS

    unknown = [s for s in args.sets if s not in SETS]
    if unknown:
        return _error(f"unknown set(s) {', '.join(unknown)}: choose from {', '.join(SETS)}")
    if args.output.exists() and not args.output.is_dir():
        return _error(f"output {args.output} exists and is not a folder")
    try:
        options = _parse_options(args.option)
        laws = None
        if args.laws is not None:
            from .comparison import parse_methods
            laws = [] if args.laws.strip().lower() == "none" else \
                [m.name for m in parse_methods(args.laws) if m.kind == "law"]
        data_dir = find_data_dir(args.data)
    except (ValueError, MeasuredDataError, ScenarioError) as exc:
        return _error(exc)
    try:
        result = validate(args.sets or None, data_dir, laws=laws, physics=options,
                          set_files=args.set_files, progress=not args.quiet,
                          calibrate=not args.no_calibration,
                          flume_friction=not args.no_flume_friction)
    except (MeasuredDataError, ScenarioError) as exc:
        return _error(exc)
    except (RuntimeError, OSError) as exc:
        return _error(exc, 1)
    try:
        paths = write_outputs(result, args.output, figures=not args.no_figures)
    except OSError as exc:
        return _error(f"cannot write into {args.output}: {exc}", 1)
    if not args.quiet:
        print(format_report(result))
        print(f"wrote {len(paths)} files into {args.output}")
    return 0


# --------------------------------------------------------------------------------------------
# canopy sweep, canopy ensemble
# --------------------------------------------------------------------------------------------
#: the choices of the studies' options, as canopy.ensembles names them (that package imports
#: numpy: the parser does not; tests/canopy/test_ensembles_cli.py keeps them equal)
_BLADE_TABLES = ("auto", "exact", "lattice")
_SAMPLING_METHODS = ("lhs", "random")
_DISTRIBUTION_FORMS = ("normal:MEAN,SD", "truncnormal:MEAN,SD,LO[,HI]", "lognormal:MEDIAN,SIGMA",
                       "uniform:LO,HI", "triangular:LO,MODE,HI")


def _add_study_options(p, what):
    p.add_argument("scenario", type=Path, help="the base scenario TOML file")
    p.add_argument("-o", "--output", type=Path, default=None,
                   help=f"output netCDF (default: <scenario name>_{what}.nc in the current "
                        "directory); finished members are kept in <output>.members/ until it "
                        "is written, so an interrupted run resumes when run again")
    p.add_argument("--summary", type=Path, default=None, metavar="CSV",
                   help="the summary table, one row per member (default: <output "
                        "name>_summary.csv beside the output)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("-j", "--jobs", type=positive_int, default=None,
                       help="local processes (default: all cores)")
    where.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="a dask.distributed scheduler (tcp://host:8786): members and table "
                            "solves run on that cluster")
    p.add_argument("--blade-tables", choices=_BLADE_TABLES, default="auto",
                   help="members that vary a blade property: an exact scene table per "
                        "distinct blade, tables blended from a checked lattice of blades, or "
                        "exact up to 12 blades per component and a lattice above (default "
                        "auto; docs/ensembles.md)")
    p.add_argument("--retry-failed", action="store_true",
                   help="when resuming, run the members recorded as failed again")
    p.add_argument("--keep-members", action="store_true",
                   help="keep <output>.members/ after the output is written")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.add_argument("-q", "--quiet", action="store_true",
                   help="print nothing on success (warnings and errors still go to stderr)")


def _add_sweep(subparsers):
    p = subparsers.add_parser(
        "sweep", help="run every combination of values of a few scenario keys",
        description="Run the Cartesian product of the values given for key paths of a "
                    "scenario (validated like the scenario itself, every member before any "
                    "runs) on the local cores or a dask cluster; write one netCDF with a "
                    "dimension per varied key and the summary table (K_t, dissipated shares) "
                    "per member. Water levels: transect.depth_offset (m added to every depth). "
                    "See docs/ensembles.md.")
    _add_study_options(p, "sweep")
    p.add_argument("--vary", action="append", required=True, metavar="KEY=V1,V2,...",
                   help="a key path and its values (TOML values: 0.5, true, \"flat\" or a bare "
                        "word), e.g. waves.hs=0.5,1.0,1.5 or vegetation.blades.density=1000,3000 "
                        "(a [[vegetation]] block by name or as vegetation[1]); repeat for more "
                        "keys")
    p.set_defaults(func=cmd_sweep)
    return p


def _add_ensemble(subparsers):
    p = subparsers.add_parser(
        "ensemble", help="sample uncertain inputs and run the members",
        description="Sample members of a scenario from distributions of its inputs (Latin "
                    "hypercube or Monte Carlo, optionally correlated), run them on the local "
                    "cores or a dask cluster, and write the members, the percentiles "
                    "5/25/50/75/95 of H(x), Hs(x) and K_t (with their bootstrap error) and the "
                    "sensitivity of K_t to each input (rank correlation, PRCC); optionally a "
                    "fan chart and a tornado plot. Distributions: "
                    + "; ".join(_DISTRIBUTION_FORMS) + " (SIGMA: the standard deviation of "
                    "ln, 0.3 is about 30 %). See docs/ensembles.md.")
    _add_study_options(p, "ensemble")
    p.add_argument("--samples", type=positive_int, required=True, metavar="N",
                   help="members to sample (>= 2)")
    p.add_argument("--seed", type=int, default=None,
                   help="seed of the sampling (the same seed, the same members)")
    p.add_argument("--distribution", action="append", required=True, metavar="KEY=KIND:PARAMS",
                   help="an input and its distribution, e.g. "
                        "vegetation.blades.density=lognormal:3000,0.3; repeat for more inputs")
    p.add_argument("--correlation", action="append", default=[], metavar="KEY_A,KEY_B=RHO",
                   help="correlation of two inputs' normal scores (Gaussian copula), e.g. "
                        "vegetation.blades.height,vegetation.blades.youngs_modulus=0.5")
    p.add_argument("--method", choices=_SAMPLING_METHODS, default="lhs",
                   help="Latin hypercube (default) or plain Monte Carlo (random)")
    p.add_argument("--bootstrap", type=positive_int, default=500, metavar="B",
                   help="bootstrap resamples for the percentiles' standard error (default 500)")
    p.add_argument("--fan", type=Path, default=None, metavar="FIGURE",
                   help="fan chart of Hs(x) (H(x) for regular waves) over the members")
    p.add_argument("--tornado", type=Path, default=None, metavar="FIGURE",
                   help="tornado plot of the sensitivity of K_t to each input")
    p.set_defaults(func=cmd_ensemble)
    return p


def _study_call(args, fn, what, **kw):
    """Call ``canopy.sweep`` or ``canopy.ensemble`` the command-line way: warnings printed
    once, bad input exit 2 in one line (nothing written), a failed run 1, Ctrl-C 130 with
    where the finished members are. Returns ``(dataset or None, exit code)``."""
    from blade.console import OutputPathError

    from .ensembles.members import StudyError
    from .ensembles.store import StoreMismatch, store_path
    from .errors import ScenarioError, print_warnings
    from .output import FigureError

    out = args.output or Path(args.scenario.stem + f"_{what}.nc")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            ds = fn(args.scenario, output=out, summary=args.summary, workers=args.jobs,
                    scheduler=args.scheduler, blade_tables=args.blade_tables,
                    progress=not (args.quiet or args.no_progress),
                    retry_failed=args.retry_failed, keep_members=args.keep_members, **kw)
        except (ScenarioError, StudyError, OutputPathError, StoreMismatch) as exc:
            print_warnings(caught)
            return None, _error(exc)
        except KeyboardInterrupt:
            print_warnings(caught)
            folder = store_path(out)
            n = len(list(folder.glob("m*.npz"))) if folder.is_dir() else 0
            print(f"canopy: interrupted: {n} finished members are kept in {folder}; run the "
                  "same command again to resume", file=sys.stderr)
            return None, 130
        except FigureError as exc:
            print_warnings(caught)
            return None, _error(exc, 1)
        except ImportError as exc:          # --scheduler without dask.distributed
            print_warnings(caught)
            return None, _error(exc)
        except (RuntimeError, ValueError, OSError) as exc:
            print_warnings(caught)
            return None, _error(exc, 1)
    print_warnings(caught)
    failed = [(int(m), str(e)) for m, s, e in zip(
        ds["member"].values.ravel(), ds["status"].values.ravel(), ds["error"].values.ravel())
        if s != "ok"]
    for m, e in failed[:10]:
        print(f"canopy: failed: member {m}: {e}", file=sys.stderr)
    if len(failed) > 10:
        print(f"canopy: failed: ... {len(failed) - 10} more (the error column of "
              f"{args.summary or out.with_name(out.stem + '_summary.csv')})", file=sys.stderr)
    if not args.quiet:
        print(f"tables: {ds.attrs['tables']}")
    return ds, (1 if failed else 0)


def _written(args, ds, what):
    out = args.output or Path(args.scenario.stem + f"_{what}.nc")
    files = [out, args.summary or out.with_name(out.stem + "_summary.csv")]
    files += [getattr(args, k) for k in ("fan", "tornado") if getattr(args, k, None)]
    ok, n = int(ds.attrs["members_ok"]), int(ds.attrs["members"])
    resumed = int(ds.attrs["members_resumed"])
    again = f", {resumed} of them from an earlier run" if resumed else ""
    return f"{ok} of {n} members ran{again}; wrote " + ", ".join(str(f) for f in files)


def cmd_sweep(args):
    """``canopy sweep``: every combination of the --vary values -> netCDF and summary CSV.
    Returns the exit code."""
    from .ensembles.members import StudyError, parse_assignment, parse_values

    try:
        vary = []
        for item in args.vary:
            key, rhs = parse_assignment(item, "--vary")
            vary.append((key, parse_values(rhs)))
    except StudyError as exc:
        return _error(exc)
    from . import sweep

    ds, code = _study_call(args, sweep, "sweep", vary=vary)
    if ds is None:
        return code
    if not args.quiet:
        print(_sweep_table(ds))
        print(_written(args, ds, "sweep"))
    return code


def _sweep_table(ds, limit=40):
    import pandas as pd

    dims = [d for d in ds["member"].dims]
    frame = ds[["member", "status"] + [v for v in ("kt_transect", "share_transmitted",
                                                   "share_vegetation", "share_breaking",
                                                   "share_friction") if v in ds]
               ].to_dataframe().reset_index()
    frame = frame[["member"] + dims + [c for c in frame.columns if c not in dims + ["member"]]]
    if len(frame) > limit:
        return (frame.head(limit).to_string(index=False, float_format=lambda v: f"{v:.4g}")
                + f"\n... {len(frame) - limit} more members in the summary table")
    return frame.to_string(index=False, float_format=lambda v: f"{v:.4g}",
                           na_rep="-") if isinstance(frame, pd.DataFrame) else str(frame)


def cmd_ensemble(args):
    """``canopy ensemble``: sampled members -> netCDF with percentiles and sensitivities,
    summary CSV, figures. Returns the exit code."""
    from .ensembles.members import StudyError, parse_assignment

    try:
        distributions = [parse_assignment(item, "--distribution") for item in args.distribution]
        correlation = {}
        for item in args.correlation:
            pair, rho = parse_assignment(item, "--correlation")
            a, sep, b = pair.partition(",")
            try:
                rho = float(rho)
            except ValueError:
                rho = None
            if not sep or not a.strip() or not b.strip() or rho is None:
                raise StudyError(f"--correlation {item!r}: write KEY_A,KEY_B=RHO, e.g. "
                                 "vegetation.blades.height,vegetation.blades.youngs_modulus=0.5")
            correlation[(a.strip(), b.strip())] = rho
        if args.samples < 2:
            raise StudyError(f"--samples {args.samples}: an ensemble needs at least 2 members")
    except StudyError as exc:
        return _error(exc)
    from . import ensemble

    ds, code = _study_call(args, ensemble, "ensemble", distributions=distributions,
                           samples=args.samples, seed=args.seed, method=args.method,
                           correlation=correlation, bootstrap=args.bootstrap, fan=args.fan,
                           tornado=args.tornado)
    if ds is None:
        return code
    if not args.quiet:
        for line in _ensemble_report(ds):
            print(line)
        print(_written(args, ds, "ensemble"))
    return code


def _ensemble_report(ds):
    """Percentiles of K_t (with their standard error) and the sensitivities, as lines."""
    q = [f"{p:g} %" for p in ds["percentile"].values]
    lines = [f"{ds.attrs['samples']} members ({ds.attrs['sampling']}, seed "
             f"{ds.attrs['seed']}): {ds.attrs['distributions']}"]
    outs = list(ds["output"].values) if "output" in ds.coords else []
    for out in outs:
        if not (out == "kt_transect" or out.startswith("kt_")):
            continue
        vals = ds[f"{out}_percentile"].values
        se = ds[f"{out}_percentile_se"].values
        lines.append(f"{out}: " + ", ".join(f"{a} {v:.4g} +- {e:.2g}"
                                            for a, v, e in zip(q, vals, se)))
    if "kt_transect" in outs:
        j = outs.index("kt_transect")
        lines.append("sensitivity of kt_transect (rank correlation / PRCC):")
        rc = ds["rank_correlation"].values[j]
        pr = ds["partial_rank_correlation"].values[j]
        for name, a, b in sorted(zip(ds["input"].values, rc, pr), key=lambda t: -abs(t[1])):
            lines.append(f"  {name}: {a:+.3f} / {b:+.3f}")
    return lines


# --------------------------------------------------------------------------------------------
def build_parser():
    """The ``canopy`` argument parser with every subcommand.

    Returns
    -------
    argparse.ArgumentParser
    """
    parser = _Parser(
        prog="canopy", description="Wave-energy dissipation by seagrass and salt-marsh canopies "
                                   "along a cross-shore transect. Exit codes: 0 success, 1 the "
                                   "run failed, 2 bad input or usage (nothing computed, "
                                   "nothing written), 130 interrupted. See docs/cli.md.")
    from . import __version__
    parser.add_argument("--version", action="version", version=f"canopy {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    _add_run(sub)
    _add_compare(sub)
    _add_calibrate(sub)
    _add_validate(sub)
    _add_sweep(sub)
    _add_ensemble(sub)
    for registrar in _EXTRA_REGISTRARS:
        registrar(sub)
    return parser


def _skip_dask_probe():
    """Keep xarray from importing dask in this process.

    With dask installed, xarray imports ``dask.array`` on the first Dataset it builds (to ask
    whether an array is a dask array; it pulls in ``scipy.fftpack``) and ``to_netcdf`` imports
    ``dask.distributed`` to ask which scheduler runs: about a second of a ``canopy run`` that
    otherwise takes one (benchmarks/bench_startup.py). No canopy command builds a dask array,
    so the command line marks dask as absent until something asks for it by name
    (:func:`canopy.waves.import_wavespectra` lifts the mark for the spectrum readers).
    ``CANOPY_DASK=1`` keeps dask visible.
    """
    import os

    if os.environ.get("CANOPY_DASK") != "1" and "dask" not in sys.modules:
        sys.modules["dask"] = None


def main(argv=None):
    """Run the command line; returns the exit code (0 success, 1 the run failed, 2 bad input
    or usage, 130 interrupted)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    if argv is None:      # the process is the command (not a test or a caller's main(argv))
        _skip_dask_probe()
    try:
        return int(args.func(args) or 0)
    except KeyboardInterrupt:
        print("canopy: interrupted (nothing half-written: outputs are renamed into place only "
              "when complete)", file=sys.stderr)
        return 130
    except BrokenPipeError:      # output piped into `head` and the like
        sys.stderr.close()
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
