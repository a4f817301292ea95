"""Run a :class:`canopy.plan.Plan`: integrate the spectral wave-energy balance along the transect
and return an :class:`xarray.Dataset`.

    d(E(f) c_g(f)) / dx = -D_veg(f) - D_break(f) - D_fric(f)

The march itself is :func:`canopy._kernel.march` (exponential trapezoidal steps with sub-stepping,
see there). Components whose coefficients depend on the local waves (effective length from the
blade tables, C_D from KC or from a bulk law) are solved as a fixed point: march with the current
coefficients, re-evaluate them from the new wave field at every node in one vectorised call,
repeat until the largest relative change is below ``plan.tolerance``. The first guess uses the
undissipated (shoaling-only) wave field.

Output (units and long names as attributes): ``depth(x)``; spectral runs ``efth(x, freq)``,
``hs``, ``hrms``, ``tm01``, ``tm02``, ``tp``; regular waves ``height(x)``; ``energy_flux``;
``dissipation_<term>(x)`` [W m-2] and, for spectra, ``dissipation_<term>_spectrum(x, freq)``
[W m-2 Hz-1] for every active term; ``qb`` with Battjes-Janssen breaking; per vegetation
component ``present_<name>``, ``dissipation_vegetation_<name>``, ``le_l_<name>``, ``cd_<name>``
and for the effective-length method ``Ca_<name>``, ``KC_<name>``, ``L_<name>``,
``le_extrapolated_<name>``. Global attributes list the active and inactive terms with reasons,
and hold the run's summary as ``summary_<key>`` (:mod:`canopy.summary`: K_t over the transect
and each patch, the share of the incoming energy flux each source dissipated, ...).
"""
from __future__ import annotations

import math
import time
import warnings

import numpy as np

from . import _kernel, elements
from .effective_length import SceneTables
from .plan import Plan

__all__ = ["run", "march_plan"]

_FORM_CODE = {"dalrymple": 0, "mendez-losada": 1, "jacobsen": 2}


def _masks(plan: Plan):
    x = plan.x
    xm = 0.5 * (x[1:] + x[:-1])
    nc = len(plan.components)
    tol = 1e-9 * max(x[-1] - x[0], 1.0)
    node_on = np.zeros((nc, x.size), np.uint8)
    cell_on = np.zeros((nc, x.size - 1), np.uint8)
    for c, comp in enumerate(plan.components):
        node_on[c] = (x >= comp.x_start - tol) & (x <= comp.x_end + tol)
        cell_on[c] = (xm > comp.x_start) & (xm < comp.x_end)
    return node_on, cell_on


class _State:
    """Kernel arrays for the vegetation components: ``C_D b N`` (with the sheltering factor) and
    the bottom and top of the dissipating layer of each element, per node and frequency."""

    def __init__(self, plan: Plan):
        nx, nf = plan.k.shape
        nc = len(plan.components)
        self.node_on, self.cell_on = _masks(plan)
        self.cdbn = np.zeros((nc, nx, nf))
        self.zb = np.zeros((nc, nx, nf))
        self.ztop = np.zeros((nc, nx, nf))
        self.coeffs = [None] * nc
        for c, comp in enumerate(plan.components):
            if not wave_dependent(plan, comp):
                self.cdbn[c] = comp.cd * comp.width * comp.density * comp.sheltering ** 1.5
                zb, zt = comp.layer(plan.depth, comp.height)
                self.zb[c] = zb[:, None]
                self.ztop[c] = zt[:, None]

    def set_coefficients(self, plan, c, co: elements.Coefficients):
        comp = plan.components[c]
        on = self.node_on[c].astype(bool)
        le = co.le_l if co.per_frequency else co.le_l[:, None]
        cd = co.cd if co.per_frequency else co.cd[:, None]
        nf = self.cdbn.shape[2]
        le = np.broadcast_to(le, (le.shape[0], nf))
        cd = np.broadcast_to(cd, (cd.shape[0], nf))
        # a sheltered element meets sqrt(alpha_F) of the velocity: its dissipation carries
        # alpha_F^(3/2) (quadratic drag); the scene's options add their factor
        self.cdbn[c][on] = cd[on] * comp.width * comp.density * comp.sheltering ** 1.5
        if co.dissipation_factor is not None:
            fac = co.dissipation_factor if co.dissipation_factor.ndim == 2 \
                else co.dissipation_factor[:, None]
            self.cdbn[c][on] *= np.broadcast_to(fac, le.shape)[on]
        depth = np.broadcast_to(plan.depth[:, None], le.shape)
        zb, zt = comp.layer(depth[on], le[on] * comp.height)
        self.zb[c][on] = zb
        self.ztop[c][on] = zt
        # off the patch: any finite value (never used by the kernel)
        self.cdbn[c][~on] = 0.0
        self.zb[c][~on] = 0.0
        self.ztop[c][~on] = 0.0
        self.coeffs[c] = co


