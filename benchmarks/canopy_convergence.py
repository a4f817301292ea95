"""Canopy integration: error of Hs at the end of the vegetation against dx and the number of
frequency bins, relative to a refined reference, for the shipped scenarios (issue 6, canopy part).

    python benchmarks/canopy_convergence.py [--scenarios seagrass_meadow salt_marsh flume_lab]

For each scenario: the reference is dx / 8 and 4x the default frequency count; each row changes
one of the two from the default. Prints the error of Hs (or H) at the landward end of the
vegetation and at the end of the transect, and the run time (median of 3).
"""
import argparse
import copy
import time
import tomllib
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def run(data, base, dx=None, count=None):
    from canopy.scenario import parse_scenario
    from canopy.transect import run as run_transect
    d = copy.deepcopy(data)
    if dx is not None:
        d["transect"]["dx"] = dx
    if count is not None and d["waves"].get("type") != "monochromatic":
        f = dict(d["waves"].get("frequencies", {}))
        f["count"] = count
        if "min" not in f:
            tp = d["waves"]["tp"]
            f.update(min=0.5 / tp, max=5.0 / tp, spacing="log")
        d["waves"]["frequencies"] = f
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        plan = parse_scenario(d, base_dir=base)
        times = []
        for _ in range(3):
            t0 = time.perf_counter()
            ds = run_transect(plan)
            times.append(time.perf_counter() - t0)
    h = ds["hs"] if "hs" in ds else ds["height"]
    x = ds["x"].values
    ends = [max(v["x"][1] for v in d.get("vegetation", [{"x": [x[-1], x[-1]]}]))]
    i_end = int(np.argmin(np.abs(x - ends[0])))
    return float(h.values[i_end]), float(h.values[-1]), float(np.median(times))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scenarios", nargs="+", default=["seagrass_meadow", "salt_marsh", "flume_lab"])
    a = ap.parse_args(argv)
    for name in a.scenarios:
        path = ROOT / "scenarios" / f"{name}.toml"
        data = tomllib.loads(path.read_text())
        dx0 = float(data["transect"]["dx"])
        mono = data["waves"].get("type") == "monochromatic"
        n0 = int(data["waves"].get("frequencies", {}).get("count", 48))
        ref_p, ref_e, _ = run(data, path.parent, dx=dx0 / 8, count=None if mono else 4 * n0)
        print(f"\n{name}: default dx = {dx0:g} m, {'monochromatic' if mono else f'{n0} frequencies'}; "
              f"reference dx = {dx0 / 8:g} m" + ("" if mono else f", {4 * n0} frequencies"))
        print(f"{'dx [m]':>8} {'bins':>5} {'err patch end':>14} {'err transect end':>17} {'run [s]':>8}")
        rows = [(dx0 * f, None) for f in (4, 2, 1, 0.5)]
        if not mono:
            rows += [(None, c) for c in (16, 24, 32, 64, 96)]
        for dx, c in rows:
            p, e, t = run(data, path.parent, dx=dx, count=c)
            print(f"{(dx or dx0):8.4g} {(c or ('-' if mono else n0))!s:>5} "
                  f"{abs(p / ref_p - 1) * 100:13.3f}% {abs(e / ref_e - 1) * 100:16.3f}% {t:8.3f}")


if __name__ == "__main__":
    main()
