"""Total error of the shipped table against converged solves (interpolation + the table's own
discretisation), at random points inside the seagrass field ranges.

    python benchmarks/table_vs_converged.py [--points 40] [--seed 3] [--n 128] [--steps 960]
                                            [--table PATH] [--references FILE]

The table's own check (table_accuracy.py) compares against direct solves at the table's coarse
settings, which measures interpolation only; this script compares against a fine reference
(default n = 128, 960 steps per period), which is what a user's answer is worth.
`--table` scores another table file (e.g. a candidate build) instead of the shipped one;
`--references FILE` keeps the reference solves in an .npz keyed by the points, the reference
settings and the solver version, so that scoring a second table costs no solves.
Field ranges (Luhar & Nepf 2016, section 3.2): Ca 10-1.6e5 (capped at the table's 1e5),
B 1-170, KC 6-1000, L 0.2-70.
"""
import argparse
import time
import warnings

import numpy as np


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--points", type=int, default=40)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--n", type=int, default=128)
    ap.add_argument("--steps", type=int, default=960)
    ap.add_argument("--table", help="table file to score (default: the shipped table)")
    ap.add_argument("--references", help=".npz file caching the reference solves")
    a = ap.parse_args(argv)
    import blade
    from blade.solver import SolverError
    from blade.tables import default, open_table
    ds = open_table(a.table) if a.table else default()
    rng = np.random.default_rng(a.seed)
    box = {"Ca": (10, 1e5), "B": (1, 170), "KC": (6, 1000), "L": (0.2, 70)}
    pts = {k: np.exp(rng.uniform(np.log(lo), np.log(hi), a.points)) for k, (lo, hi) in box.items()}
    est, flag = blade.effective_length(Ca=pts["Ca"], B=pts["B"], L=pts["L"], KC=pts["KC"],
                                       table=ds, warn=False, return_extrapolated=True)
    t0 = time.perf_counter()
    ref = _references(a, pts, ds.attrs["S"], ds.attrs["rho_ratio"])
    failed = int(np.isnan(ref).sum())
    ok = ~np.isnan(ref)
    errs = np.abs(est[ok] / ref[ok] - 1)
    errs_clean = np.abs(est[ok & ~flag] / ref[ok & ~flag] - 1)
    e, c = errs, errs_clean
    print(f"table {a.table or 'shipped'} ({ds.attrs.get('fingerprint', '?')})")
    print(f"{a.points} field points, reference n={a.n}, {a.steps} steps/period: {failed} reference "
          f"solves failed, {time.perf_counter() - t0:.0f} s")
    print(f"all ({e.size}): median {np.median(e) * 100:.2f} %, 95th pct {np.percentile(e, 95) * 100:.1f} %, "
          f"max {e.max() * 100:.1f} %")
    if c.size:
        print(f"not flagged ({c.size}): median {np.median(c) * 100:.2f} %, 95th pct "
              f"{np.percentile(c, 95) * 100:.1f} %, max {c.max() * 100:.1f} %")


def _references(a, pts, S, rho_ratio):
    """Reference l_e/l at every point (NaN where the solve failed), from the cache when it holds
    exactly these points, settings and solver version."""
    import blade
    from blade.solver import SOLVER_VERSION, SolverError
    key = np.array([a.seed, a.points, a.n, a.steps, S, rho_ratio], dtype=float)
    if a.references:
        try:
            with np.load(a.references) as f:
                if (np.array_equal(f["key"], key) and str(f["solver_version"]) == str(SOLVER_VERSION)
                        and all(np.array_equal(f[k], v) for k, v in pts.items())):
                    print(f"references from {a.references}")
                    return f["le"]
        except FileNotFoundError:
            pass
    le = np.full(a.points, np.nan)
    for i in range(a.points):
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                r = blade.solve(Ca=pts["Ca"][i], B=pts["B"][i], KC=pts["KC"][i], L=pts["L"][i],
                                S=S, rho_ratio=rho_ratio, n=a.n, steps_per_period=a.steps,
                                max_cycles=150)
            le[i] = r.summary["le_dissipation"]
        except SolverError:
            pass
    if a.references:
        np.savez(a.references, key=key, solver_version=str(SOLVER_VERSION), le=le, **pts)
    return le


if __name__ == "__main__":
    main()
