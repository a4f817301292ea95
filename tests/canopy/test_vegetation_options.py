"""The vegetation modelling options (canopy.vegetation_options): each model against its closed
forms and limits, and each option's effect on a run against what it must do."""
import math

import numpy as np
import pytest

from blade.wavetheory import orbital_velocity_amplitude, wavenumber
from canopy.dissipation.in_canopy import canopy_length_scales, velocity_ratio_lowe2005
from canopy.dissipation.nonlinear import (cubic_velocity_gain, stokes2_dissipation_factor,
                                          stokes2_velocity_ratio, ursell_number)
from canopy.elements import reference_heights
from canopy.errors import ScenarioError
from canopy.plan import Bathymetry, VegetationComponent, make_plan
from canopy.scenario import parse_scenario
from canopy.transect import run
from canopy.vegetation_options import OPTION_CHOICES, VegetationOptions
from canopy.waves import Monochromatic

H0, T, DEPTH = 0.3, 4.0, 3.0


# ---------------------------------------------------------------------------------------------
# Lowe et al. (2005)
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("lp,cm", [(0.2, 1.0), (0.2, 2.0), (0.05, 1.0)])
def test_lowe_inertia_dominated_limit(lp, cm):
    """A -> 0: the drag and shear terms vanish and (1 + C_M lp/(1-lp)) dU_w/dt = dU_inf/dt,
    alpha_w = (1 - lp) / (1 + (C_M - 1) lp) (Lowe et al. 2005)."""
    a = velocity_ratio_lowe2005(1e-7, 0.2, 0.5, lp, 1.0, CM=cm)
    assert a == pytest.approx((1 - lp) / (1 + (cm - 1) * lp), rel=2e-4)


def test_lowe_drag_dominated_limit_is_the_current_ratio():
    """A -> inf: |U_w| U_w / L_d = |U_inf| U_inf / L_s, alpha_w = sqrt(L_d / L_s)."""
    Ls, Ld = canopy_length_scales(0.2, 2.0, 0.05, 1.0, 0.01)
    a = velocity_ratio_lowe2005(1e4, 0.2, 2.0, 0.05, 1.0)
    assert a == pytest.approx(math.sqrt(Ld / Ls), rel=2e-3)


def test_lowe_ratio_falls_with_the_excursion_and_converges_in_the_step():
    A = np.geomspace(1e-3, 10.0, 9)
    a = velocity_ratio_lowe2005(A, 0.2, 2.0, 0.05, 1.0)
    assert np.all(np.diff(a) < 0)
    fine = velocity_ratio_lowe2005(A, 0.2, 2.0, 0.05, 1.0, steps_per_period=2048, periods=16)
    np.testing.assert_allclose(a, fine, rtol=2e-4)


def test_lowe_ratio_is_capped_for_a_canopy_too_sparse_to_slow_the_flow():
    # sqrt(L_d / L_s) > 1: the model would accelerate the flow
    assert velocity_ratio_lowe2005(1e3, 0.2, 1e-4, 1e-6, 1.0) == 1.0


# ---------------------------------------------------------------------------------------------
# Stokes second order
# ---------------------------------------------------------------------------------------------
def test_cubic_gain_is_one_plus_21_tenths_r_squared_for_small_r():
    """|c + e|^3 = |c|^3 + 3|c| c e + 3|c| e^2 + ..., e = r cos 2t: the first-order term averages
    to zero and <|cos t| cos^2 2t> = 7 / (15 pi) (from int |cos|^n), so
    G = 1 + 3 r^2 (7 / 15 pi) / (4 / 3 pi) = 1 + 2.1 r^2."""
    r = np.array([1e-3, 1e-2, 3e-2])
    np.testing.assert_allclose((cubic_velocity_gain(r) - 1) / r**2, 2.1, rtol=2e-3)
    assert cubic_velocity_gain(0.0) == pytest.approx(1.0, abs=1e-12)


def test_stokes2_ratio_against_the_second_order_velocity():
    """r = u_2 / u_1 with u_1 = (H/2) s cosh kz / sinh kh and u_2 = (3/16) s k H^2 cosh 2kz /
    sinh^4 kh (Dean & Dalrymple 1991), written out here."""
    H, Tw, h, z = 0.1, 1.75, 0.533, 0.2
    s = 2 * math.pi / Tw
    k = float(wavenumber(s, h))
    u1 = H / 2 * s * math.cosh(k * z) / math.sinh(k * h)
    u2 = 3 / 16 * s * k * H**2 * math.cosh(2 * k * z) / math.sinh(k * h) ** 4
    assert stokes2_velocity_ratio(H, Tw, h, z) == pytest.approx(u2 / u1, rel=1e-12)
    L = 2 * math.pi / k
    assert ursell_number(H, Tw, h) == pytest.approx(H * L**2 / h**3, rel=1e-12)


