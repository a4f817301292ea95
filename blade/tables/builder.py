"""Build a table (local processes or a dask.distributed cluster), resumably: finished chunks are
kept beside the output until the table is complete, and points where the solver failed are
filled from the solved points around them (:mod:`._inpaint`) and flagged."""
from __future__ import annotations

import json
import math
import os
import warnings
from dataclasses import asdict
from pathlib import Path

import numpy as np

from ..io import atomic_path, write_text
from ._inpaint import ca_slope, inpaint
from .direct import solve_point
from .parallel import parallel_map
from .spec import TABLE_FORMAT, VARIABLES, TableSpec
from .store import write_table


class PartialBuildError(RuntimeError):
    """A partial build on disk does not match the requested build or is corrupt."""


class ReuseError(ValueError):
    """A table given to ``build(..., reuse=...)`` was built with other settings."""


def solve_chunk(args):
    """Solve a chunk of points: (chunk_id, indices, points, spec) -> (chunk_id, indices, values)."""
    chunk_id, idx, pts, spec = args
    # table points are (Ca, B, L, KC), the order of the table's axes
    vals = np.array([solve_point(Ca=p[0], B=p[1], KC=p[3], L=p[2], spec=spec) for p in pts],
                    dtype=float)
    return chunk_id, idx, vals


class _PartialStore:
    """Finished chunks on disk beside the output file, so an interrupted build resumes."""

    def __init__(self, out_path: Path, spec: TableSpec):
        self.dir = Path(str(out_path) + ".partial")
        self.spec = spec
        self.fp = spec.fingerprint()

    def open(self):
        manifest = self.dir / "manifest.json"
        if self.dir.exists():
            try:
                info = json.loads(manifest.read_text())
            except Exception as exc:
                raise PartialBuildError(
                    f"partial build {self.dir} has an unreadable manifest ({exc}); delete the "
                    "folder to start over") from exc
            if info.get("fingerprint") != self.fp or info.get("chunk") != self.spec.chunk:
                raise PartialBuildError(
                    f"partial build {self.dir} was made with different settings (fingerprint "
                    f"{info.get('fingerprint')}, chunk {info.get('chunk')}; this build: {self.fp}, "
                    f"chunk {self.spec.chunk}); delete it or rebuild with the same settings")
        else:
            self.dir.mkdir(parents=True)
            write_text(manifest, json.dumps({"fingerprint": self.fp, "chunk": self.spec.chunk,
                                             "spec": asdict(self.spec)}))

    def load(self, nchunks):
        """Finished chunks {id: (idx, vals)}; corrupt or foreign chunk files are reported and
        recomputed, never used."""
        done = {}
        for f in sorted(self.dir.glob("chunk_*.npz")):
            try:
                cid = int(f.stem.split("_")[1])
                with np.load(f) as z:
                    if str(z["fingerprint"]) != self.fp:
                        raise ValueError("fingerprint mismatch")
                    idx, vals = z["idx"], z["vals"]
                if vals.shape != (idx.size, 6) or cid >= nchunks:
                    raise ValueError("wrong shape")
                done[cid] = (idx, vals)
            except Exception as exc:
                warnings.warn(f"partial table chunk {f} is corrupt or foreign ({exc}); "
                              "it will be recomputed", RuntimeWarning)
                f.unlink(missing_ok=True)
        return done

    def save(self, cid, idx, vals):
        with atomic_path(self.dir / f"chunk_{cid:06d}.npz", ".tmp.npz") as tmp:
            np.savez(tmp, idx=idx, vals=vals, fingerprint=np.array(self.fp))

    def remove(self):
        for f in self.dir.glob("*"):
            f.unlink()
        self.dir.rmdir()


