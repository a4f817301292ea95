"""Scene tables: the effective length of one element, solved for its own blade (or stem) over the
wave conditions a scene visits.

A vegetation element of a scene is a fixed blade: its length, width, thickness, rigidity,
density, cross-section, coefficient laws and attachment do not change along a transect; only the
local orbital velocity ``U`` at its fixed end and the wave period ``T`` do. Its dimensionless
groups then lie on a two-parameter surface, conveniently described by ``KC = U T / b`` and ``T``:
at fixed ``KC`` the length ratio ``L = 2 pi l / (b KC)`` is fixed and only the Cauchy number
changes, ``Ca ~ (KC b / T)^2`` (``l_e/l`` follows the paper's power laws there), while the
coefficient laws, whose kinks sit at fixed ``KC``, vary only along ``KC``. A scene table is
therefore a set of *rows* of constant ``T``, each a 1-D cubic Hermite interpolant of
``log(l_e/l)`` over ``log KC`` (modified Akima slopes, nodes on the coefficient kinks), and
linear in ``log T`` between rows (exact for a power law in ``T``).

Nodes lie on fixed lattices (``KC = 2^(i/2)``, ``T = 2^(j/2)`` s, plus the kinks; a single row at
the exact period of regular waves), so that tables over different ranges share their solves.
Every table is checked against direct solves between its nodes (the midpoint of every interval
along ``KC`` in each row, and a row halfway in ``log T`` between neighbouring rows); an interval
whose midpoint is off by more than ``tolerance`` (0.5 %) gets the midpoint as a node and is
checked again. Every solve is cached on disk by everything that changes its answer: the element
(:class:`BladeProperties`), the coefficient laws, the solver version and the control limits.

Entry points: :func:`build_scene_table` (or :meth:`SceneTable.ensure` to extend a table to more
conditions) and :meth:`SceneTable.lookup`.
"""
from __future__ import annotations

import hashlib
import json
import math
import time
import warnings
from dataclasses import asdict, dataclass, field

import numpy as np

from ..coefficients import (CD_STEADY_FLAT_PLATE, CF_DEFAULT, CM_CYLINDER,
                            added_mass_coefficient_keulegan_carpenter, cylinder_kinks,
                            drag_coefficient_cheng2013, drag_coefficient_cylinder,
                            drag_coefficient_graham)
from ..constants import GRAVITY, NU_WATER, RHO_SEAWATER
from ..io import cache_dir, write_text
from .parallel import parallel_map

SCENE_FORMAT = "canopy-waves scene table v1"
#: relative interpolation error a table may show at its check points
TOLERANCE = 0.005
#: wall-time guard of one solve [s] unless the solve options name their own ``max_seconds``
#: (``None``: none). The solves of the shipped scenarios take under a few seconds each
#: (benchmarks/bench_scene_tables.py); without a guard one kelp blade of the Zhu et al. set with
#: the projected added mass refined to n = 1024 at 7680 steps per period and ran for over
#: 35 minutes. A guarded solve keeps what it had (the coarser grid's result when the guard
#: stops a grid refinement, docs/numerics.md), and a solve the guard stopped short of a periodic
#: state is a node flagged not converged (status 1), as any non-periodic blade is.
SOLVE_SECONDS = 120.0
#: lattice steps per octave of the first nodes along KC and T (refinement halves them locally)
KC_STEPS_PER_OCTAVE = 2
T_STEPS_PER_OCTAVE = 2
#: conditions whose periods span less than this factor get two rows just around them, this much
#: wider on either side
NARROW_PERIODS = 1.05
PERIOD_MARGIN = 0.02
#: at most this many halvings of an interval by the check
MAX_REFINEMENT_LEVELS = 5
#: errors of le are judged relative to max(|le|, this), as in the solver's controls
LE_FLOOR = 0.01
#: the variables kept per solved point, and the status codes
VARIABLES = ("le_dissipation", "le_rms", "le_max", "tip_excursion")
OK, NOT_CONVERGED, FAILED = 0, 1, 2