def test_stokes2_factor_of_a_thin_layer_is_the_local_gain_and_deep_water_is_linear():
    H, Tw, h, z = 0.1, 1.75, 0.533, 0.3
    r = stokes2_velocity_ratio(H, Tw, h, z)
    assert stokes2_dissipation_factor(H, Tw, h, z - 1e-6, z + 1e-6) == pytest.approx(
        float(cubic_velocity_gain(r)), rel=1e-9)
    assert stokes2_dissipation_factor(1.0, 8.0, 2000.0, 0.0, 10.0) == pytest.approx(1.0,
                                                                                  abs=1e-12)
    assert stokes2_dissipation_factor(H, Tw, h, 0.2, 0.2) == 1.0


# ---------------------------------------------------------------------------------------------
# the options in a run
# ---------------------------------------------------------------------------------------------
def rigid(**kw):
    args = dict(name="stems", x=(10.0, 60.0), density=200.0, height=1.0, width=0.01, cd=1.0,
                cross_section="cylinder", material_density=900.0)
    args.update(kw)
    return VegetationComponent(**args)


def scene(options=None, comps=None):
    return make_plan(Bathymetry([0, 80], [DEPTH, DEPTH]), Monochromatic(H0, T),
                     comps or [rigid()], dx=0.5, vegetation_options=options)


def _edge(ds, name):
    i = int(np.argmax(ds[f"present_{name}"].values))
    return i, float(ds[f"dissipation_vegetation_{name}"][i])


def test_defaults_change_nothing():
    a = run(scene(), progress=False)
    b = run(scene(VegetationOptions(**{k: v[0] for k, v in OPTION_CHOICES.items()})),
            progress=False)
    np.testing.assert_array_equal(a.height.values, b.height.values)


def test_in_canopy_flow_scales_a_rigid_canopy_by_alpha_cubed_at_its_edge():
    """At the seaward edge the waves are the same with and without the option: the dissipation
    there is alpha_w^3 of the default, alpha_w from the free-stream velocity at the canopy top
    and the component's numbers (the closed form's inputs written out here)."""
    base = run(scene(), progress=False)
    low = run(scene(VegetationOptions(in_canopy_flow="lowe2005")), progress=False)
    i, d0 = _edge(base, "stems")
    _, d1 = _edge(low, "stems")
    H = float(base.height[i])
    U = float(orbital_velocity_amplitude(H, T, DEPTH, 1.0))
    alpha = velocity_ratio_lowe2005(U * T / (2 * math.pi), 1.0, 200 * 0.01 * 1.0,
                                    200 * math.pi * 0.01**2 / 4, 1.0, CM=1.0, CF=0.01)
    assert float(low.velocity_ratio_stems[i]) == pytest.approx(float(alpha), rel=1e-9)
    assert d1 / d0 == pytest.approx(float(alpha) ** 3, rel=1e-6)
    # the option keeps a rigid element's layer (all of a 0.5 m stem in 3 m of water): only
    # alpha^3 changes at the edge
    short0 = run(scene(None, [rigid(height=0.5)]), progress=False)
    short = run(scene(VegetationOptions(in_canopy_flow="lowe2005"), [rigid(height=0.5)]),
                progress=False)
    i, d0 = _edge(short0, "stems")
    _, d1 = _edge(short, "stems")
    assert d1 / d0 == pytest.approx(float(short.velocity_ratio_stems[i]) ** 3, rel=1e-6)
    assert float(low.height[-1]) > float(base.height[-1])


def test_stokes2_scales_the_edge_dissipation_by_the_layer_factor():
    base = run(scene(), progress=False)
    nl = run(scene(VegetationOptions(kinematics="stokes2")), progress=False)
    i, d0 = _edge(base, "stems")
    _, d1 = _edge(nl, "stems")
    F = stokes2_dissipation_factor(float(base.height[i]), T, DEPTH, 0.0, 1.0)
    assert d1 / d0 == pytest.approx(float(F), rel=1e-6)
    assert F > 1.0


