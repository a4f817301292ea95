"""What a table is: its axes, the fixed inputs of every solve (:class:`TableSpec`), its format and
variables."""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, asdict, field

import numpy as np

#: lookup kinds and the table variable each reads
KINDS = {"dissipation": "le_dissipation", "rms": "le_rms", "max": "le_max"}
VARIABLES = ("le_rms", "le_max", "le_dissipation", "tip_excursion")
TABLE_FORMAT = "canopy-waves effective-length table v1"


def kc_kinks():
    """KC where the default coefficient laws have kinks (blade.coefficients): C_M switches from
    the 1 + 0.35 KC^(2/3) branch to the dip 1 + (KC - 18)^2/49 and from the dip to
    1 + 0.15 KC^(2/3); C_D = 10 KC^(-1/3) reaches its floor 1.95. Linear interpolation across a
    kink is first-order, so the default KC axis has nodes on them."""
    from scipy.optimize import brentq
    up = brentq(lambda k: 0.35 * k ** (2 / 3) - (k - 18) ** 2 / 49, 3.0, 18.0)
    down = brentq(lambda k: 0.15 * k ** (2 / 3) - (k - 18) ** 2 / 49, 20.0, 60.0)
    floor = (10.0 / 1.95) ** 3
    return up, down, floor


def _with_midpoints(nodes, lo, hi):
    """``nodes`` with the geometric midpoint of every interval inside [lo, hi] inserted."""
    out = [nodes[0]]
    for a, b in zip(nodes[:-1], nodes[1:]):
        if lo <= a and b <= hi:
            out.append(float(np.sqrt(a * b)))
        out.append(b)
    return out


def default_axis(name):
    """The default table axis ``name`` ("B", "L" or "KC"); see TableSpec."""
    if name == "B":
        return [1e-3, 1e-2, 1e-1] + list(np.geomspace(1.0, 300.0, 9))
    if name == "L":
        return list(np.geomspace(0.1, 100.0, 19))
    if name == "KC":
        up, down, floor = kc_kinks()
        coarse = (list(np.geomspace(3.0, up, 5)) + list(np.geomspace(up, down, 5)[1:])
                  + [float(np.sqrt(down * floor)), floor, float(np.sqrt(floor * 1000.0)), 1000.0])
        # the previous (13-node) axis above, with geometric midpoints where the field samples'
        # error concentrated (docs/tables.md, "Grid"): KC 5.3-12, the field's low end, and
        # above the C_M dip, where the intervals were 2.3-2.7x wide. KC is interpolated
        # linearly (its kinks), so halving an interval cuts its smooth-part error about 4x.
        return _with_midpoints(_with_midpoints(coarse, 5.0, 12.5), down, 1000.0)
    raise ValueError(f"no default axis {name!r}")