def build(out_path, spec: TableSpec | None = None, *, workers=None, scheduler=None,
          progress=True, max_chunks=None, reuse=()):
    """Build a table and write it to ``out_path`` (netCDF), resuming any partial build.

    Parameters
    ----------
    out_path : path-like
        Output netCDF file. Finished chunks are kept in ``out_path + '.partial/'`` until the
        table is complete; a rerun after an interruption computes only the missing chunks.
    spec : TableSpec, optional
        Axes and fixed inputs (default: the shipped table's).
    workers : int, optional
        Local worker processes (default: all cores).
    scheduler : str, optional
        Address of a ``dask.distributed`` scheduler (e.g. ``tcp://host:8786``): the chunks run on
        that cluster instead of local processes.
    progress : bool
        Show a tqdm progress bar with an ETA.
    max_chunks : int, optional
        Stop after this many new chunks (leaves a resumable partial build; for tests).
    reuse : sequence of xarray.Dataset or path-like
        Built tables whose entries are copied instead of solved wherever their nodes are nodes
        of this build (e.g. a finer or wider grid around an existing table). A table is used
        only if it was built with exactly this build's settings (same fingerprint for its own
        axes: fixed inputs, resolution, controls, solver version); otherwise ``ValueError``
        (:class:`ReuseError`) names the settings that differ. Entries where it failed are copied as failed; where
        tables overlap, the first one given wins.

    Returns
    -------
    xarray.Dataset or None
        The table, or ``None`` when stopped early by ``max_chunks``.
    """
    from tqdm.auto import tqdm

    spec = spec or TableSpec()
    out_path = Path(out_path)
    copied, copied_vals = reused_entries(spec, reuse)   # before anything is written
    out_path.parent.mkdir(parents=True, exist_ok=True)
    pts = spec.points()
    nchunks = math.ceil(len(pts) / spec.chunk)
    store = _PartialStore(out_path, spec)
    store.open()
    done = store.load(nchunks)
    sd = asdict(spec)
    tasks = []
    for c in range(nchunks):
        if c in done:
            continue
        idx = np.arange(c * spec.chunk, min((c + 1) * spec.chunk, len(pts)))
        if copied[idx].all():   # nothing to solve: store the copies as a finished chunk
            store.save(c, idx, copied_vals[idx])
            done[c] = (idx, copied_vals[idx])
        else:
            tasks.append((c, idx[~copied[idx]], pts[idx[~copied[idx]]], sd))
    if max_chunks is not None:
        tasks = tasks[:max_chunks]
    bar = tqdm(total=len(pts), initial=sum(len(v[0]) for v in done.values()),
               disable=not progress, unit="pt", desc="l_e table", smoothing=0.05)
    try:
        for cid, idx, vals in parallel_map(solve_chunk, tasks, workers, scheduler):
            full = np.arange(cid * spec.chunk, min((cid + 1) * spec.chunk, len(pts)))
            merged = copied_vals[full].copy()
            merged[np.searchsorted(full, idx)] = vals
            store.save(cid, full, merged)
            done[cid] = (full, merged)
            bar.update(len(full))
    finally:
        bar.close()
    if len(done) < nchunks:
        return None
    ds = _assemble(spec, pts, done)
    write_table(ds, out_path)
    store.remove()
    return ds


