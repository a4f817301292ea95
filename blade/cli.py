"""`blade` command line: solve one blade, build/inspect tables, look up effective lengths, and
validate against the paper. Parses, validates and calls the library; nothing else."""
from __future__ import annotations

import argparse
import json
import math
import re
import sys

from .console import positive_int


class UsageError(Exception):
    """A command line that cannot be run as given (exit 2, one line)."""


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line and exit 2 (argparse prints the whole usage block)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _section(text):
    from .model import SECTIONS
    if text in SECTIONS:
        return text
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: choose one of {', '.join(SECTIONS)} or "
                                         "give the factor c of I = c b d^3") from None
    if not (v > 0 and math.isfinite(v)):
        raise argparse.ArgumentTypeError(f"{text}: the factor c of I = c b d^3 must be > 0")
    return v


#: the dimensional flags of ``blade solve``: (flag, attribute, help with the unit, check)
_DIMENSIONAL = (
    ("--length", "length", "blade length l [m]", "length"),
    ("--width", "width", "blade width b [m]", "width"),
    ("--thickness", "thickness", "blade thickness d [m]", "thickness"),
    ("--youngs-modulus", "youngs_modulus", "Young's modulus E [Pa] (0.93 GPa = 0.93e9)",
     "youngs_modulus"),
    ("--density", "density", "blade material density rho_v [kg/m3] (water 1000)",
     "material_density"),
    ("--period", "period", "wave period T_w [s]", "period"),
    ("--velocity", "velocity", "orbital velocity amplitude U_w at the blade base [m/s]",
     "velocity"),
)

#: units of the printed summary figures
SUMMARY_UNITS = {
    "force_rms": "EI/l^2", "force_max": "EI/l^2", "force_mean": "EI/l^2",
    "rigid_force_rms": "EI/l^2", "rigid_force_max": "EI/l^2",
    "dissipation": "EI U_w/l^2", "rigid_dissipation": "EI U_w/l^2", "power": "EI U_w/l^2",
    "rigid_power": "EI U_w/l^2", "le_rms": "l", "le_max": "l", "le_dissipation": "l",
    "le_drag_dissipation": "l", "tip_excursion": "2 A_w", "force_rms_N": "N",
    "force_max_N": "N", "tip_excursion_m": "m", "seconds": "s",
}


def _add_solve(sub):
    p = sub.add_parser(
        "solve", help="solve one blade to its periodic state",
        description="Solve one blade, given either its dimensionless groups (--Ca --B --KC --L "
                    "[--S --rho-ratio]) or its dimensional properties in SI units (--length "
                    "--width --thickness --youngs-modulus --density --period --velocity "
                    "[--section]), not both. Forces are printed in units of EI/l^2 (and in N "
                    "for the dimensional form), effective lengths as fractions of l.")
    g = p.add_argument_group("dimensionless form")
    for name, h in (("--Ca", "Cauchy number rho b U_w^2 l^3 / (EI) [-]"),
                    ("--B", "buoyancy parameter (rho - rho_v) g b d l^3 / (EI) [-], may be < 0"),
                    ("--KC", "Keulegan-Carpenter number U_w T_w / b [-]"),
                    ("--L", "blade length over wave excursion l / A_w [-]")):
        g.add_argument(name, type=float, help=h)
    g.add_argument("--S", type=float, default=None, help="slenderness d/b [-] (default 0.02)")
    g.add_argument("--rho-ratio", type=float, default=None,
                   help="blade/water density rho_v/rho [-] (default 1)")
    d = p.add_argument_group("dimensional form (SI units)")
    for flag, _, h, _check in _DIMENSIONAL:
        d.add_argument(flag, type=float, help=h)
    d.add_argument("--section", type=_section, default=None,
                   help="'flat' (I = b d^3/12, default), 'curved-hdpe' (b d^3/6), 'cylinder' "
                        "(width = diameter) or a factor c in I = c b d^3")
    p.add_argument("--CD", type=float, default=None, help="drag coefficient (default Graham KC law)")
    p.add_argument("--CM", type=float, default=None, help="added-mass coefficient (default KC law)")
    p.add_argument("--CF", type=float, default=0.1, help="skin-friction coefficient (default 0.1)")
    p.add_argument("--added-mass", default="rate", choices=("rate", "projected"),
                   help="added-mass form: rate of change of the normal relative velocity "
                        "(default, energy-consistent) or the paper's projected acceleration")
    p.add_argument("--n", type=positive_int, default=None, help="segments along the blade")
    p.add_argument("--steps-per-period", type=positive_int, default=None,
                   help="time steps per wave period")
    p.add_argument("--fixed-resolution", action="store_true",
                   help="solve on exactly --n and --steps-per-period (no accuracy or grid "
                        "control, no steady means past the cycle cap; failures still refine "
                        "the step)")
    p.add_argument("--small-deflection", action="store_true",
                   help="solve with the small-deflection theory instead (blade.linear: frequency "
                        "domain, equivalent-linear drag; uniform sinusoid only, for stiff blades)")
    p.add_argument("--forcing", default=None, help="netCDF file with u(z, phase), w(z, phase) "
                                                   "(dimensional form only); default a sinusoid")
    p.add_argument("--phase-shift", type=float, default=0.0, help="rad, for --forcing")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.add_argument("--plot", default=None, help="write postures and F_x(t) to this figure")
    p.add_argument("-o", "--output", default=None, help="write the last cycle to netCDF")
    p.set_defaults(func=_cmd_solve)


