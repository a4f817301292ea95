"""Build the effective-length table shipped in blade/data/default_table.nc and report its build time.

    python benchmarks/build_default_table.py [--workers 2] [--out FILE.nc]
                                             [--control-above-CaL X|none] [--reuse TABLE.nc]...

The axes and fixed inputs are blade.tables.TableSpec's defaults (documented in docs/tables.md).
``--control-above-CaL X`` solves the entries with Ca L >= X with the solver's accuracy controls
(TableSpec.control_above_CaL: the table without the large-Ca L tail, docs/tables.md), ``none``
every entry at the fixed settings; the default is the shipped table's.
An interrupted run resumes from <out>.partial/ (with the same options). ``--reuse`` copies the
entries of a table built with the same settings instead of solving them (blade.tables.build).
"""
import argparse
import time
from pathlib import Path

from blade.cli import control_threshold_argument   # "none" or a positive Ca L
from blade.tables import TableSpec, build, info


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--control-above-CaL", type=control_threshold_argument,
                    default=TableSpec.control_above_CaL,
                    help="accuracy controls for the entries above this Ca L, or 'none' "
                         f"(default: {TableSpec.control_above_CaL}, the shipped table's)")
    ap.add_argument("--reuse", action="append", default=[],
                    help="table built with the same settings whose entries are copied")
    ap.add_argument("--out", help="output file (default: blade/data/default_table.nc, only for "
                                  "the shipped table's settings)")
    args = ap.parse_args()
    spec = TableSpec(control_above_CaL=args.control_above_CaL)
    if args.out is None:
        if spec != TableSpec():
            ap.error("--control-above-CaL differs from the shipped table's: give --out, so that "
                     "blade/data/default_table.nc is not overwritten by another table")
        args.out = str(Path(__file__).resolve().parents[1] / "blade" / "data" / "default_table.nc")
    t0 = time.perf_counter()
    ds = build(args.out, spec, workers=args.workers, reuse=args.reuse)
    dt = time.perf_counter() - t0
    print(info(ds))
    print(f"build time: {dt:.1f} s for {ds.le_rms.size} points ({dt / ds.le_rms.size * 1e3:.1f} ms/point wall)")
    print(f"failed points (filled from the solved points around them): {int(ds.filled.sum())}")


if __name__ == "__main__":  # the spawned workers re-import this file
    main()
