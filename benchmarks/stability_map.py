"""Stability map of the blade solver (issue 6): where it converges, where it adapts, where it fails.

Samples
-------
* ``wide``: a seeded Latin hypercube (scipy.stats.qmc) of --points points (default 500) over
  Ca 1e-3..1e6, L 0.05..200, KC 0.5..2000, S 0.002..0.5 (log-uniform), rho_ratio 0.1..1.5
  (uniform) and B 0..1000: log-uniform over 1e-3..1e3 with the lowest twelfth of the B axis
  (1e-3..3.2e-3) mapped to B = 0 exactly, so ~8 % of the points have no buoyancy at all.
* ``field``: a second seeded Latin hypercube of --field-points points (default 150) inside the
  seagrass field ranges only (Ca 10..160000, B 1..170, KC 6..1000, L 0.2..70, log-uniform; S and
  rho_ratio as above). The wide sample puts only ~8 % of its points in that box, too few to test
  the target "every point inside the field ranges converges and agrees within 2 %".
  (Points of the wide sample that fall inside the box are flagged ``in_field`` too.)

Each point is solved at the settings under test (default: the solver defaults n=128,
steps_per_period=120, tol=1e-4) and again at twice the resolution (n and steps doubled; or at
--ref-n/--ref-steps/--ref-tol, e.g. to check cheaper settings against a tight reference). The
solver refines the step and the grid by itself where its indicators ask for it; the 2x run has
those limits (predictor, grid and time-error) quartered too (--ref-limit-scale), so that it is
twice as fine where the default run was refined as well, rather than landing on the same grid
and step.
Recorded: outcome of each run (converged / cycle_cap / time_limit / diverged = DivergenceError /
error = any other exception, with its message / nonfinite = a returned result with NaN or inf /
timeout = the backstop killed the worker), refinements and steps per period actually used,
cycles, Newton iterations per step, time, le_dissipation, le_rms, tip_excursion, and whether
le_dissipation and le_rms agree within 2 % between the two runs.

Guards: every solve gets ``max_seconds`` (--max-seconds, default 60 s for the default run;
--ref-max-seconds, default twice that, for the doubled run; a Ca 1.5e5 field blade takes 44 s to
its time-converged answer at the defaults); as a backstop each point runs in a worker process
that the parent kills (by its pid) when the point exceeds --timeout seconds (default 300); the
point is recorded as ``timeout`` and a fresh worker takes over. Two workers at most (--workers).

Rows are appended to the CSV as they complete (an interrupted sweep loses nothing; --resume
skips the points already in the file).

Outputs: docs/figures/stability_map.csv, docs/figures/stability_map.png and a summary on stdout.

Run:  python benchmarks/stability_map.py                     (500 + 150 points)
      python benchmarks/stability_map.py --quick             (120 + 60 points)
      python benchmarks/stability_map.py --resume            (continue an interrupted sweep; same
                                                        sample arguments as the first run)
      python benchmarks/stability_map.py --n 64 --steps 60 --tol 1e-3 --tag table
                                    (check other settings; writes stability_map_table.*)
      python benchmarks/stability_map.py --summary-only      (re-draw figure and counts from CSV)
"""
from __future__ import annotations

import argparse
import csv
import math
import multiprocessing as mp
import os
import sys
import time
import traceback

#: where `blade` is imported from: the working tree, or a frozen copy (BLADE_CODE_DIR=/path,
#: a directory holding blade/ and optionally a COMMIT file) so that every script of a run
#: measures the same code while the working tree changes
from _bench_common import CODE, ROOT, code_version  # noqa: E402
FIG = ROOT / "docs" / "figures"

WIDE = dict(Ca=(1e-3, 1e6), L=(0.05, 200.0), KC=(0.5, 2000.0), B=(1e-3, 1e3), S=(0.002, 0.5),
            rho_ratio=(0.1, 1.5))
FIELD = dict(Ca=(10.0, 160000.0), B=(1.0, 170.0), KC=(6.0, 1000.0), L=(0.2, 70.0))
B_ZERO_FRACTION = 1.0 / 12.0
PARAMS = ("Ca", "B", "KC", "L", "S", "rho_ratio")
AGREE_TOL = 0.02
#: the time-error limit of CSVs written before each row recorded its own (time_error_limit_a)
LEGACY_TIME_ERROR_LIMIT = 0.005
QUANT = ("le_dissipation", "le_rms", "tip_excursion")