def _check_dimensional(a):
    """The unit-slip checks of the scenario loader (:mod:`blade.plausibility`) on the
    dimensional flags: a UsageError for a value no blade has in SI units, warnings for
    suspicious ones."""
    import warnings

    from . import plausibility as P

    values = {attr: getattr(a, attr) for _, attr, _, _ in _DIMENSIONAL}
    for flag, attr, _, check in _DIMENSIONAL:
        v = values[attr]
        if not (math.isfinite(v) and v > 0):
            raise UsageError(f"{flag} {v:g}: must be a finite number > 0")
        if check == "thickness":
            findings = P.thickness(v, values["width"], flat=a.section != "cylinder")
        else:
            findings = getattr(P, check)(v)
        for level, problem, fix in P.worded(findings, flag):
            if level == "error":
                raise UsageError(f"{flag} {v:g}: {problem}. Fix: {fix}")
            warnings.warn(f"{flag} {v:g}: {problem} Fix: {fix}", P.PlausibilityWarning,
                          stacklevel=2)


def _cmd_solve(a):
    from . import solver, forcing
    from .console import check_figure_format, check_output_paths

    dims = [getattr(a, attr) for _, attr, _, _ in _DIMENSIONAL]
    dimensional = any(v is not None for v in dims)
    groups = {"--Ca": a.Ca, "--B": a.B, "--KC": a.KC, "--L": a.L, "--S": a.S,
              "--rho-ratio": a.rho_ratio}
    if dimensional:
        mixed = [k for k, v in groups.items() if v is not None]
        if mixed:
            raise UsageError(f"give either the dimensionless form or the dimensional one: "
                             f"{', '.join(mixed)} with the dimensional flags")
        missing = [f for (f, _, _, _), v in zip(_DIMENSIONAL, dims) if v is None]
        if missing:
            raise UsageError(f"the dimensional form also needs {', '.join(missing)}")
    else:
        missing = [k for k in ("--Ca", "--B", "--KC", "--L") if groups[k] is None]
        if missing:
            raise UsageError(f"give {', '.join(missing)} (or the dimensional form)")
        for flag, v in (("--section", a.section), ("--forcing", a.forcing)):
            if v is not None:
                raise UsageError(f"{flag} belongs to the dimensional form")
    if a.small_deflection and a.plot:
        raise UsageError("--plot draws time-domain postures; the small-deflection result has "
                         "none (use -o for its deflection amplitude and phase)")
    if a.small_deflection and a.forcing:
        raise UsageError("--small-deflection takes the uniform sinusoid only; drop --forcing")
    check_output_paths({"-o": a.output, "--plot": a.plot},
                       {"--forcing": a.forcing} if a.forcing else {})
    if a.plot:
        check_figure_format(a.plot)
    kw = {"CD": a.CD, "CM": a.CM, "CF": a.CF, "added_mass": a.added_mass}
    if a.fixed_resolution:
        kw["accuracy_control"] = False
    if a.n:
        kw["n"] = a.n
    if a.steps_per_period:
        kw["steps_per_period"] = a.steps_per_period
    if dimensional:
        _check_dimensional(a)
        section = a.section if a.section is not None else "flat"
        if a.small_deflection:
            from .model import dimensionless_groups
            g = dimensionless_groups(*dims, section=section)
            res = _small_deflection(a, g.Ca, g.B, g.KC, g.L, g.S, g.rho_ratio)
        else:
            f = None
            if a.forcing:
                f = forcing.measured_field(a.forcing, a.length, phase_shift=a.phase_shift)
            res = solver.solve_dimensional(*dims, section=section, forcing=f, **kw)
    else:
        S = 0.02 if a.S is None else a.S
        rho_ratio = 1.0 if a.rho_ratio is None else a.rho_ratio
        if a.small_deflection:
            res = _small_deflection(a, a.Ca, a.B, a.KC, a.L, S, rho_ratio)
        else:
            res = solver.solve(Ca=a.Ca, B=a.B, KC=a.KC, L=a.L, S=S, rho_ratio=rho_ratio, **kw)
    from .io import save_figure, write_netcdf
    if a.output:
        write_netcdf(res.to_dataset(), a.output)
    if a.plot:
        fig = res.plot(None)
        if fig is not None:
            save_figure(fig, a.plot)
    if a.json:
        print(json.dumps({**res.summary, "units": {k: u for k, u in SUMMARY_UNITS.items()
                                                   if k in res.summary}}))
    else:
        for k, v in res.summary.items():
            unit = SUMMARY_UNITS.get(k, "")
            text = f"{v:.6g}" if isinstance(v, float) else f"{v}"
            print(f"{k:>24}: {text}" + (f" {unit}" if unit else ""))
    return 0


