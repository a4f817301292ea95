"""Benchmark: a 1000-point transect, 64 frequencies, one vegetation patch using the blade tables.

    python benchmarks/bench_canopy.py [--runs 7] [--mode representative|per-frequency]

Target (issue 4): <= 0.2 s per run after warm-up (numba compilation and the first table load are
excluded). Prints the median of the runs for the plan build and for the run itself. If the blade
effective-length tables cannot be used (not built yet), the patch falls back to a bulk C_D and the
script says so: the figure is then that of the bulk method.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from canopy.plan import Bathymetry, VegetationComponent, blade_tables_available, make_plan  # noqa: E402
from canopy.transect import run  # noqa: E402
from canopy.waves import frequency_grid, jonswap_spectrum  # noqa: E402


def scene(mode, use_tables):
    bathy = Bathymetry([0.0, 99.9], [1.5, 1.5])
    spec = jonswap_spectrum(frequency_grid(0.15, 2.0, 64), 0.25, 3.0)
    if use_tables:
        comp = VegetationComponent("blades", (20.0, 80.0), density=3000, height=0.5, width=0.005,
                                   base=0.05, thickness=3.5e-4, youngs_modulus=1.0e9,
                                   material_density=700, cross_section="flat",
                                   drag="effective-length", mode=mode)
    else:
        comp = VegetationComponent("blades", (20.0, 80.0), density=3000, height=0.5, width=0.005,
                                   base=0.05, cd=1.0)
    # dx = 0.1 m over 99.9 m -> 1000 nodes (the patch edges fall on nodes)
    return dict(bathymetry=bathy, waves=spec, vegetation=[comp], dx=0.1)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--mode", default="representative", choices=["representative", "per-frequency"])
    args = ap.parse_args(argv)
    ok, why = blade_tables_available()
    if ok:
        method = f"effective length from the blade tables ({args.mode})"
    else:
        method = "bulk C_D = 1.0 (FALLBACK: blade tables unavailable: " + why + ")"
    kw = scene(args.mode, ok)
    warnings.simplefilter("ignore")
    plan = make_plan(**kw)
    ds = run(plan)  # warm-up: numba compilation, table load
    nx, nf = plan.x.size, plan.freq.size
    t_plan, t_run = [], []
    for _ in range(max(5, args.runs)):
        t0 = time.perf_counter()
        plan = make_plan(**kw)
        t1 = time.perf_counter()
        ds = run(plan)
        t2 = time.perf_counter()
        t_plan.append(t1 - t0)
        t_run.append(t2 - t1)
    med_run = statistics.median(t_run)
    med_plan = statistics.median(t_plan)
    print(f"canopy benchmark: {nx} nodes x {nf} frequencies, one patch, {method}")
    print(f"  coefficient iterations: {ds.attrs['coefficient_iterations']}, "
          f"Hs {float(ds.hs[0]):.4f} -> {float(ds.hs[-1]):.4f} m")
    total = med_run + med_plan
    print(f"  median of {len(t_run)} runs: run {med_run:.4f} s, plan {med_plan:.4f} s, "
          f"total {total:.4f} s -- target <= 0.2 s per run "
          f"{'met' if total <= 0.2 else 'MISSED'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