RUN_FIELDS = ("status", "message", "seconds", "refinements", "steps_used", "n_used", "grid_error",
              "time_error", "time_error_limit", "stopped_by", "mean_error", "window_drift",
              "substeps", "cycles", "newton", "le_dissipation", "le_rms", "tip_excursion")
COLUMNS = (["id", "sample", *PARAMS, "in_field", "category", "agree", "rel_diff_diss",
            "rel_diff_rms", "rel_diff_tip", "point_seconds"]
           + [f"{k}_a" for k in RUN_FIELDS] + [f"{k}_b" for k in RUN_FIELDS])

CATEGORIES = [  # (name, colour, marker) in legend order
    ("converged, agrees within 2 %", "tab:green", "o"),
    ("converged, agrees within 2 % after refinement", "tab:olive", "o"),
    ("converged, differs > 2 % from 2x run", "tab:orange", "s"),
    ("converged, 2x run failed", "gold", "s"),
    ("cycle cap (not periodic)", "tab:purple", "^"),
    ("wall-time guard", "tab:brown", "v"),
    ("DivergenceError (clear error)", "tab:red", "X"),
    ("other error", "black", "P"),
    ("non-finite result", "magenta", "*"),
    ("timeout (killed)", "tab:gray", "D"),
]


def in_field(p):
    return all(lo <= p[k] <= hi for k, (lo, hi) in FIELD.items())


def sample(n, seed, box):
    """Latin hypercube over `box` (log-uniform except rho_ratio; B maps its lowest stratum to 0
    in the wide sample)."""
    from scipy.stats import qmc
    if n <= 0:
        return []
    u = qmc.LatinHypercube(d=len(PARAMS), seed=seed).random(n)
    pts = []
    for row in u:
        p = {}
        for j, k in enumerate(PARAMS):
            lo, hi = box[k]
            if k == "rho_ratio":
                p[k] = lo + row[j] * (hi - lo)
            elif k == "B" and box is WIDE and row[j] < B_ZERO_FRACTION:
                p[k] = 0.0
            else:
                p[k] = 10 ** (math.log10(lo) + row[j] * (math.log10(hi) - math.log10(lo)))
            p[k] = float(f"{p[k]:.6g}")
        pts.append(p)
    return pts


def points(args):
    wide = sample(args.points, args.seed, WIDE)
    fbox = dict(WIDE)
    fbox.update(FIELD)
    field = sample(args.field_points, args.seed + 1, fbox)
    out = [(f"w{i:04d}", "wide", p) for i, p in enumerate(wide)]
    out += [(f"f{i:04d}", "field", p) for i, p in enumerate(field)]
    return out


# --------------------------------------------------------------------------- worker side
def _solve_one(p, n, steps, tol, max_seconds, added_mass=None, limit_scale=1.0):
    """One solve at the settings given; ``limit_scale`` scales the solver's discretisation
    limits (a run twice as fine in time and space has about a quarter of their indicators:
    O(dt^2) global error, |theta_ss| ds^2), so that the 2x run of a point the controls refine
    lands on a finer answer, not on the same grid and step as the default run. The limit of
    the steady means (the statistical error of a blade that never repeats) is no
    discretisation error and is left as it is. (Code before the limits were solve
    parameters: run with --ref-limit-scale 1.)"""
    import warnings

    from blade import solver as S
    from blade.solver import DivergenceError, solve
    d = dict.fromkeys(RUN_FIELDS, "")
    limits = {} if limit_scale == 1.0 else dict(
        predictor_limit=S.PREDICTOR_LIMIT * limit_scale, grid_limit=S.GRID_LIMIT * limit_scale,
        time_error_limit=S.TIME_ERROR_LIMIT * limit_scale)
    if limits and hasattr(S, "GRID_ERROR_LIMIT"):   # code before the grid check has none
        limits["grid_error_limit"] = S.GRID_ERROR_LIMIT * limit_scale
    t0 = time.perf_counter()
    try:
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            form = {} if added_mass is None else {"added_mass": added_mass}
            r = solve(**p, n=n, steps_per_period=steps, tol=tol, max_seconds=max_seconds,
                      **form, **limits)
        s = r.summary
        msgs = " | ".join(str(x.message) for x in w)
        if not all(math.isfinite(float(s[q])) for q in QUANT):
            status = "nonfinite"
        elif s["converged"]:
            status = "converged"
        elif "wall-time" in msgs:
            status = "time_limit"
        else:
            status = "cycle_cap"
        d.update(status=status, message=msgs[:300], refinements=s["refinements"],
                 steps_used=s["steps_per_period"], n_used=s["n"],
                 grid_error=s.get("grid_error", ""), time_error=s.get("time_error", ""),
                 time_error_limit=limits.get("time_error_limit",
                                             getattr(S, "TIME_ERROR_LIMIT", "")),
                 stopped_by=s.get("stopped_by", ""), mean_error=s.get("mean_error", ""),
                 window_drift=s.get("window_drift", ""),
                 substeps=s.get("substeps", ""),
                 cycles=s["cycles"],
                 newton=round(s["newton_iterations_mean"], 3),
                 **{q: float(s[q]) for q in QUANT})
    except DivergenceError as e:
        d.update(status="diverged", message=str(e)[:400])
    except Exception as e:  # noqa: BLE001 - record anything else with its message
        d.update(status="error", message=f"{type(e).__name__}: {e}"[:400])
    d["seconds"] = round(time.perf_counter() - t0, 4)
    return d