def _small_deflection(a, Ca, B, KC, L, S, rho_ratio):
    from .linear import solve_small_deflection
    kw = {"CD": a.CD, "CM": a.CM}
    if a.n:
        kw["n"] = a.n
    return solve_small_deflection(Ca=Ca, B=B, KC=KC, L=L, S=S, rho_ratio=rho_ratio, **kw)


def _add_table(sub):
    p = sub.add_parser("table", help="build or inspect effective-length tables")
    tsub = p.add_subparsers(dest="table_cmd", required=True)
    b = tsub.add_parser("build", help="build a table (resumes an interrupted build)")
    for ax in ("Ca", "B", "L", "KC"):
        # default: the shipped table's axis; any of the three options makes a log-spaced axis
        # (with the missing ends or count taken from the shipped one)
        b.add_argument(f"--{ax}-min", type=float, default=None)
        b.add_argument(f"--{ax}-max", type=float, default=None)
        b.add_argument(f"--{ax}-points", type=positive_int, default=None)
    b.add_argument("--S", type=float, default=0.03)
    b.add_argument("--rho-ratio", type=float, default=0.9)
    b.add_argument("--n", type=positive_int, default=48)
    b.add_argument("--steps-per-period", type=positive_int, default=80)
    b.add_argument("--control-above-CaL", type=control_threshold_argument, default=_SHIPPED,
                   metavar="X|none",
                   help="solve the entries with Ca L >= X with the solver's accuracy controls "
                        "(default: the shipped table's; 'none': fixed settings everywhere)")
    b.add_argument("--reuse", action="append", default=[], metavar="TABLE.nc",
                   help="copy the entries of this table (built with the same settings) wherever "
                        "its nodes are nodes of this build, instead of solving them (repeatable)")
    b.add_argument("--workers", type=positive_int, default=None)
    b.add_argument("--scheduler", default=None, help="dask.distributed scheduler address")
    b.add_argument("-o", "--output", required=True)
    b.set_defaults(func=_cmd_table_build)
    i = tsub.add_parser("info", help="summarise a table file")
    i.add_argument("path")
    i.set_defaults(func=_cmd_table_info)
    pl = tsub.add_parser("plot", help="l_e/l against Ca L coloured by L, with the paper's fits")
    pl.add_argument("path", nargs="?", default=None, help="table file (default: shipped)")
    pl.add_argument("-o", "--output", required=True)
    pl.add_argument("--kind", default="rms", choices=["rms", "max", "dissipation"])
    pl.set_defaults(func=_cmd_table_plot)


_SHIPPED = object()   # not a string: argparse would convert a string default


def control_threshold_argument(text):
    """argparse type of ``--control-above-CaL``: :func:`blade.tables.spec.parse_control_threshold`
    with its message as argparse's error."""
    from .tables.spec import parse_control_threshold
    try:
        return parse_control_threshold(text)
    except ValueError as err:
        raise argparse.ArgumentTypeError(str(err)) from None