def reused_entries(spec: TableSpec, tables):
    """Entries of ``spec``'s grid copied from built ``tables`` (see :func:`build`, ``reuse``):
    a boolean mask over ``spec.points()`` and the (npoints, 6) values in the layout of
    :func:`solve_chunk` (NaN where not copied; the refinement count is not stored in a table,
    so it is NaN)."""
    import dataclasses
    from .store import open_table
    npts = int(np.prod(spec.shape))
    mask = np.zeros(npts, dtype=bool)
    vals = np.full((npts, 6), np.nan)
    for table in tables:
        is_path = isinstance(table, (str, os.PathLike))
        ds = open_table(table) if is_path else table
        axes = {c: [float(v) for v in ds[c].values] for c in ("Ca", "B", "L", "KC")}
        own = dataclasses.replace(spec, **axes)
        if own.fingerprint() != ds.attrs.get("fingerprint"):
            here = setting_attributes(spec)
            # a key absent there is a table older than the setting, built with the default of
            # its time (no added_mass meant "projected"): named as absent, not guessed
            differ = [f"{k} = {_plain(ds.attrs[k])!r} there, {v!r} here" if k in ds.attrs
                      else f"{k} absent there (a table older than the setting), {v!r} here"
                      for k, v in here.items()
                      if k != "control_above_CaL"
                      and (k not in ds.attrs or not _same(ds.attrs[k], v))]
            # the threshold is written only when set: absent means None
            there = ds.attrs.get("control_above_CaL")
            if (there is None) != (spec.control_above_CaL is None):
                differ.append(f"control_above_CaL = {_plain(there)!r} there, "
                              f"{spec.control_above_CaL!r} here")
            raise ReuseError(
                f"table to reuse ({table if is_path else 'dataset'}) was built with other "
                f"settings ({'; '.join(differ) or 'fingerprint differs: the control limits'}): its "
                "entries would not be this build's; build without it, or with its settings")
        # node positions of this grid in the table's axes (-1: not a node there)
        where = []
        for c in ("Ca", "B", "L", "KC"):
            old = np.asarray(axes[c])
            new = np.asarray(getattr(spec, c))
            # the nearest node either side: axes equal to 12 digits (as the fingerprint
            # compares them) may differ in the last bits
            j = np.clip(np.searchsorted(old, new), 1, max(old.size - 1, 1))
            j = np.where(np.abs(old[j - 1] - new) <= np.abs(old[j] - new), j - 1, j)
            hit = np.isclose(old[j], new, rtol=1e-11, atol=0.0)
            where.append(np.where(hit, j, -1))
        g = np.meshgrid(*where, indexing="ij")
        hit = np.all([a >= 0 for a in g], axis=0).ravel() & ~mask
        if not hit.any():
            continue
        old_idx = tuple(a.ravel()[hit] for a in g)
        dims = ("Ca", "B", "L", "KC")
        status = ds["status"].transpose(*dims).values[old_idx].astype(float)
        for i, var in enumerate(VARIABLES):
            v = ds[var].transpose(*dims).values[old_idx]
            vals[hit, i] = np.where(status == 2, np.nan, v)  # failed there: failed here
        vals[hit, 4] = status
        mask |= hit
    return mask, vals


def setting_attributes(spec: TableSpec):
    """The settings of ``spec`` (all but the axes and the chunking) as a table stores them in its
    attributes: what :func:`reused_entries` compares to name the settings two tables differ in."""
    from ..solver import SOLVER_VERSION
    return {
        "S": spec.S, "rho_ratio": spec.rho_ratio, "CF": spec.CF,
        "CM": "KC law" if spec.CM is None else spec.CM,
        "n": spec.n, "steps_per_period": spec.steps_per_period, "tol": spec.tol,
        "max_cycles": spec.max_cycles, "solver_version": SOLVER_VERSION,
        "accuracy_control": int(spec.accuracy_control),
        "max_refinements": int(spec.max_refinements),
        "added_mass": spec.added_mass,
        # absent, not None: netCDF has no None (and tables before the option have no such key)
        **({} if spec.control_above_CaL is None else
           {"control_above_CaL": float(spec.control_above_CaL)}),
    }


def _plain(v):
    """A netCDF attribute as the Python value it was written from (np.float64(5.0) -> 5.0)."""
    return v.item() if isinstance(v, np.generic) else v


def _same(a, b):
    numbers = (int, float, np.number)
    if isinstance(a, numbers) and isinstance(b, numbers):
        return float(a) == float(b)
    return str(a) == str(b)   # strings as strings: solver version "1.10" is not "1.1"