def _worker(conn, settings):
    sys.path.insert(0, str(CODE))
    # compile / load the numba cache before any point is timed
    _solve_one(dict(Ca=1.0, B=0.1, KC=20.0, L=1.0, S=0.02, rho_ratio=0.9), 16, 16, 1e-2, None)
    conn.send("ready")  # the parent starts the clock of a point only after this
    while True:
        task = conn.recv()
        if task is None:
            return
        pid, p = task
        try:
            a = _solve_one(p, settings["n"], settings["steps"], settings["tol"],
                           settings["max_seconds"], settings["added_mass"])
            b = _solve_one(p, settings["ref_n"], settings["ref_steps"], settings["ref_tol"],
                           settings["ref_max_seconds"], settings["added_mass"],
                           settings["ref_limit_scale"])
            conn.send((pid, a, b, ""))
        except BaseException:  # noqa: BLE001
            conn.send((pid, None, None, traceback.format_exc()[-400:]))


# --------------------------------------------------------------------------- parent side
def classify(a, b):
    sa = a["status"] if a else "timeout"
    if sa == "converged":
        if b and b["status"] == "converged":
            ok = agree(a, b)
            if ok:
                return ("converged, agrees within 2 % after refinement" if a["refinements"]
                        else "converged, agrees within 2 %")
            return "converged, differs > 2 % from 2x run"
        return "converged, 2x run failed"
    return {"cycle_cap": "cycle cap (not periodic)", "time_limit": "wall-time guard",
            "diverged": "DivergenceError (clear error)", "error": "other error",
            "nonfinite": "non-finite result", "timeout": "timeout (killed)"}[sa]


def rel(x, y):
    try:
        x, y = float(x), float(y)
    except (TypeError, ValueError):
        return float("nan")
    return abs(x / y - 1.0) if y != 0 else (0.0 if x == 0 else float("inf"))


def agree(a, b):
    return (rel(a["le_dissipation"], b["le_dissipation"]) <= AGREE_TOL
            and rel(a["le_rms"], b["le_rms"]) <= AGREE_TOL)


def make_row(pid, kind, p, a, b, secs):
    row = dict(id=pid, sample=kind, **p, in_field=in_field(p))
    row["category"] = classify(a, b)
    both = bool(a and b and a["status"] == "converged" and b["status"] == "converged")
    row["agree"] = agree(a, b) if both else ""
    for k, q in (("diss", "le_dissipation"), ("rms", "le_rms"), ("tip", "tip_excursion")):
        row[f"rel_diff_{k}"] = (f"{rel(a[q], b[q]):.3e}" if a and b and a[q] != "" and b[q] != ""
                                else "")
    row["point_seconds"] = round(secs, 3)
    for tag, d in (("a", a), ("b", b)):
        for k in RUN_FIELDS:
            row[f"{k}_{tag}"] = (d or {}).get(k, "") if d else ("timeout" if k == "status" else "")
    return row


