"""Which solver resolution a table entry needs: the discretisation error of candidate settings
against converged solves, against Ca L, at random points of the seagrass field box.

    python benchmarks/table_resolution.py [--points 40] [--seed 3] [--candidates ...]

Every point is solved once as the reference (n = 128, 960 steps per period, the solver's grid
and step controls on: what table_vs_converged.py compares with) and once per candidate setting
(``n/steps`` fixed; ``n/steps/control`` with the solver's accuracy controls, cycle cap 150 and
3 refinements, the single-solve defaults; ``n/steps/control:C:R`` with cycle cap C and R
refinements; ``table`` the settings a :class:`blade.tables.TableSpec` with
``control_above_CaL = --table-above`` gives the entry). Printed: per
candidate the median / 95th percentile / max of |l_e / l_e,ref - 1| (dissipation effective
length) overall and per decade of Ca L, and its solve time relative to the table's (48, 80).
"""
from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np

from blade.cli import control_threshold_argument   # "none" or a positive Ca L

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

BOX = {"Ca": (10, 1e5), "B": (1, 170), "KC": (6, 1000), "L": (0.2, 70)}


def _solve(p, n, steps, control, cycles=None, refinements=None, S=0.03, rho_ratio=0.9):
    import blade
    from blade.solver import SolverError
    t = time.perf_counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            r = blade.solve(Ca=p["Ca"], B=p["B"], KC=p["KC"], L=p["L"], S=S, rho_ratio=rho_ratio,
                            CF=0.1, n=n, steps_per_period=steps,
                            max_cycles=cycles or (150 if control else 40), tol=1e-4,
                            accuracy_control=control,
                            max_refinements=(3 if control else 0) if refinements is None
                            else refinements)
        return float(r.summary["le_dissipation"]), time.perf_counter() - t
    except SolverError:
        return float("nan"), time.perf_counter() - t


def _parse(c):
    """``n/steps[/control[:cycles:refinements]]`` -> (n, steps, control, cycles, refinements)."""
    parts = c.split("/")
    n, steps = int(parts[0]), int(parts[1])
    if len(parts) < 3:
        return n, steps, False, None, None
    ctl = parts[2].split(":")
    if ctl[0] != "control" or len(ctl) not in (1, 3):
        raise SystemExit(f"candidate {c!r}: expected n/steps, n/steps/control or "
                         "n/steps/control:cycles:refinements")
    return (n, steps, True) + ((int(ctl[1]), int(ctl[2])) if len(ctl) == 3 else (None, None))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=int, default=40)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--candidates", default="48/80,48/80/control,96/160,table")
    ap.add_argument("--table-above", type=control_threshold_argument, default=1e3,
                    help="control_above_CaL of the 'table' candidate (TableSpec), or 'none'")
    a = ap.parse_args(argv)
    from blade.tables import TableSpec

    spec = TableSpec(control_above_CaL=a.table_above)
    rng = np.random.default_rng(a.seed)
    pts = [{k: float(np.exp(rng.uniform(np.log(lo), np.log(hi)))) for k, (lo, hi) in BOX.items()}
           for _ in range(a.points)]
    cands = [c.strip() for c in a.candidates.split(",")]
    ref, err, sec = [], {c: [] for c in cands}, {c: [] for c in cands}
    t0 = time.perf_counter()
    for i, p in enumerate(pts):
        r, _ = _solve(p, 128, 960, True)
        ref.append(r)
        for c in cands:
            if c == "table":
                kw = spec.solve_settings(p["Ca"], p["L"])
                v, s = _solve(p, kw["n"], kw["steps_per_period"], kw["accuracy_control"],
                              kw["max_cycles"], kw["max_refinements"])
            else:
                v, s = _solve(p, *_parse(c))
            err[c].append(abs(v / r - 1) if np.isfinite(v) and np.isfinite(r) else np.nan)
            sec[c].append(s)
        print(f"  {i + 1}/{a.points} Ca L = {p['Ca'] * p['L']:.3g}: "
              + ", ".join(f"{c} {100 * err[c][-1]:.2f} %" for c in cands), flush=True)
    cal = np.array([p["Ca"] * p["L"] for p in pts])
    ok = np.isfinite(np.array(ref))
    print(f"\n{a.points} points (seed {a.seed}), {int((~ok).sum())} references failed, "
          f"{time.perf_counter() - t0:.0f} s")
    base = np.median(sec[cands[0]])
    print(f"{'candidate':<22}{'median %':>10}{'p95 %':>8}{'max %':>8}{'failed':>8}"
          f"{'time / ' + cands[0]:>16}")
    for c in cands:
        e = np.array(err[c])[ok]
        good = e[np.isfinite(e)]
        print(f"{c:<22}{100 * np.median(good):>10.2f}{100 * np.percentile(good, 95):>8.2f}"
              f"{100 * good.max():>8.2f}{int(np.sum(~np.isfinite(e))):>8}"
              f"{np.median(sec[c]) / base:>16.2f}")
    print("\nper decade of Ca L (p95 %):")
    edges = [1, 1e2, 1e3, 1e4, 1e5, 1e8]
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = ok & (cal >= lo) & (cal < hi)
        if not m.any():
            continue
        row = [f"{lo:.0e}-{hi:.0e} ({int(m.sum())})"]
        for c in cands:
            e = np.array(err[c])[m]
            e = e[np.isfinite(e)]
            row.append(f"{c}: {100 * np.percentile(e, 95):.2f}" if e.size else f"{c}: -")
        print("  " + ", ".join(row))


if __name__ == "__main__":
    main()
