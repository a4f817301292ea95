"""Assemble the output of a transect run (:class:`canopy.fields.RunFields`, or its
:class:`xarray.Dataset`) and write it atomically."""
from __future__ import annotations

import numpy as np

from .fields import RunFields
from .waves import mean_period_tm01, mean_period_tm02, peak_period

SOURCE = "canopy-waves"


def _var(dims, data, units, long_name, **attrs):
    a = {"units": units, "long_name": long_name}
    a.update({k: v for k, v in attrs.items() if v is not None})
    return (dims, np.asarray(data), a)


def to_fields(plan, state, out, iterations=0, residual=0.0, elapsed=None, tables=None):
    """The output (:class:`canopy.fields.RunFields`) with dims ``x`` (and ``freq`` for
    spectra), its summary as ``summary_*`` attributes (:func:`canopy.summary.attach_summary`);
    see :mod:`canopy.transect`. ``tables``: the attributes of the scene tables that served the
    run (:meth:`canopy.effective_length.SceneTables.attrs`)."""
    rhog = plan.rho * plan.g
    E = out["E"]
    wf = plan.weights
    mono = plan.monochromatic
    m0 = E @ wf
    data = {}
    coords = {"x": ("x", plan.x, {"units": "m", "long_name": "cross-shore distance",
                                  "axis": "X",
                                  "comment": "increasing shoreward, the direction of wave "
                                             "propagation"})}
    if not mono:
        coords["freq"] = ("freq", plan.freq, {"units": "Hz", "long_name": "wave frequency",
                                              "standard_name": "wave_frequency"})
    data["depth"] = _var(("x",), plan.depth, "m", "still-water depth",
                         standard_name="sea_floor_depth_below_sea_surface")
    if mono:
        data["height"] = _var(("x",), np.sqrt(8.0 * m0), "m", "wave height")
    else:
        data["efth"] = _var(("x", "freq"), E, "m2 Hz-1", "variance density spectrum E(f)",
                            standard_name="sea_surface_wave_variance_spectral_density")
        data["hs"] = _var(("x",), 4.0 * np.sqrt(m0), "m", "significant wave height Hm0 = 4 sqrt(m0)",
                          standard_name="sea_surface_wave_significant_height")
        data["hrms"] = _var(("x",), np.sqrt(8.0 * m0), "m", "root-mean-square wave height sqrt(8 m0)")
        pos = m0 > 0
        tm01 = np.full(m0.shape, np.nan)
        tm02 = np.full(m0.shape, np.nan)
        tp = np.full(m0.shape, np.nan)
        tm01[pos] = mean_period_tm01(E[pos], plan.freq)
        tm02[pos] = mean_period_tm02(E[pos], plan.freq)
        tp[pos] = peak_period(E[pos], plan.freq)
        note = None if np.all(pos) else "NaN where all wave energy has been dissipated (m0 = 0)"
        data["tm01"] = _var(("x",), tm01, "s", "mean period m0/m1", comment=note,
                            standard_name="sea_surface_wave_mean_period_from_variance_spectral_"
                                          "density_first_frequency_moment")
        data["tm02"] = _var(("x",), tm02, "s", "mean zero-crossing period sqrt(m0/m2)", comment=note,
                            standard_name="sea_surface_wave_mean_period_from_variance_spectral_"
                                          "density_second_frequency_moment")
        data["tp"] = _var(("x",), tp, "s", "peak period (parabolic peak in ln f)", comment=note,
                          standard_name="sea_surface_wave_period_at_variance_spectral_density_"
                                        "maximum")
    flux = rhog * ((E * plan.cg) @ wf)
    data["energy_flux"] = _var(("x",), flux, "W m-1", "wave energy flux rho g sum E c_g df",
                               standard_name="sea_surface_wave_energy_flux")

    def spectral_and_total(name, D, long):
        # D per rho g: (nx, nf) [m2 Hz-1 s-1] or variance rate [m2 s-1] for regular waves
        data[f"dissipation_{name}"] = _var(("x",), rhog * (D @ wf), "W m-2",
                                           f"wave energy dissipation by {long}")
        if not mono:
            data[f"dissipation_{name}_spectrum"] = _var(("x", "freq"), rhog * D, "W m-2 Hz-1",
                                                        f"spectral wave energy dissipation by {long}")

    total = np.zeros(plan.x.size)
    if plan.terms["vegetation"][0]:
        Dveg = out["Dveg"].sum(axis=0)
        spectral_and_total("vegetation", Dveg, "vegetation")
        total += rhog * (Dveg @ wf)
    if plan.terms["breaking"][0]:
        spectral_and_total("breaking", out["Dbrk"], "depth-induced breaking")
        total += rhog * (out["Dbrk"] @ wf)
        if plan.breaking.model == "battjes-janssen":
            data["qb"] = _var(("x",), out["Qb"], "1", "fraction of breaking waves Q_b")
    if plan.terms["friction"][0]:
        spectral_and_total("friction", out["Dfric"], "bottom friction")
        total += rhog * (out["Dfric"] @ wf)
    data["dissipation_total"] = _var(("x",), total, "W m-2", "total wave energy dissipation")

    absent = "NaN where the component is absent (outside its patch)"
    for c, comp in enumerate(plan.components):
        n = comp.name
        on = state.node_on[c].astype(bool)
        data[f"present_{n}"] = _var(("x",), on.astype(np.int8), "1",
                                    f"vegetation component {n} present (1) or not (0)",
                                    patch_start_m=comp.x_start, patch_end_m=comp.x_end,
                                    element_height_m=comp.height, base_m=comp.base,
                                    suspended_depth_m=-1.0 if comp.suspended_depth is None
                                    else comp.suspended_depth, orientation=comp.orientation,
                                    sheltering=comp.sheltering,
                                    width_m=comp.width, density_m2=comp.density,
                                    cross_section=comp.cross_section, drag_method=comp.drag,
                                    description=comp.describe())
        data[f"dissipation_vegetation_{n}"] = _var(("x",), rhog * (out["Dveg"][c] @ wf), "W m-2",
                                                   f"wave energy dissipation by component {n}")
        co = state.coeffs[c]
        _option_variables(data, n, co, absent)
        if co is None or (comp.drag == "bulk" and comp.law is None):  # constant coefficient
            le = np.full(plan.x.size, np.nan)
            le[on] = np.diff(comp.layer(plan.depth[on], comp.height), axis=0)[0] / comp.height
            cd = np.where(on, comp.cd, np.nan)
            data[f"le_l_{n}"] = _var(("x",), le, "1",
                                     f"submerged fraction of the element height of {n} "
                                     "(rigid: l_e = min(l, h - base))", comment=absent)
            data[f"cd_{n}"] = _var(("x",), cd, "1", f"drag coefficient of {n} (constant)",
                                   comment=absent)
            continue
        dims = ("x", "freq") if co.per_frequency else ("x",)
        how = "per frequency" if co.per_frequency else "representative wave"
        if comp.drag == "effective-length":
            data[f"le_l_{n}"] = _var(dims, co.le_l, "1",
                                     f"effective length over blade length l_e/l of {n} ({how})",
                                     comment=absent + "; the element top is cut at the surface")
            data[f"cd_{n}"] = _var(dims, co.cd, "1", f"drag coefficient of {n}", comment=absent)
            data[f"Ca_{n}"] = _var(dims, co.Ca, "1", f"Cauchy number of {n}", comment=absent)
            data[f"KC_{n}"] = _var(dims, co.KC, "1", f"Keulegan-Carpenter number of {n}",
                                   comment=absent)
            data[f"L_{n}"] = _var(dims, co.L, "1", f"blade length over wave excursion of {n}",
                                  comment=absent)
            data[f"le_extrapolated_{n}"] = _var(
                dims, np.where(np.isnan(co.extrapolated), -1, co.extrapolated).astype(np.int8), "1",
                f"l_e/l of {n} from outside the blade table (1), inside (0), absent (-1)")
            data[f"velocity_{n}"] = _var(("x",), co.velocity, "m s-1",
                                         f"orbital velocity scale at the fixed end of {n}"
                                         + (" (sheltered)" if comp.sheltering != 1 else ""),
                                         comment=absent)
        else:
            data[f"le_l_{n}"] = _var(("x",), co.le_l, "1",
                                     f"submerged fraction of the element height of {n}",
                                     comment=absent)
            data[f"cd_{n}"] = _var(("x",), co.cd, "1", f"drag coefficient of {n} (law {comp.law})",
                                   comment=absent)
            data[f"KC_{n}"] = _var(("x",), co.KC, "1", f"Keulegan-Carpenter number of {n}",
                                   comment=absent)
            data[f"Re_{n}"] = _var(("x",), co.Re, "1", f"Reynolds number of {n}", comment=absent)
            data[f"cd_out_of_range_{n}"] = _var(
                ("x",), np.where(np.isnan(co.extrapolated), -1, co.extrapolated).astype(np.int8),
                "1", f"C_D law of {n} evaluated outside its fitted range (1), inside (0), absent (-1)")
            data[f"velocity_{n}"] = _var(("x",), co.velocity, "m s-1",
                                         f"orbital velocity amplitude at the top of {n}",
                                         comment=absent)

    active = [t for t, (on, _) in plan.terms.items() if on]
    inactive = [t for t, (on, _) in plan.terms.items() if not on]
    attrs = {
        "title": plan.meta.get("title", "canopy transect run"),
        "source": SOURCE,
        "Conventions": "CF-1.8",
        "wave_type": "monochromatic" if mono else "spectral",
        "waves": plan._wave_text(),
        "active_terms": " ".join(active) if active else "none",
        "inactive_terms": " ".join(inactive) if inactive else "none",
        "vegetation_form": plan.vegetation_form or "none",
        "water_density_kg_m3": float(plan.rho),
        "gravity_m_s2": float(plan.g),
        "max_dx_m": float(plan.dx),
        "max_substeps": int(out["nsub"].max()) if out["nsub"].size else 1,
        "coefficient_iterations": int(iterations),
        "coefficient_residual": float(residual),
        "vegetation_components": "; ".join(c.describe() for c in plan.components) or "none",
        "vegetation_options": plan.vegetation_options.describe(),
    }
    if mono:
        attrs["wave_period_s"] = float(plan.waves.period)
    for t, (on, note) in plan.terms.items():
        attrs[f"term_{t}"] = ("active: " if on else "inactive: ") + note
    for c, comp in enumerate(plan.components):
        co = state.coeffs[c]
        if co is not None and co.B is not None:
            attrs[f"B_{comp.name}"] = float(co.B)
        if comp.drag == "effective-length" and comp.table != "scene":
            attrs[f"table_{comp.name}"] = ("the shipped 4-D table" if comp.table == "shipped"
                                           else f"the table {comp.table}")
    attrs.update(tables or {})
    if "scenario" in plan.meta:
        attrs["scenario"] = str(plan.meta["scenario"])
    if elapsed is not None:
        attrs["run_time_s"] = float(elapsed)
    from .summary import attach_summary

    return attach_summary(RunFields(coords, data, attrs))