# --------------------------------------------------------------------------------------------
# the element
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class BladeProperties:
    """One vegetation element as a blade solve needs it (SI units).

    Attributes
    ----------
    length, width : float
        Element length ``l`` and frontal width ``b`` [m] (the diameter of a cylinder).
    density : float
        Material density ``rho_v`` [kg m-3].
    flexural_rigidity : float
        ``EI`` [N m2].
    thickness : float, optional
        Blade thickness ``d`` [m] (flat blades; a cylinder's area thickness is ``pi D / 4``).
    section : {"flat", "cylinder"}
        Cross-section: the drag law is Graham's flat-plate law with the flat-plate added-mass fit
        (the paper's), or the circular-cylinder law
        (:func:`blade.coefficients.drag_coefficient_cylinder`) with ``C_M = 1``.
    attachment : {"bed", "top"}
        Fixed at its lower end (on the bed, or standing up from a line) or hanging from its
        upper end (:func:`blade.solve`, ``attachment``).
    clearance : float
        Distance [m] from the fixed end to the surface the element cannot pass: the bed below
        a standing element, the water surface above a hanging one (``inf``: none within reach).
    rho, g, nu : float
        Water density [kg m-3], gravity [m s-2], kinematic viscosity [m2 s-1].
    CD, CM : float, optional
        Constant coefficients instead of the section's laws.
    CF : float
        Skin-friction coefficient.
    added_mass : str
        Added-mass form of the solver.
    drag_coefficients : {"oscillatory", "steady"}
        The section's drag law in oscillatory flow (Graham; Cheng times the DNV wake
        amplification) or its steady value (1.95 for a flat plate; Cheng 2013 for a cylinder).
    """

    length: float
    width: float
    density: float
    flexural_rigidity: float
    thickness: float | None = None
    section: str = "flat"
    attachment: str = "bed"
    clearance: float = 0.0
    rho: float = RHO_SEAWATER
    g: float = GRAVITY
    nu: float = NU_WATER
    CD: float | None = None
    CM: float | None = None
    CF: float = CF_DEFAULT
    added_mass: str = "rate"
    drag_coefficients: str = "oscillatory"

    def __post_init__(self):
        from ..checks import require_positive
        from ..forcing import ATTACHMENTS
        for name in ("length", "width", "density", "flexural_rigidity", "rho", "g", "nu"):
            object.__setattr__(self, name, require_positive(name, getattr(self, name)))
        if self.section not in ("flat", "cylinder"):
            raise ValueError(f"section = {self.section!r}: must be 'flat' or 'cylinder'")
        if self.drag_coefficients not in ("oscillatory", "steady"):
            raise ValueError(f"drag_coefficients = {self.drag_coefficients!r}: must be "
                             "'oscillatory' or 'steady'")
        if self.section == "flat":
            object.__setattr__(self, "thickness", require_positive("thickness", self.thickness))
        if self.attachment not in ATTACHMENTS:
            raise ValueError(f"attachment = {self.attachment!r}: must be one of "
                             f"{list(ATTACHMENTS)}")
        if not (self.clearance >= 0):
            raise ValueError(f"clearance = {self.clearance!r} m: must be >= 0 (or inf)")

    # -- groups and coefficients
    def groups(self, velocity, period):
        """:func:`blade.dimensionless_groups` at velocities [m s-1] and periods [s]."""
        from ..model import dimensionless_groups
        return dimensionless_groups(self.length, self.width, self.thickness, None, self.density,
                                    period, velocity, section=self.section, rho=self.rho,
                                    g=self.g, flexural_rigidity=self.flexural_rigidity)

    def coefficients(self, velocity, period):
        """``(C_D, C_M)`` at the conditions: the section's laws (or the constants given)."""
        U = np.asarray(velocity, float)
        KC = U * np.asarray(period, float) / self.width
        steady = self.drag_coefficients == "steady"
        if self.section == "flat":
            cd = np.full(np.shape(KC), CD_STEADY_FLAT_PLATE) if steady \
                else drag_coefficient_graham(KC)
            cm = added_mass_coefficient_keulegan_carpenter(KC)
        else:
            Re = U * self.width / self.nu
            cd = drag_coefficient_cheng2013(Re) if steady else drag_coefficient_cylinder(KC, Re)
            cm = np.full(np.shape(KC), CM_CYLINDER)
        if self.CD is not None:
            cd = np.full(np.shape(KC), float(self.CD))
        if self.CM is not None:
            cm = np.full(np.shape(KC), float(self.CM))
        return np.asarray(cd, float), np.asarray(cm, float)

    def kinks(self):
        """KC where the coefficient laws have kinks (nodes of every row)."""
        if self.CD is not None and self.CM is not None:
            return ()
        if self.section == "cylinder":
            return () if self.CD is not None else cylinder_kinks()
        from .spec import kc_kinks
        return tuple(kc_kinks())

    def key(self, solve_options=None):
        """Hash of everything that changes a solve of this element (cache key)."""
        from ..solver import SOLVER_VERSION, control_limits
        d = {k: (repr(v) if isinstance(v, float) else v) for k, v in asdict(self).items()}
        if d["drag_coefficients"] == "oscillatory":
            del d["drag_coefficients"]   # the solves cached before the option existed stay valid
        d.update(solver_version=SOLVER_VERSION, control_limits=control_limits(),
                 solve_options=sorted((solve_options or {}).items()), format=SCENE_FORMAT)
        return hashlib.sha256(json.dumps(d, sort_keys=True, default=repr).encode()
                              ).hexdigest()[:20]

    def describe(self):
        what = "cylinder" if self.section == "cylinder" else "flat blade"
        hang = {"bed": "standing", "top": "hanging"}[self.attachment]
        return (f"{hang} {what} l = {self.length:g} m, b = {self.width:g} m, "
                f"EI = {self.flexural_rigidity:.3g} N m2, rho_v = {self.density:g} kg/m3")


