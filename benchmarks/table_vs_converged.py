"""Total error of the shipped table against converged solves (interpolation + the table's own
discretisation), at random points inside the seagrass field ranges.

    python benchmarks/table_vs_converged.py [--points 40] [--seed 3] [--n 128] [--steps 960]
                                            [--sample POINTS:SEED]... [--table PATH]...
                                            [--references FILE.npz] [--split] [--by-axis K]
                                            [--figure PNG]

The table's own check (table_accuracy.py) compares against direct solves at the table's coarse
settings, which measures interpolation only; this script compares against a fine reference
(default n = 128, 960 steps per period), which is what a user's answer is worth.
`--table` scores other table files (e.g. a candidate build and the previous table, side by
side) instead of the shipped one; `--figure` plots their errors against Ca L;
`--references FILE` keeps the reference solves in an .npz keyed by the points, the reference
settings and the solver version, so that scoring a second table costs no solves; `--split`
also solves each point at each table's own settings (cached beside `--references`) and splits
the error into interpolation and discretisation. `--sample POINTS:SEED` (repeatable) scores
several samples, each reported, then pooled (its percentiles are what docs/tables.md quotes);
name the cache per sample, e.g. `--references refs_{points}_s{seed}.npz`. `--by-axis K` (with
`--split`) takes the K points of largest total error and, at each, interpolates linearly in
log along one axis at a time between its two bracketing nodes, the other three groups at the
point's own values (2 solves per axis at the table's settings): which axis's node spacing the
interpolation error comes from, and so where a refinement pays; and the same with that axis's
spacing halved (its geometric midpoint solved too: 3 solves per axis), what the refinement
would give there.
Field ranges (Luhar & Nepf 2016, section 3.2): Ca 10-1.6e5 (capped at the table's 1e5),
B 1-170, KC 6-1000, L 0.2-70.
"""
import argparse
import itertools
import time
import warnings

import numpy as np


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--points", type=int, default=40)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--n", type=int, default=128)
    ap.add_argument("--steps", type=int, default=960)
    ap.add_argument("--table", action="append",
                    help="table file to score (repeatable; default: the shipped table)")
    ap.add_argument("--sample", action="append", type=_points_seed, metavar="POINTS:SEED",
                    help="score on this sample instead of --points/--seed (repeatable: each "
                         "sample is reported, then all pooled)")
    ap.add_argument("--references", help=".npz file caching the reference solves ({points} and "
                                         "{seed} in the name: one file per sample)")
    ap.add_argument("--figure", help="PNG: each table's error against Ca L")
    ap.add_argument("--split", action="store_true",
                    help="also solve each point at each table's own settings, to split its error "
                         "into interpolation (table vs that solve) and discretisation (that "
                         "solve vs the reference); kept beside --references")
    ap.add_argument("--by-axis", type=int, default=0, metavar="K",
                    help="with --split: the interpolation error along each axis alone at the K "
                         "points of largest total error, at the table's node spacing and at "
                         "half of it (12 solves per point)")
    a = ap.parse_args(argv)
    if a.by_axis < 0:
        ap.error(f"--by-axis {a.by_axis}: the number of points, 0 or more")
    if a.by_axis and not a.split:
        ap.error("--by-axis needs --split (the solve at the table's settings at each point)")
    if a.references and not a.references.endswith(".npz"):
        ap.error(f"--references {a.references}: the cache is an .npz file; name it *.npz")
    from blade.tables import default, open_table
    tables = [(path, open_table(path)) for path in a.table] if a.table else [("shipped", default())]
    S, rho_ratio = (tables[0][1].attrs[k] for k in ("S", "rho_ratio"))
    if any((ds.attrs["S"], ds.attrs["rho_ratio"]) != (S, rho_ratio) for _, ds in tables):
        raise SystemExit("the tables differ in S or rho_ratio: score them against separate references")
    samples = a.sample or [(a.points, a.seed)]
    if (len(samples) > 1 and a.references
            and not ("{points}" in a.references and "{seed}" in a.references)):
        ap.error(f"--references {a.references}: with several --sample, name the cache per "
                 "sample with {points} and {seed} (e.g. refs_{points}_s{seed}.npz)")
    pooled = {name: [] for name, _ in tables}
    for points, seed in samples:
        b = argparse.Namespace(**{**vars(a), "points": points, "seed": seed})
        if a.references:
            b.references = a.references.format(points=points, seed=seed)
        for name, e, CaL in _score(b, tables, S, rho_ratio):
            pooled[name].append((e, CaL))
    if len(samples) > 1:
        print(f"pooled over the {len(samples)} samples:")
        for name, ds in tables:
            e = np.concatenate([x for x, _ in pooled[name]])
            print(f"  table {name} ({ds.attrs.get('fingerprint', '?')}), {e.size} points: median "
                  f"{np.median(e) * 100:.2f} %, 95th pct {np.percentile(e, 95) * 100:.2f} %, "
                  f"max {e.max() * 100:.1f} %, {int(np.sum(e > 0.02))} above 2 %")
    if a.figure:
        _figure(a, tables, {name: (np.concatenate([x for x, _ in v]),
                                   np.concatenate([c for _, c in v])) for name, v in pooled.items()},
                samples)