@pytest.mark.filterwarnings("ignore::canopy.errors.CanopyInputWarning")
def test_options_leave_a_published_law_as_published():
    comps = [rigid(cd=None, drag="bulk", law="mendez-losada2004")]
    a = run(scene(comps=comps), progress=False)
    b = run(scene(VegetationOptions(in_canopy_flow="lowe2005", kinematics="stokes2"), comps),
            progress=False)
    np.testing.assert_array_equal(a.height.values, b.height.values)


def test_reference_heights():
    comp = VegetationComponent(name="b", x=(0, 1), density=100, height=0.5, width=0.01,
                               thickness=3e-4, youngs_modulus=1e9, material_density=900,
                               drag="effective-length", base=0.1)
    depth = np.array([2.0, 0.4])
    z, w = reference_heights(comp, depth, "fixed-end")
    np.testing.assert_array_equal(z[:, 0], [0.1, 0.1])
    z, w = reference_heights(comp, depth, "free-end")
    np.testing.assert_array_equal(z[:, 0], [0.6, 0.4])      # cut at the surface
    z, w = reference_heights(comp, depth, "element-mean")
    assert w.sum() == pytest.approx(1.0)
    # the weights integrate a linear profile exactly: the mean height is the layer's middle
    np.testing.assert_allclose(z @ w, [0.35, 0.25])
    # the Gauss-Legendre points of the upright element [0.1, 0.6] (cut at 0.4 m of water)
    nodes, _ = np.polynomial.legendre.leggauss(w.size)
    np.testing.assert_allclose(z, [0.35 + 0.25 * nodes, 0.25 + 0.15 * nodes], rtol=1e-14)
    # a hanging element's free end is its lower end: 1.5 m below a line 1 m under the surface
    down = VegetationComponent(name="k", x=(0, 1), density=10, height=1.5, width=0.02,
                               thickness=1e-3, youngs_modulus=1e7, material_density=1100,
                               drag="effective-length", suspended_depth=1.0, orientation="down")
    z, w = reference_heights(down, np.array([4.0]), "free-end")
    np.testing.assert_allclose(z[:, 0], [1.5])
    np.testing.assert_array_equal(w, [1.0])


def test_element_mean_velocity_is_the_rms_over_the_blade():
    comp = VegetationComponent(name="b", x=(10, 60), density=100, height=1.5, width=0.01,
                               thickness=3e-4, youngs_modulus=1e9, material_density=900,
                               drag="effective-length")
    plan = scene(VegetationOptions(blade_velocity="element-mean"), [comp])
    ds = run(plan, progress=False)
    i = int(np.argmax(ds.present_b.values))
    H = float(ds.height[i])
    from scipy.integrate import quad
    rms = math.sqrt(quad(lambda z: float(orbital_velocity_amplitude(H, T, DEPTH, z)) ** 2,
                         0, 1.5)[0] / 1.5)
    assert float(ds.velocity_b[i]) == pytest.approx(rms, rel=1e-6)


def test_free_end_velocity_is_the_orbital_velocity_at_the_upright_top(incident):
    from canopy.elements import velocities

    comp = VegetationComponent(name="b", x=(10, 60), density=100, height=0.8, width=0.01,
                               thickness=3e-4, youngs_modulus=1e9, material_density=900,
                               drag="effective-length", base=0.3)
    plan = scene(VegetationOptions(blade_velocity="free-end"), [comp])
    E, nodes = incident(plan)
    U, period, per_frequency = velocities(plan.components[0], E, plan, nodes)
    H = math.sqrt(8.0 * plan.waves.variance)
    assert not per_frequency and np.all(period == T)
    np.testing.assert_allclose(U, float(orbital_velocity_amplitude(H, T, DEPTH, 1.1)), rtol=1e-12)