def _assemble(spec: TableSpec, pts, done):
    import xarray as xr
    from ..coefficients import describe_models

    vals = np.full((len(pts), 6), np.nan)
    for idx, v in done.values():
        vals[idx] = v
    # a non-periodic run whose mean power over its last waves is negative (its stored energy
    # drifting, at low KC) has no usable effective length: count it as failed
    unusable = np.any(vals[:, :3] <= 0.0, axis=1) & (vals[:, 4] == 1)
    vals[unusable, :4] = np.nan
    vals[unusable, 4] = 2
    shape = spec.shape
    dims = ("Ca", "B", "L", "KC")
    names = {
        "le_rms": "effective length from the RMS base force, l_e,R / l",
        "le_max": "effective length from the maximum base force, l_e,M / l",
        "le_dissipation": "effective length from the cycle-averaged power taken from the flow",
        "tip_excursion": "horizontal tip excursion / (2 A_w)",
    }
    grid = {k: vals[:, i].reshape(shape).copy() for i, k in enumerate(VARIABLES)}
    filled = _fill_failed(grid, spec)
    data = {k: (dims, grid[k], {"units": "1", "long_name": names[k]}) for k in VARIABLES}
    data["filled"] = (dims, filled, {"long_name": "solver failed here; value filled from the "
                                                  "solved points around it (Laplace fill)"})
    data["status"] = (dims, vals[:, 4].reshape(shape).astype("int8"),
                      {"long_name": "solver outcome", "flag_values": "0 1 2",
                       "flag_meanings": "converged cycle_cap solver_error"})
    data["converged"] = (dims, (vals[:, 4] == 0).reshape(shape),
                         {"long_name": "periodic state reached within tolerance"})
    coords = {
        "Ca": ("Ca", spec.Ca, {"long_name": "Cauchy number rho b U_w^2 l^3 / (EI)", "units": "1"}),
        "B": ("B", spec.B, {"long_name": "buoyancy parameter (rho - rho_v) g b d l^3 / (EI)",
                            "units": "1"}),
        "L": ("L", spec.L, {"long_name": "blade length over wave excursion l / A_w", "units": "1"}),
        "KC": ("KC", spec.KC, {"long_name": "Keulegan-Carpenter number U_w T_w / b", "units": "1"}),
    }
    attrs = {
        "title": "Effective blade length l_e/l(Ca, B, L, KC) from the Luhar & Nepf (2016) model",
        "format": TABLE_FORMAT,
        **setting_attributes(spec),
        "coefficient_models": describe_models(None, spec.CM, spec.CF),
        "fingerprint": spec.fingerprint(),
        "interpolation": "in log(le): cubic Hermite (modified Akima slopes) over log(Ca), "
                         "log(B), log(L); linear over log(KC)",
        "reference": "Luhar & Nepf (2016) J. Fluids Struct. 61, 20-41",
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _fill_failed(grid, spec):
    """Fill points where the solver failed (NaN) so that lookups stay defined.

    The effective lengths are filled in log space, the tip excursion as it is, by the weighted
    Laplace equation over the grid (:mod:`blade._inpaint`): a hole takes the values the solved
    points around it imply along all four axes, mostly along Ca, and beyond ``Ca_max`` the
    paper's scaling sets the slope. Returns the mask of filled points.
    """
    axes = [np.log(np.asarray(getattr(spec, c), dtype=float)) for c in ("Ca", "B", "L", "KC")]
    mask = np.any([~np.isfinite(grid[var]) for var in VARIABLES], axis=0)
    slope = np.array([ca_slope(Lv) for Lv in spec.L])
    for var in VARIABLES:
        if var == "tip_excursion":
            grid[var] = inpaint(grid[var], mask, axes)
        else:
            # only the holes change: exp(log(v)) would move the solved values by an ulp
            logs = inpaint(np.log(np.where(mask, 1.0, grid[var])), mask, axes, top_slope=slope)
            grid[var] = np.where(mask, np.exp(logs), grid[var])
    return mask