def _cmd_table_build(a):
    import numpy as np
    from .tables import TableSpec, build, info, kc_kinks
    shipped = TableSpec()
    axes = {}
    for ax in ("Ca", "B", "L", "KC"):
        lo, hi, n = (getattr(a, f"{ax}_{k}") for k in ("min", "max", "points"))
        if lo is None and hi is None and n is None:
            continue
        d = getattr(shipped, ax)
        lo = d[0] if lo is None else lo
        hi = d[-1] if hi is None else hi
        n = len(d) if n is None else n
        if not (0 < lo < hi) or n < 2:
            raise UsageError(f"--{ax}-min {lo:g} / --{ax}-max {hi:g} / "
                             f"--{ax}-points {n}: need 0 < min < max and at least 2 points")
        vals = np.geomspace(lo, hi, n)
        if ax == "KC":  # keep nodes on the kinks of the coefficient laws inside the range
            vals = np.union1d(vals, [k for k in kc_kinks() if lo < k < hi])
        axes[ax] = list(vals)
    control = {} if a.control_above_CaL is _SHIPPED else {"control_above_CaL": a.control_above_CaL}
    spec = TableSpec(**axes, S=a.S, rho_ratio=a.rho_ratio, n=a.n,
                     steps_per_period=a.steps_per_period, **control)
    from .console import check_output_paths
    check_output_paths({"-o": a.output}, {f"--reuse {p}": p for p in a.reuse})
    from .tables.builder import ReuseError
    try:
        ds = build(a.output, spec, workers=a.workers, scheduler=a.scheduler, reuse=a.reuse)
    except ReuseError as exc:
        raise UsageError(str(exc)) from exc
    print(info(ds))
    return 0


def _cmd_table_info(a):
    from .tables import open_table, info
    print(info(open_table(a.path)))
    return 0


def _cmd_table_plot(a):
    from .console import check_figure_format, check_output_paths
    from .plots import plot_table
    from .tables import open_table
    check_output_paths({"-o": a.output}, {"the table": a.path} if a.path else {})
    check_figure_format(a.output, "-o")
    plot_table(open_table(a.path) if a.path else None, a.output, kind=a.kind)
    print(f"wrote {a.output}")
    return 0


def _add_lookup(sub):
    p = sub.add_parser(
        "lookup", help="effective length l_e/l from the shipped table",
        description="The effective length l_e/l [-] (a fraction of the blade length) of a blade "
                    "given its dimensionless groups, interpolated in the shipped table (or a "
                    "table file), or solved with --direct. Negative values are accepted as "
                    "they are (--B -1e6).")
    for name, h in (("--Ca", "Cauchy number rho b U_w^2 l^3 / (EI) [-]"),
                    ("--B", "buoyancy parameter (rho - rho_v) g b d l^3 / (EI) [-]; the 4-D "
                            "tables cover B >= 0"),
                    ("--L", "blade length over wave excursion l / A_w [-]"),
                    ("--KC", "Keulegan-Carpenter number U_w T_w / b [-]")):
        p.add_argument(name, type=float, required=True, help=h)
    p.add_argument("--kind", default="dissipation", choices=["dissipation", "rms", "max"],
                   help="which effective length: from the dissipation (default), the RMS or "
                        "the maximum base force")
    p.add_argument("--table", default=None, help="table file (default: shipped)")
    p.add_argument("--direct", action="store_true", help="solve instead of interpolating")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_cmd_lookup)


def _cmd_lookup(a):
    import warnings
    from .tables import effective_length, open_table
    tab = open_table(a.table) if a.table else None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        v, ext = effective_length(Ca=a.Ca, B=a.B, KC=a.KC, L=a.L, kind=a.kind, table=tab,
                                  method="direct" if a.direct else "table",
                                  return_extrapolated=True)
    out = {"Ca": a.Ca, "B": a.B, "L": a.L, "KC": a.KC, "kind": a.kind, "le": float(v),
           "extrapolated": bool(ext)}
    if a.json:
        print(json.dumps(out))
    else:
        print(f"l_e/l ({a.kind}) = {float(v):.5g}" + ("  [not pure interpolation: outside the "
                                                      "table or next to a solver failure; "
                                                      "scaling-law estimate]" if ext else ""))
    return 0