def test_per_frequency_element_mean_velocity_is_sqrt2_times_the_rms_over_element_and_spectrum(
        incident):
    """``U = sqrt(2) sigma_u``, ``sigma_u^2`` the variance of the orbital velocity averaged over
    the upright element (0.2-1.2 m) and summed over the spectrum: written out with quad."""
    from scipy.integrate import quad

    from blade.wavetheory import velocity_profile_squared
    from canopy.elements import velocities
    from canopy.waves import frequency_grid, jonswap_spectrum

    comp = VegetationComponent(name="b", x=(10, 60), density=100, height=1.0, width=0.01,
                               thickness=3e-4, youngs_modulus=1e9, material_density=900,
                               drag="effective-length", base=0.2, mode="per-frequency")
    waves = jonswap_spectrum(frequency_grid(0.1, 1.0, 12), 0.5, 5.0)
    plan = make_plan(Bathymetry([0, 80], [DEPTH, DEPTH]), waves, [comp], dx=0.5,
                     vegetation_options=VegetationOptions(blade_velocity="element-mean"))
    E, nodes = incident(plan)
    U, period, per_frequency = velocities(plan.components[0], E, plan, nodes[:1])
    sigma = 2 * np.pi * plan.freq
    k = np.asarray(wavenumber(sigma, DEPTH))

    def variance(z):
        return float(np.sum(plan.weights * E[0] * sigma ** 2
                            * velocity_profile_squared(k, DEPTH, z)))

    ref = math.sqrt(2.0 * quad(variance, 0.2, 1.2)[0] / 1.0)
    assert per_frequency and U[0] == pytest.approx(ref, rel=1e-6)


@pytest.mark.parametrize("section", ["flat", "cylinder"])
def test_in_canopy_ratio_of_a_flexible_element_takes_its_sections_law(section, incident):
    """alpha_w (Lowe et al. 2005) of an element without a constant C_D: the free-stream KC at
    its top, Graham's C_D for a blade or the cylinder law (with Re) for a stem, and the solid
    area b d or pi b^2 / 4; the inputs written out here."""
    from blade import coefficients as C
    from canopy.elements import in_canopy_ratio

    d = 3e-4 if section == "flat" else None
    comp = VegetationComponent(name="b", x=(10, 60), density=400, height=0.6, width=0.008,
                               thickness=d, youngs_modulus=1e9, material_density=900,
                               drag="effective-length", cross_section=section)
    plan = scene(VegetationOptions(in_canopy_flow="lowe2005"), [comp])
    E, nodes = incident(plan)
    alpha = in_canopy_ratio(plan.components[0], E, plan, nodes[:1])
    H = math.sqrt(8.0 * plan.waves.variance)
    U = float(orbital_velocity_amplitude(H, T, DEPTH, 0.6))
    KC = U * T / 0.008
    if section == "flat":
        cd, area = C.drag_coefficient_graham(KC), 0.008 * 3e-4
    else:
        cd, area = C.drag_coefficient_cylinder(KC, U * 0.008 / plan.nu), math.pi * 0.008 ** 2 / 4
    ref = velocity_ratio_lowe2005(U * T / (2 * math.pi), 0.6, 400 * 0.008 * 0.6, 400 * area,
                                  float(cd), CM=1.0, CF=0.01)
    assert float(alpha[0]) == pytest.approx(float(ref), rel=1e-12)
    assert 0.0 < float(ref) < 1.0


def test_steady_drag_coefficients_of_a_flat_blade_are_the_plate_value():
    comp = VegetationComponent(name="b", x=(10, 60), density=100, height=0.5, width=0.01,
                               thickness=3e-4, youngs_modulus=1e9, material_density=900,
                               drag="effective-length")
    ds = run(scene(VegetationOptions(drag_coefficients="steady"), [comp]), progress=False)
    cd = ds.cd_b.values[np.isfinite(ds.cd_b.values)]
    np.testing.assert_array_equal(cd, 1.95)      # Graham's steady floor, Luhar & Nepf 2016 §2.2


def test_the_shipped_table_refuses_an_added_mass_it_was_not_built_with():
    comp = VegetationComponent(name="b", x=(10, 60), density=100, height=0.5, width=0.01,
                               thickness=0.03 * 0.01, youngs_modulus=1e9,
                               material_density=0.9 * 1025, drag="effective-length",
                               table="shipped")
    with pytest.raises(ScenarioError) as err:
        scene(VegetationOptions(added_mass="projected"), [comp])
    assert "added_mass" in str(err.value)


@pytest.mark.parametrize("key", list(OPTION_CHOICES))
def test_every_option_key_is_a_scenario_key_with_its_choices(key):
    doc = {"waves": {"type": "monochromatic", "height": 0.2, "period": 4.0},
           "transect": {"x": [0, 50], "depth": [3, 3]},
           "physics": {key: OPTION_CHOICES[key][-1]}}
    plan = parse_scenario(doc)
    assert getattr(plan.vegetation_options, key) == OPTION_CHOICES[key][-1]
    doc["physics"][key] = "nonsense"
    with pytest.raises(ScenarioError) as err:
        parse_scenario(doc)
    assert f"physics.{key}" in str(err.value)