def solve_element(task):
    """Solve one point ``(props_dict, KC, T, solve_options)``: returns ``(KC, T, values,
    status, seconds)`` and never raises (a failed solve is status FAILED with NaN values)."""
    props, KC, T, options = task
    # the default guard is not part of the cache key (the options as given are): a point
    # solved without it is as good or better
    options = {"max_seconds": SOLVE_SECONDS, **options}
    p = BladeProperties(**props)
    U = KC * p.width / T
    g = p.groups(U, T)
    cd, cm = p.coefficients(U, T)
    from ..solver import SolverError, solve
    t0 = time.perf_counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            r = solve(**g.as_dict(), CD=float(cd), CM=float(cm), CF=p.CF,
                      added_mass=p.added_mass, attachment=p.attachment,
                      bed_gap=(p.clearance / p.length) if math.isfinite(p.clearance) else 1e6,
                      **options)
    except SolverError:
        return KC, T, [math.nan] * len(VARIABLES), FAILED, time.perf_counter() - t0
    s = r.summary
    vals = [float(s[v]) for v in VARIABLES]
    status = OK if s["converged"] and vals[0] > 0 and vals[1] > 0 else NOT_CONVERGED
    return KC, T, vals, status, time.perf_counter() - t0


# --------------------------------------------------------------------------------------------
# the cache
# --------------------------------------------------------------------------------------------
def _point_key(KC, T):
    return f"{KC:.12g},{T:.12g}"


class _Cache:
    """Solved points of one element on disk (one JSON file per key); a corrupt file is reported
    and ignored (its points are solved again), concurrent writers merge their points."""

    def __init__(self, props, options, enabled=True):
        self.key = props.key(options)
        self.enabled = enabled
        self.path = cache_dir("scene") / f"{self.key}.json" if enabled else None
        self.points = self._read() if enabled else {}

    def _read(self):
        if not self.path.exists():
            return {}
        try:
            data = json.loads(self.path.read_text())
            if data.get("key") != self.key or data.get("format") != SCENE_FORMAT:
                raise ValueError("key or format mismatch")
            return {k: (v[0], int(v[1])) for k, v in data["points"].items()}
        except Exception as exc:
            warnings.warn(f"scene-table cache {self.path} is corrupt or foreign ({exc}); its "
                          "points will be solved again", RuntimeWarning, stacklevel=3)
            return {}

    def write(self, props):
        if not self.enabled:
            return
        merged = {**self._read_quietly(), **self.points}
        write_text(self.path, json.dumps({"format": SCENE_FORMAT, "key": self.key,
                                          "element": asdict(props), "points": merged},
                                         default=repr))

    def _read_quietly(self):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return self._read()


# --------------------------------------------------------------------------------------------
# rows and interpolation
# --------------------------------------------------------------------------------------------
def _norm(v):
    """A node value to 12 significant digits: the same node computed two ways is one node."""
    return float(f"{v:.12g}")