def sweep(args, csv_path):
    todo = points(args)
    done = set()
    if args.resume and csv_path.is_file():
        with open(csv_path) as f:
            done = {r["id"] for r in csv.DictReader(f)}
    todo = [t for t in todo if t[0] not in done]
    new_file = not (args.resume and csv_path.is_file())
    fh = open(csv_path, "w" if new_file else "a", newline="")
    wr = csv.DictWriter(fh, fieldnames=COLUMNS)
    if new_file:
        wr.writeheader()
        fh.flush()
    settings = dict(n=args.n, steps=args.steps, tol=args.tol, max_seconds=args.max_seconds,
                    ref_max_seconds=args.ref_max_seconds,
                    ref_n=args.ref_n, ref_steps=args.ref_steps, ref_tol=args.ref_tol,
                    added_mass=args.added_mass, ref_limit_scale=args.ref_limit_scale)
    ctx = mp.get_context("spawn")
    nw = max(1, min(args.workers, 2, len(todo)))

    def start():
        parent, child = ctx.Pipe()
        proc = ctx.Process(target=_worker, args=(child, settings), daemon=True)
        proc.start()
        # wait for the import and numba cache load (or compilation) before timing any point
        if not parent.poll(600) or parent.recv() != "ready":
            proc.kill()
            raise RuntimeError("a stability-map worker did not start within 600 s")
        return dict(proc=proc, conn=parent, task=None, t0=0.0)

    workers = [start() for _ in range(nw)]
    queue = list(todo)
    total = len(todo)
    ndone = 0
    t_start = time.perf_counter()
    print(f"{total} points to do ({len(done)} already in {csv_path.name}), {nw} workers, "
          f"settings n={args.n} steps={args.steps} tol={args.tol:g}, max_seconds "
          f"{args.max_seconds:g}/{args.ref_max_seconds:g}, backstop {args.timeout:g} s",
          flush=True)
    try:
        while queue or any(w["task"] for w in workers):
            for w in workers:
                if w["task"] is None and queue:
                    w["task"] = queue.pop(0)
                    w["t0"] = time.perf_counter()
                    w["conn"].send((w["task"][0], w["task"][2]))
            busy = [w for w in workers if w["task"] is not None]
            ready = mp.connection.wait([w["conn"] for w in busy], timeout=1.0)
            now = time.perf_counter()
            for w in busy:
                pid, kind, p = w["task"]
                if w["conn"] in ready:
                    try:
                        rpid, a, b, err = w["conn"].recv()
                    except (EOFError, OSError):
                        rpid, a, b, err = pid, None, None, "worker died"
                    if a is None:
                        a = dict.fromkeys(RUN_FIELDS, "")
                        a.update(status="error", message=f"worker failure: {err}"[:400])
                    row = make_row(pid, kind, p, a, b, now - w["t0"])
                elif now - w["t0"] > args.timeout or not w["proc"].is_alive():
                    reason = "backstop timeout" if w["proc"].is_alive() else "worker died"
                    w["proc"].kill()  # only this worker, by its own handle
                    w["proc"].join(5)
                    row = make_row(pid, kind, p, None, None, now - w["t0"])
                    row["message_a"] = f"{reason} after {now - w['t0']:.1f} s"
                    w.update(start())
                else:
                    continue
                wr.writerow(row)
                fh.flush()
                w["task"] = None
                ndone += 1
                if ndone % 25 == 0 or ndone == total:
                    el = time.perf_counter() - t_start
                    print(f"  {ndone}/{total} points, {el:.0f} s elapsed, "
                          f"~{el / ndone * (total - ndone):.0f} s to go", flush=True)
    finally:
        for w in workers:
            try:
                w["conn"].send(None)
            except (OSError, BrokenPipeError):
                pass
            w["proc"].join(5)
            if w["proc"].is_alive():
                w["proc"].kill()
        fh.close()
    return time.perf_counter() - t_start