@dataclass
class TableSpec:
    """What a table build computes: its axes and the fixed inputs of every solve."""

    # default axes (docs/tables.md, "Grid"): chosen from 1-D interpolation-error scans per axis.
    # Ca 6 per decade; B dense where buoyancy matters (1-300), sparse below 1 where it does not;
    # L 6 per decade (the largest 1-D error at the 1.4 grid); KC with nodes on the kinks of the
    # coefficient laws.
    Ca: list = field(default_factory=lambda: list(np.geomspace(1e-2, 1e5, 43)))
    B: list = field(default_factory=lambda: default_axis("B"))
    L: list = field(default_factory=lambda: default_axis("L"))
    KC: list = field(default_factory=lambda: default_axis("KC"))
    S: float = 0.03
    rho_ratio: float = 0.9
    n: int = 48                 # with 80 steps: <= 0.5 % discretisation error in l_e
    steps_per_period: int = 80  # (docs/performance.md)
    tol: float = 1e-4
    #: solver 1.6: periodic points need a median of 9 and a 90th percentile of 16 waves at these
    #: settings. The ~15 % at Ca > 1e3 that never become periodic (and sub-cycle through their
    #: turn-overs) took two thirds of the build at a cap of 150 (22 min at 60). Their 10-wave
    #: means at 40 waves are those at 150 to a median 0.4 %, largest 3.7 % (25 points), inside
    #: the scatter of a non-periodic blade (docs/tables.md)
    max_cycles: int = 40
    CF: float = 0.1
    CM: float | None = None  # None: the KC law of blade.coefficients
    #: rerun points whose predictor error shows an unresolved fast motion with more steps, and
    #: points whose bending layer the grid does not resolve on finer grids (the single-solve
    #: default). Off for the shipped table (built before it existed); on makes the large-Ca
    #: entries accurate at several times the build cost (docs/tables.md).
    accuracy_control: bool = False
    #: step doublings after a failure (the single-solve default is 3). In a sample of 800 grid
    #: points they rescued 1, at a fifth of the build time (a failure costs 1 + 2 + 4 + 8 runs)
    max_refinements: int = 0
    #: form of the added-mass force (``blade.solve(added_mass=...)``)
    added_mass: str = "rate"
    #: solve the entries with Ca L at or above this with the solver's accuracy controls (time
    #: step and grid refined where their error estimates ask, the single-solve cycle cap and
    #: refinements): there the fixed (n, steps_per_period) under-resolve the bending layer,
    #: ~ l (Ca L)^(-1/4) thick. The shipped table is built so (hours on 2 cores instead of
    #: 17 min; docs/tables.md "The large-Ca L entries" has the evidence for 1e3 and the cost);
    #: None: the fixed settings everywhere, as the tables before it. The comparison is
    #: ``Ca L >= X (1 - 1e-9)``: node pairs whose product is X up to rounding get the controls
    #: on any numpy.
    control_above_CaL: float | None = 1e3
    chunk: int = 256

    def __post_init__(self):
        from ..solver import ADDED_MASS_FORMS
        if self.control_above_CaL is not None:
            # 1000 and 1e3 are one build (one fingerprint)
            self.control_above_CaL = _threshold(self.control_above_CaL, self.control_above_CaL)
        if self.added_mass not in ADDED_MASS_FORMS:
            raise ValueError(f"table added_mass = {self.added_mass!r}: must be one of "
                             f"{', '.join(map(repr, ADDED_MASS_FORMS))}")
        for name in ("Ca", "B", "L", "KC"):
            ax = np.asarray(getattr(self, name), dtype=float)
            if ax.ndim != 1 or ax.size < 2 or np.any(~np.isfinite(ax)) or np.any(ax <= 0) \
                    or np.any(np.diff(ax) <= 0):
                raise ValueError(f"table axis {name} = {ax!r}: need >= 2 increasing positive "
                                 "finite values (the axes are logarithmic)")
            setattr(self, name, [float(v) for v in ax])

    def solve_settings(self, Ca, L):
        """The solver settings of the entry at ``(Ca, L)``: :func:`solve_settings` of this
        spec."""
        return solve_settings(asdict(self), Ca, L)

    @property
    def shape(self):
        return (len(self.Ca), len(self.B), len(self.L), len(self.KC))

    def fingerprint(self):
        """Hash of everything that changes the values (not the chunking)."""
        from ..solver import SOLVER_VERSION, control_limits
        d = asdict(self)
        d.pop("chunk")
        # axes to 12 digits: numpy releases differ in the last bit of geomspace, which changes
        # no solve but would change an exact hash
        for name in ("Ca", "B", "L", "KC"):
            d[name] = [float(f"{v:.12g}") for v in d[name]]
        if not d["accuracy_control"]:
            d.pop("accuracy_control")  # tables built before the option existed keep their hash
        else:
            # with the controls (time step and grid), their limits move the values
            d["control_limits"] = control_limits()
        if d["added_mass"] == "projected":
            d.pop("added_mass")        # likewise
        if d["control_above_CaL"] is None:
            d.pop("control_above_CaL")  # likewise
        else:
            d["control_limits"] = control_limits()
            d["control_rule"] = f"Ca L >= X (1 - {CONTROL_THRESHOLD_RTOL:g})"
        d["solver_version"] = SOLVER_VERSION
        return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()[:16]

    def points(self):
        """All grid points as an (npoints, 4) array, C order over (Ca, B, L, KC)."""
        g = np.meshgrid(self.Ca, self.B, self.L, self.KC, indexing="ij")
        return np.stack([a.ravel() for a in g], axis=1)




#: relative tolerance of the ``control_above_CaL`` comparison (see :func:`solve_settings`)
CONTROL_THRESHOLD_RTOL = 1e-9


def parse_control_threshold(text):
    """``TableSpec.control_above_CaL`` from the text of a command-line option: ``"none"`` (any
    case) gives None (fixed settings everywhere), a number a positive finite Ca L; anything else
    raises ValueError naming the value."""
    if str(text).strip().lower() == "none":
        return None
    return _threshold(text, text)


def _threshold(value, given):
    try:
        value = float(value)
    except (TypeError, ValueError):
        value = float("nan")
    if not 0 < value < float("inf"):
        raise ValueError(f"table control_above_CaL = {given!r}: must be a positive finite Ca L, "
                         "or None ('none' on the command line: fixed settings everywhere)")
    return value


def solve_settings(settings, Ca, L):
    """``blade.solve`` keywords of a table entry at ``(Ca, L)`` from a table's settings (a
    :class:`TableSpec` as a dict, or a built table's attributes; entries missing from older
    tables take the solver defaults of their time): the fixed grid, steps and cycle cap, or
    above ``control_above_CaL`` the solver's accuracy controls with its own cycle cap and
    refinements."""
    from ..solver.options import DEFAULT_MAX_CYCLES, MAX_REFINEMENTS

    above = settings.get("control_above_CaL")
    # Ca L >= X: a node pair whose product is X up to rounding gets the controls whatever the
    # last bits of the axes (numpy releases differ there; the fingerprint hashes 12 digits)
    controlled = bool(settings.get("accuracy_control", False)) or (
        above is not None and not isinstance(above, str)
        and Ca * L >= float(above) * (1.0 - CONTROL_THRESHOLD_RTOL))
    out = {"n": int(settings["n"]), "steps_per_period": int(settings["steps_per_period"]),
           "tol": float(settings["tol"]), "accuracy_control": controlled,
           "max_cycles": int(settings["max_cycles"]),
           "max_refinements": int(settings.get("max_refinements", 3))}
    if controlled and above is not None and not settings.get("accuracy_control", False):
        out.update(max_cycles=DEFAULT_MAX_CYCLES, max_refinements=MAX_REFINEMENTS)
    return out