def _lattice(lo, hi, per_octave, extra_lo=0):
    """Lattice values ``2^(i/per_octave)`` from the one at or below ``lo`` (and ``extra_lo``
    more below it) to the one at or above ``hi``."""
    a = math.floor(math.log2(lo) * per_octave + 1e-9) - extra_lo
    b = math.ceil(math.log2(hi) * per_octave - 1e-9)
    return [_norm(2.0 ** (i / per_octave)) for i in range(a, max(b, a + 1) + 1)]


def _log_mid(a, b):
    return _norm(math.sqrt(a * b))


@dataclass
class _Row:
    """One row of constant period: KC nodes and the log values with their makima slopes."""

    T: float
    KC: np.ndarray
    values: np.ndarray          # (nvar, nKC)
    status: np.ndarray
    slopes: np.ndarray = field(init=False)

    def __post_init__(self):
        from .lookup import node_slopes
        x = np.log(self.KC)
        logv = np.log(np.maximum(self.values, 1e-300))
        if x.size == 1:
            self.slopes = np.zeros_like(logv)
        else:
            self.slopes = node_slopes(logv, x, axis=1)
        self.logv = logv

    def __call__(self, KC):
        """log(values) at KC (nvar, npoints); outside the nodes the edge value is held."""
        x = np.log(self.KC)
        q = np.log(np.asarray(KC, float))
        if x.size == 1:
            return np.repeat(self.logv, q.size, axis=1)
        i = np.clip(np.searchsorted(x, q) - 1, 0, x.size - 2)
        h = x[i + 1] - x[i]
        t = np.clip((q - x[i]) / h, 0.0, 1.0)
        t2, t3 = t * t, t * t * t
        h00, h10, h01, h11 = 2 * t3 - 3 * t2 + 1, t3 - 2 * t2 + t, -2 * t3 + 3 * t2, t3 - t2
        v, m = self.logv, self.slopes
        return (h00 * v[:, i] + h10 * h * m[:, i] + h01 * v[:, i + 1] + h11 * h * m[:, i + 1])


