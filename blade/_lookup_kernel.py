"""Numba kernel of the effective-length lookup: multilinear interpolation in log space with the
paper's scaling laws continued beyond the table edges. The only hot loop of the lookup."""
from __future__ import annotations

import math

from numba import njit

# bits of the extrapolation flag (which axes were outside the table)
FLAG_CA = 1
FLAG_B = 2
FLAG_L = 4
FLAG_KC = 8
FLAG_FILLED = 16  # a corner of the interpolation cell is a solver failure filled by scaling


@njit(cache=True)
def _locate(axis, v):
    """Index i and weight w of v (log) on a sorted log axis, clamped; and whether it was outside."""
    n = axis.size
    if v <= axis[0]:
        return 0, 0.0, v < axis[0]
    if v >= axis[n - 1]:
        return n - 2, 1.0, v > axis[n - 1]
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if axis[mid] <= v:
            lo = mid
        else:
            hi = mid
    return lo, (v - axis[lo]) / (axis[lo + 1] - axis[lo]), False


@njit(cache=True)
def interpolate(lca, lb, ll, lkc, ax_ca, ax_b, ax_l, ax_kc, logv, filled, out, flags):
    """log(le) at log inputs; beyond Ca_max or L_max continue with the paper's power laws.

    Beyond Ca_max: le ~ Ca^p with p = -1/3 for L <= 0.1 (large excursion, quasi-steady), -1/4 for
    L >= 1 (small excursion, le ~ (Ca L)^(-1/4)), linear in log L between. Beyond L_max:
    le ~ L^(-1/4). Below Ca_min (rigid, le -> 1), below L_min (le independent of L once
    L << 1), and outside the B and KC axes the edge value is held. Every such point is flagged.
    """
    for p in range(lca.size):
        i, wi, oi = _locate(ax_ca, lca[p])
        j, wj, oj = _locate(ax_b, lb[p])
        k, wk, ok = _locate(ax_l, ll[p])
        m, wm, om = _locate(ax_kc, lkc[p])
        acc = 0.0
        anyfilled = False
        for di in range(2):
            fi = wi if di else 1.0 - wi
            if fi == 0.0:
                continue
            for dj in range(2):
                fj = wj if dj else 1.0 - wj
                if fj == 0.0:
                    continue
                for dk in range(2):
                    fk = wk if dk else 1.0 - wk
                    if fk == 0.0:
                        continue
                    for dm in range(2):
                        fm = wm if dm else 1.0 - wm
                        if fm == 0.0:
                            continue
                        acc += fi * fj * fk * fm * logv[i + di, j + dj, k + dk, m + dm]
                        if filled[i + di, j + dj, k + dk, m + dm]:
                            anyfilled = True
        f = 0
        if oi:
            f |= FLAG_CA
            if lca[p] > ax_ca[ax_ca.size - 1]:
                l10 = ll[p] / math.log(10.0)
                blend = min(1.0, max(0.0, l10 + 1.0))
                slope = -1.0 / 3.0 + blend * (1.0 / 12.0)
                acc += slope * (lca[p] - ax_ca[ax_ca.size - 1])
        if ok:
            f |= FLAG_L
            if ll[p] > ax_l[ax_l.size - 1]:
                acc += -0.25 * (ll[p] - ax_l[ax_l.size - 1])
        if oj:
            f |= FLAG_B
        if om:
            f |= FLAG_KC
        if anyfilled:
            f |= FLAG_FILLED
        out[p] = acc
        flags[p] = f
