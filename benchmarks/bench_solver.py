"""Blade-solver benchmark (issue 2): the paper's 20 cm HDPE blade in the T = 2 s, a = 4 cm waves.

Case: Ca = 36, B = 0.15, KC = 20.6, L = 3.03, S = 0.02, rho_ratio = 0.95 (Luhar & Nepf 2016,
Table 1), sinusoidal forcing, from rest to the periodic state (default tol = 1e-4), at N = 512
segments and 120 steps per period (the paper's resolution; target <= 30 ms) and at the default
N = 128; each with the default coarse-to-fine warm start and with ``warm_start=False`` (the
whole transient on the fine grid), whose ratio and agreement are printed.

What is measured
----------------
* compile time: the first call in a fresh Python process, twice --
  (a) numba cache *cleared* (``NUMBA_CACHE_DIR`` pointed at an empty temporary directory, so
      nothing under ``blade/__pycache__`` is touched): full JIT compilation;
  (b) numba cache *warm* (the normal on-disk cache): the cost of loading the cached machine code.
  Compile (load) time = first call - median of the following calls in the same process.
* run time: median (and min / max) of ``--runs`` calls (default 7) after a warm-up call, both the
  solver's own ``summary['seconds']`` and the wall time around ``blade.solve`` (which includes
  building the result object), and the thread CPU time of the same call (``cpu``: what the call
  costs when another job shares the core).
* where the time goes, at N = 512 from a realistic state:
  - *isolated kernels*: the kernels of one Newton iteration, each timed alone in a loop
    (evaluate the iterate: positions, kinematics, flow, forces, Jacobian; the tip integral,
    residual and Jacobian diagonals; the O(N) sweep), and their sum;
  - the kernels of the accepted state (its evaluation with the diagnostics, the next step's
    history and the stored row; its tip integral), timed alone, not in the sum;
  - *full step*: ns per segment-step of the whole march, once for ``run_blade`` alone (from
    rest, exactly 8 periods, no Python around it) and once for the solve from rest (the
    run-time table's ``cpu`` column), each divided by the isolated kernels. The benchmark blade takes one
    Newton iteration per step, so the ratio is what a step costs beyond its Newton iteration.
  The kernels and the march alone are timed in CPU time of the thread (``time.thread_time``),
  so that another job sharing the core does not count; on an idle machine it is the wall time.

Run:  python benchmarks/bench_solver.py            (about 1 minute)
      python benchmarks/bench_solver.py --runs 11 --skip-compile
"""
from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: where `blade` is imported from: the working tree, or a frozen copy (BLADE_CODE_DIR=/path,
#: a directory holding blade/ and optionally a COMMIT file) so that every script of a run
#: measures the same code while the working tree changes
from _bench_common import CODE, code_version, machine_info, solve_work  # noqa: E402
sys.path.insert(0, str(CODE))

CASE = dict(Ca=36.0, B=0.15, KC=20.6, L=3.03, S=0.02, rho_ratio=0.95)
TARGET_MS = 30.0


# --------------------------------------------------------------------------- compile time
_CHILD = r"""
import json, sys, time
t0 = time.perf_counter()
from blade.solver import solve
t1 = time.perf_counter()
case = json.loads(sys.argv[1]); n = int(sys.argv[2])
t2 = time.perf_counter(); solve(**case, n=n); t3 = time.perf_counter()
later = []
for _ in range(3):
    a = time.perf_counter(); solve(**case, n=n); later.append(time.perf_counter() - a)
later.sort()
print(json.dumps(dict(import_s=t1 - t0, first_s=t3 - t2, later_s=later[1])))
"""


def compile_time(n, cold):
    env = dict(os.environ)
    env["PYTHONPATH"] = str(CODE) + os.pathsep + env.get("PYTHONPATH", "")
    with tempfile.TemporaryDirectory(prefix="numba_cold_") as tmp:
        if cold:
            env["NUMBA_CACHE_DIR"] = tmp
        out = subprocess.run([sys.executable, "-c", _CHILD, json.dumps(CASE), str(n)], env=env,
                             cwd=str(CODE),
                             capture_output=True, text=True, timeout=600)
    if out.returncode != 0:
        raise RuntimeError(out.stderr[-2000:])
    d = json.loads(out.stdout.strip().splitlines()[-1])
    d["compile_s"] = d["first_s"] - d["later_s"]
    return d


# --------------------------------------------------------------------------- run time
def run_times(n, steps, runs, warm_start=True):
    from blade.solver import solve
    kw = dict(n=n, steps_per_period=steps, warm_start=warm_start)
    solve(**CASE, **kw)  # warm-up (compile / cache load)
    inner, outer, cpu, last = [], [], [], None
    for _ in range(runs):
        c0 = time.thread_time()
        t0 = time.perf_counter()
        r = solve(**CASE, **kw)
        outer.append(time.perf_counter() - t0)
        cpu.append(time.thread_time() - c0)
        inner.append(r.summary["seconds"])
        last = r
    s = last.summary
    return dict(n=n, steps=s["steps_per_period"], runs=runs, warm_start=warm_start,
                stages=s["warm_start"] or "-",
                median_ms=1e3 * statistics.median(inner), min_ms=1e3 * min(inner),
                max_ms=1e3 * max(inner), wall_median_ms=1e3 * statistics.median(outer),
                cpu_median_ms=1e3 * statistics.median(cpu),
                cycles=s["cycles"], converged=s["converged"], refinements=s["refinements"],
                newton_mean=s["newton_iterations_mean"], newton_max=s["newton_iterations_max"],
                ns_per_segment_step=1e9 * statistics.median(inner)
                / (solve_work(s)[0] * s["steps_per_period"]),
                cpu_ns_per_segment_step=1e9 * statistics.median(cpu)
                / (solve_work(s)[0] * s["steps_per_period"]),
                le_rms=s["le_rms"], le_dissipation=s["le_dissipation"],
                tip_excursion=s["tip_excursion"])


# --------------------------------------------------------------------------- breakdown
#: the loop that times the kernels of one Newton iteration alone, and (new layout) the kernels of
#: the accepted state. KERNEL_ARGS placeholders are filled from the kernels' signatures.
_BENCH_HEAD = """
def bench(which, reps, N, theta, ucos, usin, wcos, wsin, cD, cF, cAM, cFK, mI, L, a):
    h = 1.0 / N
    cth = np.zeros(N)
    sth = np.zeros(N)
    xr = np.zeros(N)
    xi = np.zeros(N)
    vr = np.zeros(N)
    vi = np.zeros(N)
    accr = np.zeros(N)
    acci = np.zeros(N)
    fr = np.zeros(N)
    fi = np.zeros(N)
    nur = np.zeros(N)
    tur = np.zeros(N)
    fhr = np.zeros(N)
    fhi = np.zeros(N)
    ufr = np.zeros(N)
    ufi = np.zeros(N)
    Gr = np.zeros(N)
    Gi = np.zeros(N)
    Dr = np.zeros(N)
    Di = np.zeros(N)
    nar = np.zeros(N)
    utr = np.zeros(N)
    A = np.zeros(N)
    Bt = np.zeros(N)
    T = np.zeros(N)
    R = np.zeros(N)
    Kb = np.zeros(N)
    y = np.zeros(N)
    rotated = True     # as in a step: the sweep left the accepted state's cos/sin
    alpha = np.zeros(N)
    betar = np.zeros(N)
    betai = np.zeros(N)
    gamma = np.zeros(N)
    tc = np.ones(2)
    ts = np.zeros(2)
    t = 1.0
    nh = 1
    z0 = 0.0
    dz = 1.0
    nz = 1
    ramp = 1.0
    dramp = 0.0
    B = 0.15
    zbed = 0.0
    kbed = 100.0
    hvr = np.zeros(N)
    hvi = np.zeros(N)
    har = np.zeros(N)
    hai = np.zeros(N)
    hth = np.zeros(N)
    amr = 1.0
    ths = theta.copy()
    x1r = np.zeros(N)
    x1i = np.zeros(N)
    v1r = np.zeros(N)
    v1i = np.zeros(N)
    th_old = theta.copy()
    thp = np.zeros(N)
    th_row = np.zeros(N)
    xr_row = np.zeros(N)
    xi_row = np.zeros(N)
    ten = np.zeros(N)
    an = a
    q = a / 3.0
    linear = False
    K._positions(theta, N, h, xr, xi, cth, sth)
    for k in range(N):
        x1r[k] = xr[k]
        x1i[k] = xi[k]
        hvr[k] = -a * xr[k] + 0.1 * xr[k]
        hvi[k] = -a * xi[k] + 0.1 * xi[k]
"""

#: kernels up to commit 2b7950b: _evaluate writes the whole state, the tip integral, residual
#: and Jacobian diagonals are a pass of their own, then _sweep
_BENCH_OLD = _BENCH_HEAD + """
    K._evaluate(EVALUATE_ARGS)
    K._tip_cumulative(N, h, fr, fi, Gr, Gi)
    acc = 0.0
    for _ in range(reps):
        if which == 0:
            acc += K._evaluate(EVALUATE_ARGS)[0]
        elif which == 1:
            acc += K._tip_cumulative(N, h, fr, fi, Gr, Gi)[0]
            for k in range(N):
                c = cth[k]
                s = sth[k]
                T[k] = Gr[k] * s + Gi[k] * c
                R[k] = 1e-3 + Gr[k] * c - Gi[k] * s
                A[k] = 2.0 * cD * abs(nur[k]) * L * a + cAM * L * a * a + mI * a * a
                Bt[k] = 2.0 * cF * abs(tur[k]) * L * a + mI * a * a
            acc += A[0]
        else:
            K._sweep(SWEEP_ARGS)
            acc += y[N - 1]
    return acc
"""

#: fused kernels: _evaluate_iterate (with the Jacobian diagonals), _sweep (with the tip
#: integral and the residual); then the accepted state's _evaluate_accepted and _tip_tension.
#: _evaluate_accepted overwrites the history it reads with the next step's, so the loop puts
#: it back each time (timed separately as 'restore' and subtracted)
_BENCH_NEW = _BENCH_HEAD + """
    K._evaluate_iterate(EVALUATE_ITERATE_ARGS)
    acc = 0.0
    for _ in range(reps):
        if which == 0:
            K._evaluate_iterate(EVALUATE_ITERATE_ARGS)
            acc += fr[0]
        elif which == 1:
            acc += K._sweep(SWEEP_ARGS)
        elif which == 2 or which == 4:
            if which == 2:
                acc += K._evaluate_accepted(EVALUATE_ACCEPTED_ARGS)[0]
            for k in range(N):
                hvr[k] = -a * x1r[k] + 0.1 * x1r[k]
                hvi[k] = -a * x1i[k] + 0.1 * x1i[k]
                har[k] = 0.0
                hai[k] = 0.0
                hth[k] = 0.0
            acc += hvr[N - 1]
        else:
            acc += K._tip_tension(TIP_TENSION_ARGS)[0]
    return acc
"""


def _kernel_module():
    try:
        from blade.solver import _kernel as K
    except ImportError:   # a frozen copy from before blade.solver became a package
        from blade import _kernel as K
    return K


def breakdown(n=512, reps=2000):
    """Time the kernels of one Newton iteration in isolation, at N = n from a state of a solved
    blade (ns per segment), and, for the fused kernels, those of the accepted state.

    Returns (rows of the isolated Newton iteration, rows of the accepted state). The isolated
    Newton iteration is the same work in either layout: evaluate the iterate (positions,
    kinematics, flow, forces, Jacobian), integrate the force from the tip and form the residual
    and the Jacobian diagonals, and solve the O(N) system. The kernels are called from a small
    numba loop generated from their current signatures, so the breakdown follows the kernel as it
    evolves (it fails if a signature has an argument this script does not know)."""
    import inspect
    import math

    import numpy as np
    from numba import njit

    K = _kernel_module()
    from blade.coefficients import resolve_coefficients
    from blade.forcing import sinusoid
    from blade.solver import solve

    fused = hasattr(K, "_evaluate_iterate")
    template = _BENCH_NEW if fused else _BENCH_OLD
    kernels = (("_evaluate_iterate", "_sweep", "_evaluate_accepted", "_tip_tension") if fused
               else ("_evaluate", "_sweep"))
    known = set(re.findall(r"^    (\w+) = ", template, re.M)) | {
        "N", "h", "theta", "ucos", "usin", "wcos", "wsin", "cD", "cF", "cAM", "cFK", "mI", "L",
        "a"}
    src = template
    for fn in kernels:
        names = list(inspect.signature(getattr(K, fn).py_func).parameters)
        unknown = [x for x in names if x not in known]
        if unknown:
            raise RuntimeError(f"K.{fn} has arguments this benchmark does not know: {unknown}")
        src = src.replace(fn.lstrip("_").upper() + "_ARGS", ", ".join(names))
    assert "_ARGS" not in src, "a kernel placeholder was left unfilled"
    ns = {"np": np, "K": K}
    exec(src, ns)
    bench = njit(ns["bench"])

    r = solve(**CASE, n=n)
    theta = r.theta[r.theta.shape[0] // 3].copy()
    cd, cm, cf = resolve_coefficients(CASE["KC"], None, None, 0.1)
    f = sinusoid()
    Ca, L, KC, S = CASE["Ca"], CASE["L"], CASE["KC"], CASE["S"]
    coef = (0.5 * cd * Ca, 0.5 * cf * Ca, 0.5 * math.pi ** 2 * cm * Ca / KC,
            2 * math.pi * Ca * S / KC, 2 * math.pi * Ca * S / KC * CASE["rho_ratio"] * L, L,
            1.5 / (2 * math.pi / 120))

    def timed(w):
        bench(w, 2, n, theta, f.u_cos, f.u_sin, f.w_cos, f.w_sin, *coef)  # compile
        ts_ = []
        for _ in range(5):
            t0 = time.thread_time()
            bench(w, reps, n, theta, f.u_cos, f.u_sin, f.w_cos, f.w_sin, *coef)
            ts_.append(time.thread_time() - t0)
        return 1e9 * statistics.median(ts_) / (reps * n)

    if not fused:
        names = ["evaluate: positions, kinematics, forces", "tip integral, residual, Jac. (unfused)",
                 "O(N) sweep (2 passes)"]
        return [(name, timed(w)) for w, name in enumerate(names)], []
    newton = [("evaluate an iterate: forces, Jacobian", timed(0)),
              ("tip integral, residual + O(N) sweep", timed(1))]
    restore = timed(4)
    accepted = [("evaluate the accepted state, diagnostics,", max(timed(2) - restore, 0.0)),
                ("  next history, stored row; tip integral", timed(3))]
    return newton, accepted


def march_alone(n, steps=120, periods=8, runs=7):
    """The full step: ns per segment-step of the numba march alone (``run_blade``, no Python
    around it), for the benchmark blade from rest over exactly ``periods`` periods (its
    convergence test switched off), median of ``runs``. Also returns Newton iterations per
    step. The arguments are those ``blade.solve(warm_start=False)`` passes to the kernel."""
    import numpy as np

    K = _kernel_module()
    from blade.solver import solve
    captured = []
    original = K.run_blade

    def capture(*args):
        captured.append(args)
        return original(*args)

    K.run_blade = capture
    try:
        solve(**CASE, n=n, steps_per_period=steps, warm_start=False)
    finally:
        K.run_blade = original
    names = list(inspect_parameters(original))
    base = dict(zip(names, captured[-1]))
    base.update(max_cycles=periods, tol=0.0)   # tol 0: never periodic, exactly `periods` periods
    outputs = ("rec", "th_hist", "xr_hist", "xi_hist", "ten_hist", "cyc_metrics")

    def once():
        kw = dict(base)
        for o in outputs:
            kw[o] = np.zeros((periods, base[o].shape[1]) if o == "cyc_metrics"
                             else base[o].shape)
        t0 = time.thread_time()
        out = original(*[kw[x] for x in names])
        return time.thread_time() - t0, out

    once()
    ts_, out = [], None
    for _ in range(runs):
        dt, out = once()
        ts_.append(dt)
    nsteps = out[2]
    return dict(n=n, ns_per_segment_step=1e9 * statistics.median(ts_) / (n * nsteps),
                newton_per_step=out[3] / nsteps, status=int(out[0]))


def inspect_parameters(fn):
    import inspect
    return inspect.signature(getattr(fn, "py_func", fn)).parameters


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=7, help="timed runs per resolution (>= 5)")
    ap.add_argument("--skip-compile", action="store_true", help="skip the fresh-process runs")
    ap.add_argument("--skip-breakdown", action="store_true")
    ap.add_argument("--json", help="also write the results to this JSON file")
    args = ap.parse_args(argv)
    runs = max(5, args.runs)
    m = machine_info()
    print("Blade solver benchmark: 20 cm HDPE blade, T = 2 s, a = 4 cm "
          "(Ca=36, B=0.15, KC=20.6, L=3.03, S=0.02, rho_ratio=0.95), sinusoidal forcing")
    print(f"machine: nproc={m['nproc']}, CPU {m['cpu']}, python {m['python']}, "
          f"load average {m['load'][0]:.2f} / {m['load'][1]:.2f} / {m['load'][2]:.2f}")
    print(f"code: {code_version()}")
    res = {"machine": m, "code": code_version()}

    if not args.skip_compile:
        print("\nFirst call in a fresh process (N=512, 120 steps/period):")
        print(f"{'numba cache':<34}{'import [s]':>11}{'first call [s]':>16}"
              f"{'later call [s]':>16}{'compile/load [s]':>18}")
        res["compile"] = {}
        for cold, label in ((True, "cleared (empty NUMBA_CACHE_DIR)"),
                            (False, "warm (on-disk cache)")):
            if not cold:
                compile_time(512, False)  # make sure the on-disk cache exists for this code
            d = compile_time(512, cold)
            res["compile"]["cold" if cold else "warm"] = d
            print(f"{label:<34}{d['import_s']:>11.2f}{d['first_s']:>16.2f}{d['later_s']:>16.3f}"
                  f"{d['compile_s']:>18.2f}")

    print(f"\nRun time after compilation (median of {runs} runs, one core, to periodic state "
          "at tol=1e-4):")
    hdr = (f"{'N':>5}{'start':>6}{'stages (grid x T)':>19}{'median ms':>10}{'min ms':>8}"
           f"{'max ms':>8}{'wall ms':>8}{'cpu ms':>7}{'fine T':>7}{'Newton/step':>12}{'ns/(seg*step)':>14}"
           f"{'target':>7}{'le_rms':>9}{'le_diss':>9}{'tip_exc':>9}")
    print(hdr)
    res["runs"] = []
    for n, warm in ((512, True), (512, False), (128, True), (128, False)):
        d = run_times(n, 120, runs, warm)
        res["runs"].append(d)
        tgt = f"{'yes' if d['median_ms'] <= TARGET_MS else 'NO'}" if n == 512 and warm else "-"
        print(f"{d['n']:>5}{'warm' if warm else 'rest':>6}{d['stages']:>19}{d['median_ms']:>10.1f}"
              f"{d['min_ms']:>8.1f}{d['max_ms']:>8.1f}{d['wall_median_ms']:>8.1f}"
              f"{d['cpu_median_ms']:>7.1f}{d['cycles']:>7}"
              f"{d['newton_mean']:>12.3f}{d['ns_per_segment_step']:>14.1f}"
              f"{tgt:>7}{d['le_rms']:>9.4f}{d['le_dissipation']:>9.4f}{d['tip_excursion']:>9.4f}")
    by = {(d["n"], d["warm_start"]): d for d in res["runs"]}
    for n in (512, 128):
        w, c = by[(n, True)], by[(n, False)]
        diff = max(abs(w[k] / c[k] - 1) for k in ("le_rms", "le_dissipation", "tip_excursion"))
        print(f"N={n}: warm start / start from rest = {w['median_ms'] / c['median_ms']:.2f} in time;"
              f" largest relative difference in le_rms, le_diss, tip_exc {diff:.1e} "
              "(periodic-state tolerance 1e-4)")
    print(f"(target: <= {TARGET_MS:.0f} ms at N=512 after compilation; 'wall' includes building "
          "the result object, 'cpu' is the same call in thread CPU time, which a second job on "
          "the machine does not inflate)")

    if not args.skip_breakdown:
        try:
            newton, accepted = breakdown()
        except Exception as e:  # the kernel signatures may change; the breakdown is optional
            print(f"\n(kernel breakdown unavailable: {type(e).__name__}: {e})")
        else:
            res["breakdown_ns_per_segment"] = newton
            res["accepted_ns_per_segment"] = accepted
            tot = sum(v for _, v in newton)
            print("\nIsolated kernels: one Newton iteration, N=512, each kernel timed alone "
                  "(ns per segment, thread CPU time):")
            for name, v in newton:
                print(f"  {name:<42}{v:>7.1f}  ({100 * v / tot:4.1f} %)")
            print(f"  {'sum = isolated kernels':<42}{tot:>7.1f}")
            if accepted:
                print("A step adds the accepted state's kernels (timed alone, not in the sum):")
                for name, v in accepted:
                    print(f"  {name:<42}{v:>7.1f}")
            print("Full step: ns per segment-step of the whole time step (Newton iterations, "
                  "accepted state, history,\ndiagnostics, stored cycle, per-step overhead), for "
                  "the march alone (run_blade from rest,\n8 periods, no Python) and for the "
                  "solve from rest (the table above, with the Python around it):")
            res["full_step"] = []
            for n in (512, 128):
                d = march_alone(n)
                res["full_step"].append(d)
                solve_ns = by[(n, False)]["cpu_ns_per_segment_step"]
                print(f"  N={n:<4} march alone {d['ns_per_segment_step']:6.1f} ns "
                      f"({d['newton_per_step']:.3f} Newton/step) = "
                      f"{d['ns_per_segment_step'] / tot:.2f} x isolated;  solve from rest "
                      f"{solve_ns:6.1f} ns (cpu) = {solve_ns / tot:.2f} x isolated")
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=1, default=float))


if __name__ == "__main__":
    main()