class SceneTable:
    """The effective lengths of one element over the conditions of a scene.

    Build it with :func:`build_scene_table`; :meth:`lookup` interpolates, :meth:`ensure`
    extends it to more conditions (solving only what is missing), :meth:`to_dataset` returns
    its nodes and check as an ``xarray.Dataset``.
    """

    def __init__(self, props, *, tolerance=TOLERANCE, solve_options=None, cache=True,
                 workers=None, scheduler=None, progress=True):
        self.props = props
        self.tolerance = float(tolerance)
        self.options = dict(solve_options or {})
        self._cache = _Cache(props, self.options, cache)
        self.workers, self.scheduler, self.progress = workers, scheduler, progress
        self.rows = {}              # T -> sorted list of KC nodes
        self.need = {}              # (T_a, T_b) of neighbouring rows -> KC range to cover
        self.checks = []            # (KC, T, interpolated, solved, error)
        self.solved_now = 0         # points solved (not from the cache) by this object
        self.seconds = 0.0
        self._prepared = None

    # -- solving
    @property
    def cache_path(self):
        return self._cache.path

    def _unsolved(self, points):
        """The ``(KC, T)`` of ``points`` the cache lacks, each once, in their order."""
        todo, seen = [], set()
        for KC, T in points:
            k = _point_key(KC, T)
            if k not in self._cache.points and k not in seen:
                seen.add(k)
                todo.append((KC, T))
        return todo

    def _solve(self, points, what="scene table"):
        """Make sure every ``(KC, T)`` in ``points`` is solved (cache first, then in
        parallel)."""
        todo = self._unsolved(points)
        if not todo:
            return
        t0 = time.perf_counter()
        _prime_solver()
        props = asdict(self.props)
        tasks = [(props, KC, T, self.options) for KC, T in todo]
        from tqdm.auto import tqdm
        bar = tqdm(total=len(tasks), disable=not self.progress or len(tasks) < 4, unit="solve",
                   desc=what, leave=False)
        try:
            for KC, T, vals, status, _ in parallel_map(solve_element, tasks, self.workers,
                                                       self.scheduler):
                self._cache.points[_point_key(KC, T)] = (vals, status)
                bar.update(1)
        finally:
            bar.close()
        self.solved_now += len(tasks)
        self.seconds += time.perf_counter() - t0
        self._cache.write(self.props)

    def _value(self, KC, T):
        vals, status = self._cache.points[_point_key(KC, T)]
        return np.asarray(vals, float), status

    # -- the structure
    def _row_nodes(self, T, lo, hi):
        """The KC nodes a row needs to cover [lo, hi]: lattice nodes, one more below (for the
        slope at the low end, where the conditions move as the waves decay), and the kinks
        inside."""
        nodes = _lattice(lo, hi, KC_STEPS_PER_OCTAVE, extra_lo=1)
        nodes += [_norm(k) for k in self.props.kinks() if nodes[0] < k < nodes[-1]]
        return sorted(set(nodes) | set(self.rows.get(T, ())))

    def ensure(self, velocity, period, margin=(0.8, 1.0)):
        """Extend the table so that it covers every ``(U, T)`` given (arrays, broadcast), with
        ``margin`` on U (factors on the lowest and the highest), and check it; returns self.

        The default margin reaches below the conditions only: the fixed point of a transect
        starts from the shoaling-only field, an upper bound of every later one, and lowers the
        velocities from there."""
        U, T = (np.ravel(a) for a in np.broadcast_arrays(np.asarray(velocity, float),
                                                          np.asarray(period, float)))
        ok = np.isfinite(U) & np.isfinite(T) & (U > 0) & (T > 0)
        U, T = U[ok], T[ok]
        if not U.size:
            return self
        if self._prepared is not None and not self._missing(U, T, margin).any():
            return self
        KC = U * T / self.props.width
        KC_lo, KC_hi = KC * margin[0], KC * margin[1]
        if np.ptp(T) == 0 and (not self.rows or set(self.rows) == {_norm(float(T[0]))}):
            # regular waves: one row at the exact period
            Ts = [_norm(float(T[0]))]
        elif T.max() / T.min() < NARROW_PERIODS:
            # the peak period of a spectrum that hardly changes along the transect: rows just
            # around it (a lattice row pair would span a factor sqrt(2) for nothing)
            have = sorted(self.rows)
            Ts = have + ([] if have and have[0] <= T.min() else
                         [_norm(T.min() / (1 + PERIOD_MARGIN))]) \
                + ([] if have and have[-1] >= T.max() else [_norm(T.max() * (1 + PERIOD_MARGIN))])
            Ts = sorted(set(Ts))
        else:
            Ts = sorted(set(_lattice(T.min(), T.max(), T_STEPS_PER_OCTAVE)) | set(self.rows))
        for Tj in Ts:
            self.rows.setdefault(Tj, [])
        # the KC range each interval between neighbouring rows must cover (both of its rows
        # are read by the log-T interpolation there)
        if len(Ts) == 1:
            self._add_need((Ts[0], Ts[0]), KC_lo.min(), KC_hi.max())
        else:
            j = np.clip(np.searchsorted(Ts, T) - 1, 0, len(Ts) - 2)
            for jj in np.unique(j):
                sel = j == jj
                self._add_need((Ts[jj], Ts[jj + 1]), KC_lo[sel].min(), KC_hi[sel].max())
        self._fill_rows()
        self._check()
        self._prepare()
        return self

    def _add_need(self, interval, lo, hi):
        old = self.need.get(interval)
        if old is not None:
            lo, hi = min(lo, old[0]), max(hi, old[1])
        self.need[interval] = (float(lo), float(hi))

    def _row_need(self, T):
        """The KC range row ``T`` must cover: that of the intervals within one row of it (the
        interpolation in T reads the two rows of an interval and, for its slopes, the rows on
        either side)."""
        Ts = sorted(self.rows)
        i = Ts.index(T)
        near = set(Ts[max(i - 2, 0):i + 3])
        spans = [v for (a, b), v in self.need.items() if a in near and b in near
                 and (T in (a, b) or abs(Ts.index(a) - i) <= 2)]
        return (min(v[0] for v in spans), max(v[1] for v in spans)) if spans else None

    def _fill_rows(self):
        """Give every row the nodes its intervals need, then solve every node."""
        for T in list(self.rows):
            span = self._row_need(T)
            if span is not None:
                self.rows[T] = self._row_nodes(T, *span)
        self.rows = {T: nodes for T, nodes in self.rows.items() if nodes}
        self._solve([(KC, T) for T, nodes in self.rows.items() for KC in nodes])

    def _check(self):
        """Halve every interval whose midpoint is off by more than the tolerance, along KC in
        every row and between rows along T, until all check points agree."""
        for level in range(MAX_REFINEMENT_LEVELS + 1):
            self._prepare()
            pts, kc_checks, t_checks = [], {}, {}
            for T, nodes in self.rows.items():
                lo, hi = self._row_need(T)
                kc_checks[T] = [_log_mid(a, b) for a, b in zip(nodes, nodes[1:])
                                if b > lo and a < hi]
                pts += [(k, T) for k in kc_checks[T]]
            for (a, b), (lo, hi) in self.need.items():
                if a == b:
                    continue
                Tm = _log_mid(a, b)
                # the lattice KC of the interval's range, at the period halfway between
                ks = [k for k in _lattice(lo, hi, KC_STEPS_PER_OCTAVE) if lo <= k <= hi] \
                    or [_log_mid(lo, hi)]
                t_checks[(a, b)] = (Tm, ks)
                pts += [(k, Tm) for k in ks]
            self._solve(pts, "scene-table check")
            self.checks = []
            refine_rows, split = {}, []
            for T, ks in kc_checks.items():
                for KC in ks:
                    if self._record_check(KC, T):
                        refine_rows.setdefault(T, []).append(KC)
            for interval, (Tm, ks) in t_checks.items():
                if any([self._record_check(KC, Tm) for KC in ks]):
                    split.append(interval)
            if not refine_rows and not split:
                return
            if level == MAX_REFINEMENT_LEVELS:
                break
            for T, ks in refine_rows.items():
                self.rows[T] = sorted(set(self.rows[T]) | set(ks))
            for a, b in split:
                Tm = t_checks[(a, b)][0]
                span = self.need.pop((a, b))
                self.need[(a, Tm)] = span
                self.need[(Tm, b)] = span
                self.rows[Tm] = []
            self._fill_rows()
        worst = max(c[4] for c in self.checks)
        warnings.warn(f"scene table of {self.props.describe()}: after {MAX_REFINEMENT_LEVELS} "
                      f"refinements the interpolation is still {100 * worst:.2g} % off a direct "
                      f"solve (tolerance {100 * self.tolerance:g} %)", RuntimeWarning,
                      stacklevel=3)

    def _record_check(self, KC, T):
        """Compare the interpolation at ``(KC, T)`` with its solve; True if it is off by more
        than the tolerance (failed solves are not judged)."""
        vals, status = self._value(KC, T)
        if status == FAILED:
            return False
        got = float(np.exp(self._interp(np.array([KC * self.props.width / T]),
                                        np.array([T]))[0][0]))
        err = abs(got - vals[0]) / max(abs(vals[0]), LE_FLOOR)
        self.checks.append((KC, T, got, float(vals[0]), err))
        return err > self.tolerance

    def _prepare(self):
        rows = []
        for T in sorted(self.rows):
            nodes = self.rows[T]
            vals = np.array([self._value(k, T)[0] for k in nodes]).T   # (nvar, nKC)
            status = np.array([self._value(k, T)[1] for k in nodes])
            bad = status == FAILED
            if bad.all():
                raise RuntimeError(f"scene table of {self.props.describe()}: every solve of "
                                   f"the row T = {T:g} s failed")
            if bad.any():   # a failed node takes the interpolation of its row's good nodes
                good = ~bad
                for v in range(vals.shape[0]):
                    vals[v, bad] = np.exp(np.interp(np.log(np.asarray(nodes)[bad]),
                                                    np.log(np.asarray(nodes)[good]),
                                                    np.log(np.maximum(vals[v, good], 1e-300))))
            rows.append(_Row(T, np.asarray(nodes, float), np.maximum(vals, 1e-300), status))
        self._prepared = rows

    # -- lookup
    def _missing(self, U, T, margin=(1.0, 1.0)):
        """Which conditions the table does not cover (outside its rows or their KC)."""
        if self._prepared is None:
            return np.ones(np.shape(U), bool)
        rows = self._prepared
        Ts = np.array([r.T for r in rows])
        KC = np.asarray(U) * np.asarray(T) / self.props.width
        out = np.zeros(np.shape(KC), bool)
        if len(rows) == 1:
            out |= ~np.isclose(T, Ts[0], rtol=1e-12, atol=0.0)
        else:
            out |= (T < Ts[0] * (1 - 1e-12)) | (T > Ts[-1] * (1 + 1e-12))
        j = np.clip(np.searchsorted(Ts, T) - 1, 0, max(len(rows) - 2, 0))
        for jj in np.unique(j):
            sel = j == jj
            for r in rows[jj:jj + 2]:
                out[sel] |= (KC[sel] * margin[0] < r.KC[0] * (1 - 1e-12)) \
                    | (KC[sel] * margin[1] > r.KC[-1] * (1 + 1e-12))
        return out

    def _interp(self, U, T):
        """log(values) (nvar, npoints): each row's Hermite interpolant at the points' KC, then
        cubic Hermite in log T through the rows around them (slopes from the neighbouring rows,
        a secant where a row does not cover the point)."""
        rows = self._prepared
        KC = np.asarray(U, float) * np.asarray(T, float) / self.props.width
        T = np.asarray(T, float)
        if len(rows) == 1:
            return rows[0](KC)
        x = np.log([r.T for r in rows])
        lt = np.log(T)
        j = np.clip(np.searchsorted(x, lt) - 1, 0, len(rows) - 2)
        out = np.empty((len(VARIABLES), KC.size))
        for jj in np.unique(j):
            sel = j == jj
            k = KC[sel]
            v0, v1 = rows[jj](k), rows[jj + 1](k)
            h = x[jj + 1] - x[jj]
            sec = (v1 - v0) / h

            def slope(i, other_sec, left):
                # the derivative at row i: the mean of the secants on both sides where the row
                # beyond covers the points, else the secant of the interval itself
                nb = i - 1 if left else i + 1
                if nb < 0 or nb >= len(rows):
                    return sec
                covered = (k >= rows[nb].KC[0]) & (k <= rows[nb].KC[-1])
                vn = rows[nb](k)
                s_nb = (rows[i](k) - vn) / (x[i] - x[nb])
                return np.where(covered, 0.5 * (sec + s_nb), sec)

            m0 = slope(jj, sec, True)
            m1 = slope(jj + 1, sec, False)
            t = np.clip((lt[sel] - x[jj]) / h, 0.0, 1.0)
            t2, t3 = t * t, t * t * t
            out[:, sel] = ((2 * t3 - 3 * t2 + 1) * v0 + (t3 - 2 * t2 + t) * h * m0
                           + (-2 * t3 + 3 * t2) * v1 + (t3 - t2) * h * m1)
        return out

    def covers(self, velocity, period, margin=(1.0, 1.0)):
        """Whether the table covers every ``(U, T)`` given (with ``margin`` on U), so that
        :meth:`ensure` would add nothing."""
        U, T = (np.ravel(a) for a in np.broadcast_arrays(np.asarray(velocity, float),
                                                          np.asarray(period, float)))
        ok = np.isfinite(U) & np.isfinite(T) & (U > 0) & (T > 0)
        return self._prepared is not None and not self._missing(U[ok], T[ok], margin).any()

    def lookup(self, velocity, period, kind="dissipation"):
        """``l_e/l`` (``kind`` "dissipation", "rms" or "max") at velocities ``U`` [m s-1] at the
        fixed end and periods ``T`` [s] (broadcast); returns ``(values, outside)``, where
        ``outside`` marks conditions the table does not cover (edge values held there: call
        :meth:`ensure` first to extend it)."""
        var = {"dissipation": 0, "rms": 1, "max": 2, "tip_excursion": 3}[kind]
        U, T = np.broadcast_arrays(np.asarray(velocity, float), np.asarray(period, float))
        shape = U.shape
        if self._prepared is None:
            raise RuntimeError("the scene table is empty: call ensure(velocity, period) first")
        vals = np.exp(self._interp(U.ravel(), T.ravel())[var]).reshape(shape)
        return vals, self._missing(U.ravel(), T.ravel()).reshape(shape)

    # -- reports
    @property
    def nodes(self):
        return sum(len(v) for v in self.rows.values())

    def check_summary(self):
        """``(points, largest error, median error)`` of the last check."""
        if not self.checks:
            return 0, 0.0, 0.0
        e = np.array([c[4] for c in self.checks])
        return len(e), float(e.max()), float(np.median(e))

    def describe(self):
        npts, worst, med = self.check_summary()
        Ts = sorted(self.rows)
        kc = [k for nodes in self.rows.values() for k in nodes]
        return (f"scene table of the {self.props.describe()}: {self.nodes} nodes in "
                f"{len(Ts)} row(s) T = {Ts[0]:.3g}-{Ts[-1]:.3g} s, KC = {min(kc):.3g}-"
                f"{max(kc):.3g}; checked at {npts} points between nodes: largest error "
                f"{100 * worst:.2g} % (median {100 * med:.2g} %, tolerance "
                f"{100 * self.tolerance:g} %); {self.solved_now} solved now in "
                f"{self.seconds:.1f} s, cache {self.cache_path}")

    def to_dataset(self):
        """The nodes as an ``xarray.Dataset`` (dimension ``node``) with the check."""
        import xarray as xr
        rows = [(T, k) for T in sorted(self.rows) for k in self.rows[T]]
        vals = np.array([self._value(k, T)[0] for T, k in rows]).reshape(-1, len(VARIABLES))
        status = np.array([self._value(k, T)[1] for T, k in rows], dtype="int8")
        T = np.array([r[0] for r in rows])
        KC = np.array([r[1] for r in rows])
        U = KC * self.props.width / T
        g = self.props.groups(U, T)
        data = {v: ("node", vals[:, i], {"units": "1"}) for i, v in enumerate(VARIABLES)}
        data.update(
            status=("node", status, {"flag_values": "0 1 2",
                                     "flag_meanings": "converged not_converged failed"}),
            Ca=("node", np.asarray(g.Ca), {"units": "1"}), B=((), float(np.ravel(g.B)[0])),
            L=("node", np.asarray(g.L), {"units": "1"}))
        npts, worst, med = self.check_summary()
        return xr.Dataset(
            data,
            coords={"KC": ("node", KC, {"units": "1", "long_name": "Keulegan-Carpenter number"}),
                    "period": ("node", T, {"units": "s"}),
                    "velocity": ("node", U, {"units": "m s-1",
                                             "long_name": "orbital velocity at the fixed end"})},
            attrs={"format": SCENE_FORMAT, "element": self.props.describe(),
                   "cache_key": self._cache.key, "check_points": npts,
                   "check_max_error": worst, "check_median_error": med,
                   "tolerance": self.tolerance})


