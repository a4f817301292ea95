"""Accuracy of the shipped effective-length table against direct solves at random points.

    python benchmarks/table_accuracy.py [--points 200] [--seed 1] [--kind dissipation]

Points are drawn log-uniformly inside the table's axes and solved directly with the table's own
fixed inputs, so the figure measures the interpolation error (blade.table.check_accuracy).
"""
import argparse
import time

import numpy as np

from blade.table import check_accuracy


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--points", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--kind", default="dissipation")
    a = ap.parse_args(argv)
    t0 = time.perf_counter()
    r = check_accuracy(a.points, a.seed, a.kind)
    e, c = r["errors"], r["clean"]
    print(f"{a.points} random points ({a.kind}), {r['failed']} direct solves failed, "
          f"{time.perf_counter() - t0:.1f} s")
    print(f"all solved points ({e.size}): median {np.median(e) * 100:.2f} %, "
          f"95th percentile {np.percentile(e, 95) * 100:.2f} %, max {e.max() * 100:.1f} %")
    print(f"cells fully solved ({c.size}): median {np.median(c) * 100:.2f} %, "
          f"95th percentile {np.percentile(c, 95) * 100:.2f} %, max {c.max() * 100:.1f} %")


if __name__ == "__main__":
    main()