# --------------------------------------------------------------------------- report
def report(csv_path, png_path, settings_label):
    import pandas as pd
    df = pd.read_csv(csv_path, keep_default_na=False, na_values=[""])
    df["in_field"] = df["in_field"].astype(str) == "True"
    names = [c[0] for c in CATEGORIES]
    print(f"\n== Outcome counts ({settings_label}); 'agrees' = le_dissipation and le_rms within "
          "2 % of the comparison run (default: n and steps doubled)")
    groups = [("all points", df), ("wide sample", df[df["sample"] == "wide"]),
              ("  inside the field ranges", df[(df["sample"] == "wide") & df.in_field]),
              ("  outside the field ranges", df[(df["sample"] == "wide") & ~df.in_field]),
              ("field sample (all inside)", df[df["sample"] == "field"]),
              ("inside the field ranges, both samples", df[df.in_field])]
    w = max(len(x) for x in names) + 2
    print(f"{'':<{w}}" + "".join(f"{g[0][:22]:>24}" for g in groups))
    for name in names:
        print(f"{name:<{w}}" + "".join(f"{int((g[1].category == name).sum()):>24}"
                                       for g in groups))
    print(f"{'total':<{w}}" + "".join(f"{len(g[1]):>24}" for g in groups))

    fld = df[df.in_field]
    good = fld.category.isin(names[:2])
    print(f"\ntarget (every point inside the field ranges converges and agrees within 2 %): "
          f"{int(good.sum())}/{len(fld)} -> {'MET' if good.all() else 'NOT MET'}")
    out = df[~df.in_field]
    bad_out = out[out.category.isin(["non-finite result", "timeout (killed)", "other error"])]
    print(f"outside the field ranges: {len(out)} points; never NaN / never hang / only clear "
          f"errors: {'yes' if len(bad_out) == 0 else f'NO ({len(bad_out)} points)'}")

    conv = df[df.status_a == "converged"]
    print(f"\nrefinements used by the default run (converged points, {len(conv)}): " +
          ", ".join(f"{int(k)}x: {int(v)}" for k, v in
                    pd.to_numeric(conv.refinements_a).value_counts().sort_index().items()))
    if "time_error_a" in conv:  # CSVs before the time-step check have no such column
        te = pd.to_numeric(conv.time_error_a, errors="coerce")
        limit = (pd.to_numeric(conv.time_error_limit_a, errors="coerce")
                 if "time_error_limit_a" in conv else pd.Series(LEGACY_TIME_ERROR_LIMIT,
                                                                 index=conv.index))
        checked = te.notna()
        if checked.any():
            print(f"time-step check (default runs whose step the control refined): "
                  f"{int(checked.sum())} runs; estimated le error median "
                  f"{100 * te[checked].median():.2g} %, max {100 * te[checked].max():.2g} %; "
                  f"above their limit: {int((te[checked] > limit[checked]).sum())}")
    if "stopped_by_a" in df:   # CSVs before the steady means have no such column
        sm = df[df.stopped_by_a == "steady_means"]
        if len(sm):
            me = pd.to_numeric(sm.mean_error_a, errors="coerce")
            print(f"steady means (default runs that never repeat, averaged past the cycle "
                  f"cap): {len(sm)} ({', '.join(sm.id)}); standard error max "
                  f"{100 * me.max():.2g} %; cycles in all (the cap's included) "
                  f"{int(pd.to_numeric(sm.cycles_a).min())}-"
                  f"{int(pd.to_numeric(sm.cycles_a).max())}")
    if "grid_error_a" in df:   # CSVs before the grid check have no such column
        ge = pd.to_numeric(df.grid_error_a, errors="coerce")
        if ge.notna().any():
            print(f"grid check (default runs): {int(ge.notna().sum())} runs, "
                  f"{int((ge.notna() & df.in_field).sum())} inside the field; largest estimate "
                  f"inside the field {100 * ge[df.in_field].max():.2g} %, outside "
                  f"{100 * ge[~df.in_field].max():.2g} %")
    secs = pd.to_numeric(df.seconds_a, errors="coerce")
    secb = pd.to_numeric(df.seconds_b, errors="coerce")
    print(f"time per default run: median {secs.median():.3f} s, 90 % {secs.quantile(.9):.3f} s, "
          f"max {secs.max():.2f} s; 2x run: median {secb.median():.3f} s, max {secb.max():.2f} s")
    cyc = pd.to_numeric(conv.cycles_a, errors="coerce")
    print(f"cycles to periodic state (converged default runs): median {cyc.median():.0f}, "
          f"90 % {cyc.quantile(.9):.0f}, max {cyc.max():.0f}")
    d = pd.to_numeric(df.rel_diff_diss, errors="coerce")
    r_ = pd.to_numeric(df.rel_diff_rms, errors="coerce")
    both = pd.concat([d, r_], axis=1).max(axis=1)
    for lab, m in (("inside field", df.in_field), ("outside", ~df.in_field)):
        x = both[m].dropna()
        if len(x):
            print(f"difference to the 2x run, {lab}: median {100 * x.median():.3f} %, 95 % "
                  f"{100 * x.quantile(.95):.3f} %, max {100 * x.max():.3f} %")

    fails = df[~df.category.isin(names[:2])]
    if len(fails):
        print(f"\n== Points that did not converge-and-agree ({len(fails)}), worst first by "
              "category")
        cols = ["id", "in_field", *PARAMS, "category", "rel_diff_diss", "rel_diff_rms",
                "refinements_a", "cycles_a", "status_b", "message_a"]
        order = {n: i for i, n in enumerate(names)}
        fails = fails.assign(_o=fails.category.map(order)).sort_values(["_o", "Ca"],
                                                                        ascending=[False, True])
        with pd.option_context("display.width", 250, "display.max_colwidth", 120,
                               "display.max_rows", 400):
            print(fails[cols].to_string(index=False))
    figure(df, png_path, settings_label)
    print(f"\nwrote {png_path.relative_to(ROOT)}")