_PRIMED = False


def _prime_solver():
    """Load the solver's compiled code once in this process before workers fork from it."""
    global _PRIMED
    if not _PRIMED:
        from ..solver import solve
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            solve(Ca=1.0, B=0.0, KC=10.0, L=2.0, n=8, steps_per_period=16, max_cycles=2,
                  accuracy_control=False)
        _PRIMED = True


def build_scene_table(props, velocity, period, *, tolerance=TOLERANCE, solve_options=None,
                      cache=True, workers=None, scheduler=None, progress=True):
    """The scene table of element ``props`` over the conditions ``(velocity, period)``.

    Parameters
    ----------
    props : BladeProperties
        The element.
    velocity, period : array_like
        The orbital velocity amplitudes at the fixed end [m s-1] and periods [s] the scene
        visits (broadcast: e.g. one velocity per node and one period per frequency).
    tolerance : float
        Largest relative interpolation error at the check points (default 0.5 %).
    solve_options : dict, optional
        Keywords of :func:`blade.solve` for every solve (default: its defaults, with the
        accuracy controls, and a wall-time guard of :data:`SOLVE_SECONDS` per solve unless
        they give their own ``max_seconds``).
    cache : bool
        Keep and reuse the solves on disk (``blade.io.cache_dir("scene")``).
    workers, scheduler
        Parallel solves (:func:`blade.tables.parallel.parallel_map`): local processes (default:
        all cores) or a dask.distributed scheduler address.
    progress : bool
        A tqdm bar while solving.
    """
    if not isinstance(props, BladeProperties):
        raise TypeError("props must be a blade.tables.BladeProperties")
    return SceneTable(props, tolerance=tolerance, solve_options=solve_options, cache=cache,
                      workers=workers, scheduler=scheduler,
                      progress=progress).ensure(velocity, period)


__all__ = ["BladeProperties", "SceneTable", "build_scene_table", "solve_element", "TOLERANCE"]