class FigureError(RuntimeError):
    """The figure could not be written; the netCDF was (``netcdf`` holds its path)."""

    def __init__(self, message, netcdf):
        super().__init__(message)
        self.netcdf = netcdf


def _option_variables(data, n, co, absent):
    """The variables of the scene's wave-dependent options (canopy.vegetation_options)."""
    if co is None:
        return
    if co.velocity_ratio is not None:
        data[f"velocity_ratio_{n}"] = _var(("x",), co.velocity_ratio, "1",
                                           f"in-canopy over free-stream orbital velocity of {n} "
                                           "(Lowe et al. 2005)", comment=absent)
    if co.nonlinear is not None:
        dims = ("x", "freq") if co.nonlinear.ndim == 2 else ("x",)
        data[f"nonlinear_factor_{n}"] = _var(dims, co.nonlinear, "1",
                                             f"Stokes second-order over linear drag dissipation "
                                             f"of {n}", comment=absent)


def write_dataset_and_figure(ds, path, plot_path=None, make_figure=None, dpi=120):
    """Write ``ds`` (a Dataset or :class:`canopy.fields.RunFields`) to netCDF and then, if
    ``plot_path`` is given, ``make_figure(ds)`` to it,
    each atomically (:mod:`blade.io`: a temporary file renamed over the target when complete,
    so an error never leaves a partial file). A failed figure never costs the netCDF: the
    netCDF is written first and a failure of the figure raises :class:`FigureError` after it.
    """
    from blade.io import save_figure, write_netcdf

    if isinstance(ds, RunFields):
        ds.to_netcdf(path)
    else:
        write_netcdf(ds, path)
    if plot_path is not None:
        try:
            save_figure(make_figure(ds), plot_path, dpi=dpi)
        except Exception as exc:  # noqa: BLE001 -- any failure of matplotlib: keep the netCDF
            raise FigureError(f"the figure {plot_path} could not be written ({exc}); the "
                              f"netCDF {path} was written", path) from exc