def march_plan(plan: Plan, state: _State, nz=None, advance=None, chunk=None):
    """One march over the grid with the coefficients held in ``state`` (``nz`` overrides the
    number of heights of the frequency-resolved depth integral).

    ``advance``: called with the number of nodes done after each stretch of ``chunk`` nodes (a
    progress bar). The march is then run stretch by stretch, each starting from the energy flux
    where the last one ended: the kernel carries nothing else from node to node, so the result
    is the one of a single march to rounding (tests/canopy/test_transect.py,
    test_chunked_march_is_the_single_march)."""
    nx, nf = plan.k.shape
    nc = len(plan.components)
    E0 = (np.array([plan.waves.variance]) if plan.monochromatic else plan.waves.efth)
    F0 = np.ascontiguousarray(E0 * plan.cg[0])
    out = {"E": np.empty((nx, nf)), "Dveg": np.empty((nc, nx, nf)), "Dbrk": np.empty((nx, nf)),
           "Dfric": np.empty((nx, nf)), "Qb": np.empty(nx), "nsub": np.zeros(max(nx - 1, 1), np.int64)}
    brk = plan.breaking
    fr = plan.friction
    form = _FORM_CODE.get(plan.vegetation_form, 1)
    params = (0 if brk is None else brk.code, 1.0 if brk is None else float(brk.alpha),
              0.73 if brk is None else float(brk.gamma), 1.0 if brk is None else float(brk.B),
              0 if fr is None else fr.code, *((0.038, 0.05) if fr is None
                                              else fr.kernel_parameters()),
              float(plan.g), float(plan.theta),
              int(plan.max_substeps))
    sigma = np.ascontiguousarray(2 * np.pi * plan.freq)
    weights = np.ascontiguousarray(plan.weights)
    nz = int(nz or plan.nz)
    chunk = int(chunk or max(2000, nx // 50))
    if advance is None or nx <= chunk + 1:
        _kernel.march(
            np.ascontiguousarray(plan.x), np.ascontiguousarray(plan.depth),
            np.ascontiguousarray(plan.k), np.ascontiguousarray(plan.cg), sigma, weights, F0,
            form, state.cell_on, state.node_on, state.cdbn, state.zb, state.ztop, nz, *params,
            out["E"], out["Dveg"], out["Dbrk"], out["Dfric"], out["Qb"], out["nsub"])
        if advance is not None:
            advance(nx)
        return out
    c = np.ascontiguousarray
    for i0 in range(0, nx - 1, chunk):
        i1 = min(i0 + chunk, nx - 1)
        nodes, cells = slice(i0, i1 + 1), slice(i0, i1)
        if i0:
            F0 = c(out["E"][i0] * plan.cg[i0])
        dveg = np.empty((nc, i1 + 1 - i0, nf))
        _kernel.march(
            c(plan.x[nodes]), c(plan.depth[nodes]), c(plan.k[nodes]), c(plan.cg[nodes]), sigma,
            weights, F0, form, c(state.cell_on[:, cells]), c(state.node_on[:, nodes]),
            c(state.cdbn[:, nodes]), c(state.zb[:, nodes]), c(state.ztop[:, nodes]), nz, *params,
            out["E"][nodes], dveg, out["Dbrk"][nodes], out["Dfric"][nodes], out["Qb"][nodes],
            out["nsub"][cells])
        out["Dveg"][:, nodes] = dveg
        advance(i1 - i0 + (1 if i0 == 0 else 0))
    return out


def _check_finite(out):
    for key, a in out.items():
        if not np.all(np.isfinite(a)):
            bad = np.argwhere(~np.isfinite(a))[0]
            raise RuntimeError(f"the transect integration produced a non-finite {key} at index "
                               f"{tuple(int(b) for b in bad)}; this is a bug -- please report the "
                               "scenario")


def wave_dependent(plan, comp):
    """Whether a component's coefficients follow the local waves: its own (effective length,
    a C_D law), or the scene's options (in-canopy flow, nonlinear kinematics)."""
    return comp.dynamic or (plan.vegetation_options.wave_dependent
                            and elements.follows_options(comp))


def _update_dynamic(plan, state, E, relax, scene_tables):
    """Re-evaluate wave-dependent coefficients; return the largest relative change."""
    change = 0.0
    for c, comp in enumerate(plan.components):
        if not wave_dependent(plan, comp):
            continue
        nodes = np.flatnonzero(state.node_on[c])
        new = elements.evaluate(comp, E, plan, nodes, scene_tables)
        old = state.coeffs[c]
        if old is not None:
            on = nodes
            pairs = [(new.le_l, old.le_l), (new.cd, old.cd)]
            if new.dissipation_factor is not None and old.dissipation_factor is not None:
                pairs.append((new.dissipation_factor, old.dissipation_factor))
            for a_new, a_old in pairs:
                d = np.abs(a_new[on] - a_old[on]) / np.maximum(np.abs(a_old[on]), 1e-12)
                change = max(change, float(np.max(d)) if d.size else 0.0)
            if relax < 1.0:
                new.le_l[on] = relax * new.le_l[on] + (1 - relax) * old.le_l[on]
                new.cd[on] = relax * new.cd[on] + (1 - relax) * old.cd[on]
                if new.dissipation_factor is not None and old.dissipation_factor is not None:
                    new.dissipation_factor[on] = (relax * new.dissipation_factor[on]
                                                  + (1 - relax) * old.dissipation_factor[on])
        else:
            change = math.inf
        state.set_coefficients(plan, c, new)
    return change


#: a run estimated to take longer than this [s] gets a progress bar (shown after the same
#: delay, so a run that is quicker than its estimate shows none)
PROGRESS_AFTER_S = 2.0


def _progress_bar(plan):
    """A tqdm bar over the nodes of each march, for runs estimated to take more than
    :data:`PROGRESS_AFTER_S` (tqdm is not even imported for the others)."""
    from .resources import estimate

    if estimate(plan).seconds < PROGRESS_AFTER_S:
        return None
    from tqdm import tqdm

    return tqdm(total=plan.x.size, unit="node", desc="march", delay=PROGRESS_AFTER_S,
                leave=False, dynamic_ncols=True)


#: a bulk C_D above this is no drag coefficient (the largest constant a scene may give,
#: canopy.plan.validate_component's drag.cd limit)
_CD_RUNAWAY = 50.0


def _runaway_law_text(plan, state):
    """Why the fixed point failed, when a bulk law evaluated at the local waves ran away.

    With ``drag.conditions = "local"`` a law whose C_D rises steeply as the velocity falls
    (``C_D ~ Re^-p`` with ``p > 1``, e.g. Kobayashi et al. 1993, ``p = 2.2``) makes the
    dissipation ``~ C_D U^3`` fall more slowly than the energy flux ``~ H^2``: the decay
    accelerates and the waves vanish within a finite distance, beyond which ``C_D`` grows without
    bound (set by the velocity floor). There is no fixed point with a finite C_D, so the
    iteration cannot settle. Returns the explanation and what to change, or "" when no such
    component is the cause."""
    from . import drag_laws

    for c, comp in enumerate(plan.components):
        if comp.drag != "bulk" or comp.law is None or comp.law_conditions != "local":
            continue
        co = state.coeffs[c]
        nodes = np.flatnonzero(state.node_on[c])
        cd = co.cd[nodes]
        if not np.nanmax(cd) > _CD_RUNAWAY:
            continue
        j = int(np.argmax(cd > _CD_RUNAWAY))
        law = drag_laws.get_law(comp.law)
        fitted = (f"; the law was fitted for {law.valid_range[0]:g} <= {law.variable} <= "
                  f"{law.valid_range[1]:g}" if law.valid_range else "")
        return (f"vegetation component {comp.name!r}: drag law {comp.law!r} evaluated at the local "
                f"waves (drag.conditions = \"local\") gives C_D = {cd[0]:.3g} at the seaward edge "
                f"(x = {plan.x[nodes[0]]:g} m, Re = {co.Re[nodes[0]]:.3g}) but C_D = {cd[j]:.3g} at "
                f"x = {plan.x[nodes[j]]:g} m (Re = {co.Re[nodes[j]]:.3g}) and up to {np.nanmax(cd):.3g}"
                f"{fitted}. A C_D that rises this steeply as the waves decay can remove them within a "
                "finite distance and grow without bound beyond it; then the coefficients have no "
                "fixed point with a finite C_D. Use drag.conditions = \"patch-edge\" (one C_D from "
                "the seaward edge, the convention the laws were fitted with) or a law fitted to "
                "these conditions")
    return ""


def run(plan: Plan, progress=True, tables=None, *, as_fields=False):
    """Integrate the wave-energy balance of ``plan`` along the transect.

    Parameters
    ----------
    plan : canopy.plan.Plan
        A validated plan (:func:`canopy.plan.make_plan` or :func:`canopy.scenario.load_scenario`).
    progress : bool
        A progress bar while a scene table is solved (its solves are cached, so only a cold run
        shows one), and one over the nodes of each march for a run estimated to take more than
        a few seconds (:data:`PROGRESS_AFTER_S`).
    tables : callable, optional
        ``tables(props)`` -> the scene table of an effective-length element
        (:class:`blade.tables.BladeProperties`), or None for a new
        :class:`blade.tables.SceneTable` (:class:`canopy.effective_length.SceneTables`; the
        sweeps and ensembles use it).
    as_fields : bool
        Return the output as :class:`canopy.fields.RunFields` (the same variables as plain
        arrays, written to netCDF without xarray: the command line's start-up) instead of the
        Dataset.

    Returns
    -------
    xarray.Dataset
        Dims ``x`` [m] (and ``freq`` [Hz] for spectra); variables and attributes as listed in the
        module docstring, each with ``units`` and ``long_name``.

    Raises
    ------
    RuntimeError
        If the wave-dependent coefficients do not converge, or a non-finite value appears (a bug).
    """
    t0 = time.perf_counter()
    bar = _progress_bar(plan) if progress else None
    advance = None if bar is None else bar.update
    state = _State(plan)
    dynamic = [c for c, comp in enumerate(plan.components) if wave_dependent(plan, comp)]
    iterations = 0
    residual = 0.0
    scene_tables = SceneTables(plan, progress=progress, provider=tables)
    if dynamic:
        E_shoal = ((np.array([plan.waves.variance]) if plan.monochromatic else plan.waves.efth)
                   * plan.cg[0])[None, :] / plan.cg
        _update_dynamic(plan, state, E_shoal, 1.0, scene_tables)
        relax = 1.0
        last = math.inf
        # the frequency-resolved form is the costly one: take the first iterations with a coarse
        # depth integral (9 heights, ~1 % error) and switch to plan.nz once the coefficients have
        # settled to 1e-3; the converged result does not depend on the coarse phase
        coarse = plan.vegetation_form == "jacobsen" and plan.nz > 9
        for iterations in range(1, plan.max_iterations + 1):
            if bar is not None:
                bar.reset()
                bar.set_description(f"march {iterations}")
            out = march_plan(plan, state, nz=9 if coarse else None, advance=advance)
            _check_finite(out)
            residual = _update_dynamic(plan, state, out["E"], relax, scene_tables)
            if coarse:
                if residual < 1e-3:
                    coarse = False
                    last = math.inf
                continue
            if residual < plan.tolerance:
                break
            if residual > 0.9 * last and relax > 0.2:
                relax *= 0.5  # oscillating or stalling: under-relax
            last = residual
        else:
            if residual > 1e-3:
                raise RuntimeError(
                    f"the wave-dependent vegetation coefficients did not converge in "
                    f"{plan.max_iterations} iterations (largest relative change {residual:.2e}); "
                    + (_runaway_law_text(plan, state) or
                       "raise numerics.max_iterations or check the component properties"))
            warnings.warn(f"vegetation coefficients converged only to {residual:.2e} "
                          f"(tolerance {plan.tolerance:g}) in {plan.max_iterations} iterations",
                          RuntimeWarning, stacklevel=2)
        # final march with the converged coefficients
        if bar is not None:
            bar.reset()
            bar.set_description("final march")
        out = march_plan(plan, state, advance=advance)
        for c in dynamic:
            elements.warn_extrapolated(plan.components[c], state.coeffs[c])
    else:
        out = march_plan(plan, state, advance=advance)
    if bar is not None:
        bar.close()
    _check_finite(out)
    from .output import to_fields

    fields = to_fields(plan, state, out, iterations=iterations, residual=residual,
                       elapsed=time.perf_counter() - t0, tables=scene_tables.attrs())
    return fields if as_fields else fields.to_xarray()