def _points_seed(text):
    """argparse type of --sample: 'POINTS:SEED', two integers, POINTS > 0."""
    try:
        points, seed = (int(x) for x in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected POINTS:SEED, e.g. 120:4") from None
    if points <= 0:
        raise argparse.ArgumentTypeError(f"{text!r}: the number of points must be positive")
    return points, seed


def _sample(points, seed):
    """``points`` random points of the field box, log-uniform in each group."""
    rng = np.random.default_rng(seed)
    box = {"Ca": (10, 1e5), "B": (1, 170), "KC": (6, 1000), "L": (0.2, 70)}
    return {k: np.exp(rng.uniform(np.log(lo), np.log(hi), points)) for k, (lo, hi) in box.items()}


def _score(a, tables, S, rho_ratio):
    """Score each table on the sample (a.points, a.seed); print its figures and yield (name,
    errors, Ca L) over the points whose reference solved."""
    import blade
    pts = _sample(a.points, a.seed)
    t0 = time.perf_counter()
    ref = _references(a, pts, S, rho_ratio)
    ok = ~np.isnan(ref)
    print(f"{a.points} field points (seed {a.seed}), reference n={a.n}, {a.steps} steps/period: "
          f"{int((~ok).sum())} reference solves failed, {time.perf_counter() - t0:.0f} s")
    for name, ds in tables:
        est, flag = blade.effective_length(Ca=pts["Ca"], B=pts["B"], L=pts["L"], KC=pts["KC"],
                                           table=ds, warn=False, return_extrapolated=True)
        e = np.abs(est[ok] / ref[ok] - 1)
        c = np.abs(est[ok & ~flag] / ref[ok & ~flag] - 1)
        print(f"table {name} ({ds.attrs.get('fingerprint', '?')}, control above Ca L = "
              f"{ds.attrs.get('control_above_CaL', 'none')})")
        if e.size == 0:
            print("  no reference solved: nothing to score")
            continue
        print(f"  all ({e.size}): median {np.median(e) * 100:.2f} %, 95th pct "
              f"{np.percentile(e, 95) * 100:.2f} %, max {e.max() * 100:.1f} %, "
              f"{int(np.sum(e > 0.02))} above 2 %")
        if 0 < c.size < e.size:
            print(f"  not flagged ({c.size}): median {np.median(c) * 100:.2f} %, 95th pct "
                  f"{np.percentile(c, 95) * 100:.2f} %, max {c.max() * 100:.1f} %")
        if a.split:
            own = _own_settings(a, pts, ds)
            both = ok & ~np.isnan(own)
            for what, x in (() if not both.any() else
                            (("interpolation (table / solve at its settings)", est[both] / own[both]),
                             ("discretisation (solve at its settings / reference)",
                              own[both] / ref[both]))):
                x = np.abs(x - 1)
                print(f"  {what}: median {np.median(x) * 100:.2f} %, 95th pct "
                      f"{np.percentile(x, 95) * 100:.2f} %, max {x.max() * 100:.1f} %")
            if a.by_axis:
                _by_axis(a.by_axis, pts, ds, est, own, ref, ok & ~np.isnan(own))
        yield name, e, (pts["Ca"] * pts["L"])[ok]


def _by_axis(k, pts, ds, est, own, ref, ok):
    """At the k points of largest total error: the 1-D interpolation error along each axis alone
    (linear in log between the bracketing nodes, the other groups exact) against the solve at the
    table's settings at the point, at the table's node spacing and at half of it."""
    from blade.tables.direct import solve_point
    axes = ("Ca", "B", "L", "KC")
    total = np.where(ok, np.abs(est / ref - 1), -1.0)
    worst = [i for i in np.argsort(total)[::-1][:k] if total[i] >= 0]
    print(f"  the {len(worst)} points of largest total error, and the 1-D interpolation error "
          "along each axis alone (linear in log between the bracketing nodes), at the table's "
          "spacing / at half of it:")
    print("      Ca        B        L       KC     Ca L   total  interp  discr |"
          + "".join(f" {ax:>13}" for ax in axes))

    def along(i, ax, x):
        p = {c: float(pts[c][i]) for c in axes}
        p[ax] = float(x)
        return solve_point(**p, spec=dict(ds.attrs))[2]

    def line(x, x0, x1, v0, v1):
        t = np.log(x / x0) / np.log(x1 / x0)
        return np.exp((1 - t) * np.log(v0) + t * np.log(v1))

    for i in worst:
        cols = []
        for ax in axes:
            nodes = ds[ax].values
            j = int(np.clip(np.searchsorted(nodes, pts[ax][i]), 1, nodes.size - 1))
            x, lo, hi = pts[ax][i], nodes[j - 1], nodes[j]
            mid = np.sqrt(lo * hi)
            v_lo, v_mid, v_hi = (along(i, ax, z) for z in (lo, mid, hi))
            full = line(x, lo, hi, v_lo, v_hi)
            half = line(x, lo, mid, v_lo, v_mid) if x <= mid else line(x, mid, hi, v_mid, v_hi)
            cols.append(" ".join(f"{abs(v / own[i] - 1) * 100:5.2f}%" if np.isfinite(v) else
                                 "  fail" for v in (full, half)))
        print(f"  {pts['Ca'][i]:8.3g} {pts['B'][i]:8.3g} {pts['L'][i]:8.3g} {pts['KC'][i]:8.3g} "
              f"{pts['Ca'][i] * pts['L'][i]:8.2g} {total[i] * 100:6.2f}% "
              f"{abs(est[i] / own[i] - 1) * 100:6.2f}% {abs(own[i] / ref[i] - 1) * 100:6.2f}% |"
              + "".join(f" {c}" for c in cols))


def _figure(a, tables, errors, samples):
    """Each table's error against Ca L over all scored points (pooled over the samples)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for (name, ds), m in zip(tables, itertools.cycle("os^vDx")):
        e, CaL = errors[name]
        lab = (f"{name}: controls above Ca L = {ds.attrs['control_above_CaL']:g}"
               if "control_above_CaL" in ds.attrs else f"{name}: fixed settings")
        ax.loglog(CaL, 100 * e + 1e-3, m, mfc="none",
                  label=f"{lab} (p95 {np.percentile(e, 95) * 100:.2f} %)")
    ax.axhline(2, color="k", lw=0.8, ls="--")
    n = len(next(iter(errors.values()))[0])
    seeds = ", ".join(str(seed) for _, seed in samples)
    ax.set(xlabel="Ca L", ylabel="|table / converged solve - 1|  [%]",
           title=f"{n} random seagrass field points (seed{'s' if len(samples) > 1 else ''} {seeds})")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.figure, dpi=120)
    print(f"wrote {a.figure}")


def _own_settings(a, pts, ds):
    """l_e/l solved at the table's own settings at every point (NaN where it failed), cached
    beside the references by the table's fingerprint."""
    from blade.solver import SOLVER_VERSION
    from blade.tables.direct import solve_point
    # the fingerprint holds the solver version the table was built with, not today's
    cache = (f"{a.references[:-4]}_own_{ds.attrs['fingerprint']}_solver{SOLVER_VERSION}.npz"
             if a.references else None)
    return _cached(cache, pts, lambda: np.array([
        solve_point(Ca=pts["Ca"][i], B=pts["B"][i], KC=pts["KC"][i], L=pts["L"][i],
                    spec=dict(ds.attrs))[2] for i in range(a.points)]), what="own-settings solves")


def _references(a, pts, S, rho_ratio):
    """Reference l_e/l at every point (NaN where the solve failed), from the cache when it holds
    exactly these points, settings and solver version."""
    import blade
    from blade.solver import SOLVER_VERSION, SolverError

    def solve_all():
        le = np.full(a.points, np.nan)
        for i in range(a.points):
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    r = blade.solve(Ca=pts["Ca"][i], B=pts["B"][i], KC=pts["KC"][i],
                                    L=pts["L"][i], S=S, rho_ratio=rho_ratio, n=a.n,
                                    steps_per_period=a.steps, max_cycles=150)
                le[i] = r.summary["le_dissipation"]
            except SolverError:
                pass
        return le

    key = {"key": np.array([a.seed, a.points, a.n, a.steps, S, rho_ratio], dtype=float),
           "solver_version": np.array(str(SOLVER_VERSION))}
    return _cached(a.references, pts, solve_all, key, what="references")


def _cached(path, pts, compute, key=None, *, what):
    """``compute()`` (l_e/l at the points ``pts``), or its result from the .npz ``path`` when that
    holds exactly these points and ``key`` arrays; a new result replaces the file atomically.
    ``path`` None: no cache."""
    import zipfile
    key = key or {}
    if path:
        try:
            with np.load(path) as f:
                if all(k in f.files and np.array_equal(f[k], v)
                       for k, v in {**key, **pts}.items()):
                    print(f"{what} from {path}")
                    return f["le"]
            print(f"{path} holds other points or settings: replacing it")
        except FileNotFoundError:
            pass
        except (zipfile.BadZipFile, EOFError, ValueError, OSError) as exc:
            print(f"{path} is unreadable ({exc}): replacing it")
    le = compute()
    if path:
        from blade.io import atomic_path
        with atomic_path(path, ".tmp.npz") as tmp:   # np.savez appends .npz to other names
            np.savez(tmp, le=le, **key, **pts)
    return le


if __name__ == "__main__":
    main()