def _add_validate(sub):
    from .luhar2016 import FORCINGS, PIV_ENV, PIV_FILENAME
    p = sub.add_parser(
        "validate", help="reproduce published validation cases",
        description="Reproduce published validation cases with the blade model.")
    vsub = p.add_subparsers(dest="validation", metavar="CASESET")
    vsub.required = True
    q = vsub.add_parser(
        "luhar2016", help="the 64 laboratory cases of Luhar & Nepf (2016)",
        description="Run the Luhar & Nepf (2016) laboratory cases, write a CSV of per-case "
                    "results and the figures (l_e/l vs CaL, the three detailed cases, the "
                    "excursion profile). See docs/validation.md.")
    q.add_argument("--forcing", choices=FORCINGS, default="sinusoid",
                   help="uniform sinusoid for all 64 cases (default), or the measured PIV field "
                        "for the 8 cases of T_w = 2.0 s, a_w ~ 4 cm")
    q.add_argument("-o", "--out-dir", default="out/validation",
                   help="output directory (default: out/validation)")
    q.add_argument("--n", type=positive_int, default=128, help="blade segments (default 128)")
    q.add_argument("--steps", type=positive_int, default=120,
                   help="time steps per period (default 120)")
    q.add_argument("--piv", default=None, metavar="PATH",
                   help=f"the PIV netCDF (default: search for {PIV_FILENAME}, or ${PIV_ENV})")
    q.add_argument("--ca", choices=("derived", "table1"), default="derived",
                   help="velocity scale: Table 1's U_w (derived groups, default) or the U_w that "
                        "reproduces Table 1's printed Ca")
    q.add_argument("--cases", nargs="*", metavar="CASE_ID", help="run only these cases")
    q.add_argument("--no-compare", action="store_true",
                   help="do not run the detailed cases under the other forcing")
    q.add_argument("--no-progress", action="store_true", help="no progress bar")
    q.set_defaults(func=_cmd_validate)


def _cmd_validate(a):
    import time
    from .luhar2016 import run_luhar2016, summary_lines
    t0 = time.perf_counter()
    df = run_luhar2016(a.forcing, n=a.n, steps=a.steps, progress=not a.no_progress,
                       out_dir=a.out_dir, cases=a.cases or None, piv_path=a.piv,
                       ca_source=a.ca, compare=not a.no_compare)
    for line in summary_lines(df):
        print(line)
    print(f"outputs in {a.out_dir}; total wall time {time.perf_counter() - t0:.1f} s")
    return 0


def build_parser():
    p = _Parser(prog="blade", description="Flexible-blade dynamics in waves "
                                "(Luhar & Nepf 2016) and effective-length tables. Exit codes: "
                                "0 success, 1 the solve failed, 2 bad input or usage (nothing "
                                "written), 130 interrupted. See docs/cli.md.")
    sub = p.add_subparsers(dest="cmd", required=True, parser_class=_Parser)
    _add_solve(sub)
    _add_table(sub)
    _add_lookup(sub)
    _add_validate(sub)
    return p


#: a number written with a sign, as argparse would take for an option (-1e6, -.5, -3)
_NEGATIVE = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


def negative_values_joined(argv):
    """``[..., "--B", "-1e6"]`` -> ``[..., "--B=-1e6"]``: argparse takes ``-1e6`` (unlike
    ``-1``) for an option and reports "expected one argument"."""
    out = []
    for tok in argv:
        prev = out[-1] if out else ""
        if (_NEGATIVE.match(tok) and prev.startswith("--") and "=" not in prev):
            out[-1] = f"{prev}={tok}"
        else:
            out.append(tok)
    return out


def main(argv=None):
    """Run the command line; returns the exit code (0 success, 1 the solve failed, 2 bad input
    or usage, 130 interrupted)."""
    import warnings

    from .console import OutputPathError, print_warnings

    p = build_parser()
    a = p.parse_args(negative_values_joined(sys.argv[1:] if argv is None else list(argv)))
    prog = f"blade {a.cmd}" + (f" {a.table_cmd}" if getattr(a, "table_cmd", None) else "")
    caught = []
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                return a.func(a)
            finally:
                print_warnings(caught, prog)
    except (UsageError, OutputPathError, ValueError, KeyError) as exc:
        msg = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
        print(f"{prog}: error: {msg}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into `head` and the like
        sys.stderr.close()
        return 0
    except OSError as exc:
        where = f"{exc.filename}: " if getattr(exc, "filename", None) else ""
        print(f"{prog}: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except RuntimeError as exc:   # SolverError, DivergenceError: valid input, failed solve
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"{prog}: interrupted (nothing half-written: outputs are renamed into place "
              "only when complete)", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