def figure(df, path, settings_label):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    fig, axs = plt.subplots(2, 2, figsize=(15, 12))
    axes = [axs[0, 0], axs[0, 1], axs[1, 1], axs[1, 0]]
    for ax, (title, sub) in zip(axes[:2], (("wide Latin hypercube", df[df["sample"] == "wide"]),
                                           ("field-range Latin hypercube",
                                            df[df["sample"] == "field"]))):
        for name, col, mk in CATEGORIES:
            s = sub[sub.category == name]
            if len(s):
                ax.scatter(s.Ca, s.L, c=col, marker=mk, s=22 if mk != "*" else 60,
                           edgecolor="k" if not name.startswith("converged, agrees") else "none",
                           linewidth=0.4, label=f"{name} ({len(s)})", zorder=3)
        ax.add_patch(Rectangle((FIELD["Ca"][0], FIELD["L"][0]), FIELD["Ca"][1] - FIELD["Ca"][0],
                               FIELD["L"][1] - FIELD["L"][0], fill=False, ls="--", lw=1.2,
                               ec="0.3", zorder=2))
        ax.text(FIELD["Ca"][0] * 1.3, FIELD["L"][1] * 1.15, "field Ca, L ranges", fontsize=8,
                color="0.3")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("Ca")
        ax.set_ylabel("L = l / A_w")
        ax.set_title(f"{title}: outcome ({len(sub)} points)", fontsize=10)
        ax.grid(True, which="major", alpha=0.25)
        ax.legend(fontsize=7, loc="lower left", framealpha=0.85)
    axes[0].set_xlim(5e-4, 2e6)
    axes[0].set_ylim(0.03, 350)
    # third panel: refinements and time of the default run
    ax = axes[2]
    conv = df[df.status_a.isin(["converged", "cycle_cap", "time_limit"])]
    import pandas as pd
    refn = pd.to_numeric(conv.refinements_a, errors="coerce").fillna(0)
    secs = pd.to_numeric(conv.seconds_a, errors="coerce")
    sc = ax.scatter(conv.Ca, conv.L, c=secs, s=10 + 30 * refn, cmap="viridis",
                    norm=matplotlib.colors.LogNorm(vmin=max(secs.min(), 1e-3),
                                                   vmax=max(secs.max(), 1e-2)),
                    edgecolor="k", linewidth=0.2)
    fig.colorbar(sc, ax=ax, label="time of the default run [s]")
    for k in (1, 2, 3):
        ax.scatter([], [], s=10 + 30 * k, c="w", edgecolor="k", label=f"{k} refinement(s)")
    ax.legend(fontsize=7, loc="lower left")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("Ca")
    ax.set_ylabel("L")
    ax.set_title("run time (colour) and time-step refinements (size), both samples",
                 fontsize=10)
    ax.grid(True, which="major", alpha=0.25)
    # fourth panel: the plane that separates the failures, buoyancy over drag vs L
    ax = axes[3]
    bca = (df.B.clip(lower=1e-7) / df.Ca)
    for name, col, mk in CATEGORIES:
        m = df.category == name
        if m.any():
            ax.scatter(bca[m], df.L[m], c=col, marker=mk, s=18 if mk != "*" else 50,
                       edgecolor="k" if not name.startswith("converged, agrees") else "none",
                       linewidth=0.3, label=f"{name} ({int(m.sum())})", zorder=3)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("B / Ca (buoyancy over drag; B = 0 plotted at 1e-7 / Ca)")
    ax.set_ylabel("L")
    ax.set_title("both samples: outcome over B/Ca x L", fontsize=10)
    ax.grid(True, which="major", alpha=0.25)
    ax.legend(fontsize=7, loc="lower right", framealpha=0.85)
    fig.suptitle(f"Blade solver stability map at {settings_label}; the dashed box is the field "
                 "Ca x L range (the field box also needs B 1-170, KC 6-1000)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=int, default=None, help="wide-sample size (default 500)")
    ap.add_argument("--field-points", type=int, default=None,
                    help="field-range sample size (default 150)")
    ap.add_argument("--quick", action="store_true", help="120 wide + 60 field points")
    ap.add_argument("--seed", type=int, default=2016)
    ap.add_argument("--n", type=int, default=128)
    ap.add_argument("--steps", type=int, default=120)
    ap.add_argument("--tol", type=float, default=1e-4)
    ap.add_argument("--ref-n", type=int, default=None, help="comparison run (default 2 n)")
    ap.add_argument("--ref-steps", type=int, default=None, help="comparison run (default 2 steps)")
    ap.add_argument("--ref-tol", type=float, default=None, help="comparison run (default tol)")
    ap.add_argument("--ref-limit-scale", type=float, default=0.25,
                    help="the comparison run's predictor, grid and time-error limits over the "
                         "solver's "
                         "(default 1/4: twice as fine in dt and ds)")
    ap.add_argument("--max-seconds", type=float, default=60.0,
                    help="solver wall-time guard of the default run")
    ap.add_argument("--ref-max-seconds", type=float, default=None,
                    help="solver wall-time guard of the 2x run (default 2x --max-seconds)")
    ap.add_argument("--timeout", type=float, default=300.0, help="backstop per point [s]")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--added-mass", default=None, choices=("rate", "projected"),
                    help="form of the added-mass force (default: the solver's, "
                         "blade.solve(added_mass=))")
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--tag", default="", help="suffix of the output files")
    ap.add_argument("--summary-only", action="store_true")
    args = ap.parse_args(argv)
    if args.points is None:
        args.points = 120 if args.quick else 500
    if args.field_points is None:
        args.field_points = 60 if args.quick else 150
    args.ref_n = args.ref_n or 2 * args.n
    args.ref_steps = args.ref_steps or 2 * args.steps
    args.ref_tol = args.ref_tol or args.tol
    args.ref_max_seconds = args.ref_max_seconds or 2 * args.max_seconds
    FIG.mkdir(parents=True, exist_ok=True)
    tag = f"_{args.tag}" if args.tag else ""
    csv_path = FIG / f"stability_map{tag}.csv"
    png_path = FIG / f"stability_map{tag}.png"
    label = f"n={args.n}, {args.steps} steps/period, tol={args.tol:g}"
    if args.added_mass is not None:
        label += f", added_mass={args.added_mass}"
    if (args.ref_n, args.ref_steps, args.ref_tol) != (2 * args.n, 2 * args.steps, args.tol):
        label += (f" (compared with n={args.ref_n}, {args.ref_steps} steps/period, "
                  f"tol={args.ref_tol:g})")
    print(f"Blade solver stability map: {args.points} wide + {args.field_points} field points, "
          f"seed {args.seed}, {label}; machine: {os.cpu_count()} cores, load "
          f"{os.getloadavg()[0]:.2f}")
    print(f"code: {code_version()}")
    if not args.summary_only:
        el = sweep(args, csv_path)
        print(f"sweep took {el:.0f} s")
    report(csv_path, png_path, label)


if __name__ == "__main__":
    main()
