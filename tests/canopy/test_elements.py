"""Effective-length and drag-law plumbing (canopy.elements): blade is faked here, so these tests
check what canopy sends to blade and what it does with the answer, not the tables themselves."""
import math
import warnings

import numpy as np
import pytest

import blade
from canopy import elements
from canopy.plan import Bathymetry, VegetationComponent, make_plan
from canopy.transect import run
from canopy.waves import Monochromatic, frequency_grid, jonswap_spectrum
from blade.wavetheory import orbital_velocity_amplitude


def blades(**kw):
    """A flexible component served by the 4-D table (which the fakes below stand in for)."""
    args = dict(name="blades", x=(0.0, 20.0), density=2000, height=0.3, width=0.005,
                thickness=3e-4, youngs_modulus=1.0e9, material_density=700,
                cross_section="flat", drag="effective-length", table="shipped",
                extrapolate=True)
    args.update(kw)
    return VegetationComponent(**args)


class FakeTable:
    """Stands in for blade.effective_length; records the calls."""

    def __init__(self, fn=lambda Ca, B, L, KC: np.full(np.shape(Ca), 0.5)):
        self.fn = fn
        self.calls = []

    def __call__(self, Ca, B, L, KC, kind="dissipation", table=None, method="table",
                 return_extrapolated=False):
        Ca, B, L, KC = np.broadcast_arrays(*(np.asarray(a, float) for a in (Ca, B, L, KC)))
        self.calls.append(dict(Ca=Ca.copy(), B=B.copy(), L=L.copy(), KC=KC.copy(), kind=kind,
                               table=table))
        v = np.asarray(self.fn(Ca, B, L, KC), float)
        mask = Ca > 1e3
        return (v, mask) if return_extrapolated else v


@pytest.fixture
def fake(monkeypatch):
    f = FakeTable()
    monkeypatch.setattr(blade, "effective_length", f, raising=False)
    return f


BATHY = Bathymetry([0, 20], [0.6, 0.6])
SPEC = jonswap_spectrum(frequency_grid(0.25, 2.5, 32), 0.12, 2.0)


def test_vectorised_groups_equal_blade_dimensionless_groups():
    comp = blades()
    for U, T in ((0.05, 2.0), (0.3, 4.0)):
        g = elements.blade_groups(comp, np.array([U]), np.array([T]), rho=1025.0)
        ref = blade.dimensionless_groups(comp.height, comp.width, comp.thickness,
                                         comp.youngs_modulus, comp.material_density, T, U,
                                         rho=1025.0)
        for key in ("Ca", "B", "KC", "L", "S", "rho_ratio"):
            assert float(np.ravel(g[key])[0]) == pytest.approx(getattr(ref, key), rel=1e-12), key
    # cylinder: I = pi D^4 / 64 and b d = pi D^2 / 4 in B
    cyl = blades(cross_section="cylinder", thickness=None, width=0.004)
    g = elements.blade_groups(cyl, np.array([0.1]), np.array([2.0]))
    EI = cyl.youngs_modulus * math.pi * 0.004**4 / 64
    assert float(g["Ca"][0]) == pytest.approx(1025 * 0.004 * 0.01 * 0.3**3 / EI, rel=1e-12)
    assert g["B"] == pytest.approx((1025 - 700) * 9.81 * math.pi * 0.004**2 / 4 * 0.3**3 / EI)


def test_constant_fake_equals_rigid_element_of_half_length(fake):
    # l_e/l = 0.5 with C_D fixed: identical to rigid stems of height l/2 with the same C_D
    flex = run(make_plan(BATHY, SPEC, [blades(cd=1.3)], dx=0.2))
    rigid = run(make_plan(BATHY, SPEC, [VegetationComponent("stems", (0, 20), 2000, 0.15, 0.005,
                                                            cd=1.3)], dx=0.2))
    np.testing.assert_allclose(flex.hs.values, rigid.hs.values, rtol=1e-12)
    np.testing.assert_allclose(flex.le_l_blades.values, 0.5)
    assert all(c["kind"] == "dissipation" for c in fake.calls)


def test_groups_sent_to_blade_use_base_velocity_of_representative_wave(fake):
    comp = blades(base=0.05, cd=1.0)
    ds = run(make_plan(BATHY, SPEC, [comp], dx=0.5))
    last = fake.calls[-1]
    # recompute at the first node from the output wave field: Hrms, Tp, U at z = base
    hrms, tp, h = float(ds.hrms[0]), float(ds.tp[0]), 0.6
    U = orbital_velocity_amplitude(hrms, tp, h, 0.05)
    ref = blade.dimensionless_groups(0.3, 0.005, 3e-4, 1e9, 700, tp, U, rho=1025.0)
    # the call before the last march used the converged field: close to the output field
    assert last["Ca"].ravel()[0] == pytest.approx(ref.Ca, rel=1e-6)
    assert last["KC"].ravel()[0] == pytest.approx(ref.KC, rel=1e-6)
    assert last["L"].ravel()[0] == pytest.approx(ref.L, rel=1e-6)
    assert last["B"].ravel()[0] == pytest.approx(ref.B, rel=1e-12)
    np.testing.assert_allclose(ds.Ca_blades.values, last["Ca"], rtol=1e-12)
    # without a cd, C_D is Graham's (1980) flat-plate law with the steady floor of Luhar & Nepf
    # (2016), C_D = max(10 KC^(-1/3), 1.95), at KC = U T / b of the base velocity, all by hand
    # here from the output wave field (to the fixed point's tolerance 1e-5)
    ds2 = run(make_plan(BATHY, SPEC, [blades()], dx=0.5))
    U2 = orbital_velocity_amplitude(ds2.hrms.values, ds2.tp.values, h, 0.0)
    kc = U2 * ds2.tp.values / 0.005
    np.testing.assert_allclose(ds2.KC_blades.values, kc, rtol=1e-5)
    np.testing.assert_allclose(ds2.cd_blades.values, np.maximum(10 * kc ** (-1 / 3), 1.95),
                               rtol=1e-5)
    assert np.ptp(ds2.cd_blades.values) > 0.01       # KC varies: not a constant passed through


@pytest.mark.filterwarnings("ignore::canopy.errors.CanopyInputWarning")  # fake's Ca > 1e3 flags
def test_wave_dependent_effective_length_converges(monkeypatch):
    # l_e/l falls with Ca like the paper's scaling (Ca L)^-1/4, capped at 1
    f = FakeTable(lambda Ca, B, L, KC: np.minimum(1.0, 0.7 * (Ca * L) ** -0.25))
    monkeypatch.setattr(blade, "effective_length", f, raising=False)
    plan = make_plan(BATHY, SPEC, [blades(youngs_modulus=2e8)], dx=0.2)
    ds = run(plan)
    assert ds.attrs["coefficient_residual"] < plan.tolerance
    assert 1 < ds.attrs["coefficient_iterations"] < plan.max_iterations
    le = ds.le_l_blades.values
    assert np.all((le > 0) & (le <= 1))
    # waves decay through the meadow -> blades reconfigure less -> l_e/l grows shoreward
    assert le[-1] > le[0]
    # self-consistency: the reported l_e/l equals the fake evaluated on the reported groups
    np.testing.assert_allclose(le, np.minimum(1, 0.7 * (ds.Ca_blades * ds.L_blades).values ** -0.25),
                               rtol=1e-12)
    # out-of-table flags are carried to the output: exactly the fake's mask (Ca > 1e3), on the
    # nodes where it flags some and not others
    flagged = ds.Ca_blades.values > 1e3
    assert flagged.any() and not flagged.all()
    np.testing.assert_array_equal(ds.le_extrapolated_blades.values, flagged.astype(int))


def test_per_frequency_mode(fake):
    comp = blades(mode="per-frequency", cd=1.0)
    plan = make_plan(BATHY, SPEC, [comp], dx=0.5)
    assert plan.vegetation_form == "jacobsen"
    ds = run(plan)
    assert ds.le_l_blades.dims == ("x", "freq")
    last = fake.calls[-1]
    # Ca is common to all frequencies (one velocity scale), KC and L follow T = 1/f
    np.testing.assert_allclose(last["Ca"], last["Ca"][:, :1] * np.ones_like(last["Ca"]))
    f = ds.freq.values
    kcf = last["KC"] * f[None, :]
    lf = last["L"] / f[None, :]
    np.testing.assert_allclose(kcf, np.broadcast_to(kcf[:, :1], kcf.shape), rtol=1e-12)
    np.testing.assert_allclose(lf, np.broadcast_to(lf[:, :1], lf.shape), rtol=1e-12)
    # with l_e/l = 0.5 everywhere this is the frequency-resolved form over rigid l/2 stems
    rigid = run(make_plan(BATHY, SPEC, [VegetationComponent("s", (0, 20), 2000, 0.15, 0.005, cd=1.0)],
                          dx=0.5, vegetation_form="jacobsen"))
    np.testing.assert_allclose(ds.hs.values, rigid.hs.values, rtol=1e-12)
    # the SWAN form cannot carry l_e(f)
    with pytest.raises(ValueError, match="frequency-resolved"):
        make_plan(BATHY, SPEC, [comp], dx=0.5, vegetation_form="mendez-losada")


def test_monochromatic_effective_length(fake):
    ds = run(make_plan(BATHY, Monochromatic(0.1, 2.0), [blades(cd=1.0)], dx=0.2))
    rigid = run(make_plan(BATHY, Monochromatic(0.1, 2.0),
                          [VegetationComponent("s", (0, 20), 2000, 0.15, 0.005, cd=1.0)], dx=0.2))
    np.testing.assert_allclose(ds.height.values, rigid.height.values, rtol=1e-12)


def test_bulk_vegetation_never_calls_blade(monkeypatch):
    def boom(*a, **k):
        raise AssertionError("blade.effective_length called for rigid/bulk vegetation")

    monkeypatch.setattr(blade, "effective_length", boom, raising=False)
    veg = [VegetationComponent("stems", (0, 20), 1000, 0.2, 0.01, cd=1.0)]
    ds = run(make_plan(BATHY, SPEC, veg, dx=0.5))
    assert "Ca_stems" not in ds


def test_missing_tables_is_an_input_error(monkeypatch, tmp_path):
    """A 4-D table that cannot be opened is an input error before anything runs: the shipped
    one, or a file named by the scenario."""
    def missing(*a, **k):
        raise FileNotFoundError("the shipped table is missing")

    monkeypatch.setattr("blade.tables.default", missing)
    with pytest.raises(ValueError, match=r"vegetation\[0\]\.drag\.table.*table is not available"):
        make_plan(BATHY, SPEC, [blades()], dx=0.5)
    with pytest.raises(ValueError, match=r"vegetation\[0\]\.drag\.table.*not found"):
        make_plan(BATHY, SPEC, [blades(table=str(tmp_path / "none.nc"))], dx=0.5)


def test_bulk_drag_law_is_evaluated_at_the_patch_edge():
    from canopy import drag_laws
    from canopy.errors import CanopyInputWarning
    veg = [VegetationComponent("stems", (5, 20), 1000, 0.2, 0.01, law="kobayashi1993")]
    with pytest.warns(CanopyInputWarning, match="outside the fitted range"):
        ds = run(make_plan(BATHY, SPEC, veg, dx=0.5))
    on = ds.present_stems.values.astype(bool)
    cd = ds.cd_stems.values[on]
    np.testing.assert_allclose(cd, cd[0])     # one C_D over the patch, as the laws were fitted
    Re = float(ds.Re_stems.values[on][0])
    # flagged on the patch iff the edge Re is outside Kobayashi et al.'s (1993) 2200-18000;
    # -1 off the patch
    assert not 2200 <= Re <= 18000
    np.testing.assert_array_equal(ds.cd_out_of_range_stems.values, np.where(on, 1, -1))
    assert cd[0] == pytest.approx(drag_laws.evaluate("kobayashi1993", Re=Re, warn=False).cd)
    # the velocity is at the top of the stems, from the seaward-edge Hrms and Tp
    from blade.wavetheory import orbital_velocity_amplitude
    i = int(np.argmax(on))
    U = orbital_velocity_amplitude(float(ds.hrms[i]), float(ds.tp[i]), 0.6, 0.2)
    assert Re == pytest.approx(U * 0.01 / 1e-6, rel=1e-6)
    with pytest.raises(ValueError, match=r"vegetation\[0\]\.drag\.law"):
        make_plan(BATHY, SPEC, [VegetationComponent("s", (5, 20), 1000, 0.2, 0.01, law="nope")])


def _k_brentq(f, h, g=9.81):
    from scipy.optimize import brentq
    return np.array([brentq(lambda k: g * k * math.tanh(k * h) - (2 * math.pi * fi) ** 2,
                            1e-10, 1e5, xtol=1e-15, rtol=1e-15) for fi in np.atleast_1d(f)])


def test_representative_wave_height_measures():
    """Hrms = sqrt(8 m0) and Hs = 4 sqrt(m0) (Rayleigh heights: Hs/Hrms = sqrt 2), m0 by numpy's
    trapezoid here; regular waves H = sqrt(8 E) whatever the measure, T = 1/f."""
    f = SPEC.freq
    E = np.stack([SPEC.efth, 0.25 * SPEC.efth])
    w = np.array([np.trapezoid(np.eye(f.size)[i], f) for i in range(f.size)])
    m0 = np.trapezoid(E, f, axis=1)
    H, T = elements.representative_wave(E, f, w, False, "hs")
    np.testing.assert_allclose(H, 4 * np.sqrt(m0), rtol=1e-12)
    Hr, Tr = elements.representative_wave(E, f, w, False, "hrms")
    np.testing.assert_allclose(Hr, np.sqrt(8 * m0), rtol=1e-12)
    np.testing.assert_allclose(H / Hr, math.sqrt(2), rtol=1e-12)
    np.testing.assert_allclose(T, Tr)
    assert T[0] == pytest.approx(2.0, rel=0.02)          # the peak period of SPEC (Tp 2 s)
    Hm, Tm = elements.representative_wave(np.array([[0.1**2 / 8]]), np.array([0.5]), np.ones(1),
                                          True, "hs")
    assert Hm[0] == pytest.approx(0.1, rel=1e-14) and Tm[0] == 2.0


def test_wave_height_hs_reaches_the_drag_law_velocity():
    """drag.wave_height = "hs" in a scenario: the law's velocity (linear in H) at the seaward
    edge is sqrt 2 times the one with the default H_rms, the same waves reaching the edge."""
    import textwrap
    from canopy.scenario import parse_scenario
    import tomllib
    text = textwrap.dedent("""
        [waves]
        type = "jonswap"
        hs = 0.12
        tp = 2.0
        [transect]
        x = [0.0, 20.0]
        depth = [0.6, 0.6]
        dx = 0.5
        [[vegetation]]
        name = "stems"
        x = [5.0, 20.0]
        density = 1000
        height = 0.2
        width = 0.01
        drag = { method = "bulk", law = "hu2014" }
        """)
    res = {}
    for hm in ("hrms", "hs"):
        t = text.replace('law = "hu2014" }', f'law = "hu2014", wave_height = "{hm}" }}')
        plan = parse_scenario(tomllib.loads(t))
        assert plan.components[0].height_measure == hm
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")           # hu2014 out of its range: flagged, fine
            ds = run(plan)
        on = ds.present_stems.values.astype(bool)
        res[hm] = (ds.velocity_stems.values[on][0], ds.Re_stems.values[on][0])
    assert res["hs"][0] / res["hrms"][0] == pytest.approx(math.sqrt(2), rel=1e-12)
    assert res["hs"][1] / res["hrms"][1] == pytest.approx(math.sqrt(2), rel=1e-12)


def test_per_frequency_velocity_is_sqrt2_times_the_rms_velocity_at_the_base(fake):
    """mode = "per-frequency": U = sqrt(2) sigma_u(z_b), the amplitude of a sinusoid with the rms
    velocity of the whole spectrum, sigma_u^2 = int sigma^2 cosh^2(k z_b) / sinh^2(k h) E df
    (linear theory, k by brentq and the integral by numpy's trapezoid here); the periods are
    1/f."""
    plan = make_plan(BATHY, SPEC, [blades(mode="per-frequency", cd=1.0, base=0.05)], dx=0.5)
    comp = plan.components[0]
    nodes = np.array([0, 3, 7])
    E = np.stack([SPEC.efth, 0.5 * SPEC.efth, 0.1 * SPEC.efth] + [SPEC.efth] * (plan.x.size - 3))
    U, T, per_f = elements.velocities(comp, E, plan, nodes)
    assert per_f
    f = SPEC.freq
    k = _k_brentq(f, 0.6)
    prof = (np.cosh(k * 0.05) / np.sinh(k * 0.6)) ** 2
    su = np.sqrt(np.trapezoid((2 * np.pi * f) ** 2 * prof * E[nodes], f, axis=1))
    np.testing.assert_allclose(U, math.sqrt(2) * su, rtol=1e-9)
    np.testing.assert_allclose(T, 1 / f, rtol=1e-15)


def test_per_frequency_velocity_tends_to_the_representative_one_for_a_narrow_band(fake):
    """For a spectrum narrowing to one frequency, sqrt(2) sigma_u -> a sigma cosh(k z)/sinh(kh)
    with a = sqrt(2 m0) = Hrms / 2: the representative wave's amplitude (mode "representative",
    H_rms, T_p). The two modes meet in that limit (3e-4 here for a 0.5 % wide band)."""
    from canopy.waves import Spectrum
    fp = 0.5
    f = np.linspace(0.97 * fp, 1.03 * fp, 81)
    e = np.exp(-0.5 * ((f - fp) / (0.005 * fp)) ** 2)
    sp = Spectrum(f, 0.01 * e / np.trapezoid(e, f))
    pf = make_plan(BATHY, sp, [blades(mode="per-frequency", cd=1.0, base=0.05)], dx=1.0)
    rep = make_plan(BATHY, sp, [blades(cd=1.0, base=0.05)], dx=1.0)
    E = np.broadcast_to(sp.efth, (pf.x.size, f.size))
    nodes = np.arange(pf.x.size)
    U_pf, _, _ = elements.velocities(pf.components[0], E, pf, nodes)
    U_rep, T_rep, per_f = elements.velocities(rep.components[0], E, rep, nodes)
    assert not per_f and T_rep[0] == pytest.approx(1 / fp, rel=1e-3)
    np.testing.assert_allclose(U_pf, U_rep, rtol=3e-4)


# --------------------------------------------------------------------------------------------
# bulk laws: the conditions each is evaluated at, by hand
# --------------------------------------------------------------------------------------------
def _u_top(hrms, tp, h, z):
    """(H/2) omega cosh(k z) / sinh(k h), k by brentq here."""
    k = _k_brentq(1 / tp, h)[0]
    return 0.5 * hrms * 2 * math.pi / tp * math.cosh(k * z) / math.sinh(k * h)


def test_mendez_losada_law_at_the_patch_edge_of_a_sloping_raised_patch():
    """Mendez & Losada (2004): C_D = exp(-0.0138 Q) / Q^0.3, Q = KC / alpha^0.76,
    KC = U T_p / b, alpha = h_v / h with h_v the part of the stem below the surface; U at the
    top of the stem (base + height). With "patch-edge" all of it at the seaward node, even where
    the bed rises under the patch. Raised (base 0.1 m) stems that reach the surface
    (alpha = (h - base) / h), and KC_stems, le_l_stems = h_v / height, all by hand."""
    bathy = Bathymetry([0, 5, 20], [0.6, 0.6, 0.45])
    comp = VegetationComponent("stems", (5, 20), 800, 0.7, 0.01, base=0.1,
                               law="mendez-losada2004")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ds = run(make_plan(bathy, SPEC, [comp], dx=0.5))
    on = ds.present_stems.values.astype(bool)
    i = int(np.argmax(on))
    h0, hrms, tp = float(ds.depth[i]), float(ds.hrms[i]), float(ds.tp[i])
    U = _u_top(hrms, tp, h0, min(0.1 + 0.7, h0))
    KC = U * tp / 0.01
    alpha = (h0 - 0.1) / h0
    Q = KC / alpha**0.76
    cd = math.exp(-0.0138 * Q) / Q**0.3
    np.testing.assert_allclose(ds.cd_stems.values[on], cd, rtol=1e-9)
    np.testing.assert_allclose(ds.velocity_stems.values[on], U, rtol=1e-9)
    np.testing.assert_allclose(ds.KC_stems.values[on], KC, rtol=1e-9)
    depth = ds.depth.values[on]
    np.testing.assert_allclose(ds.le_l_stems.values[on], np.minimum(0.7, depth - 0.1) / 0.7,
                               rtol=1e-12)
    assert ds.le_l_stems.values[on].max() < 1.0            # the stems stick out everywhere


def test_a_law_at_the_top_of_raised_submerged_stems():
    """The velocity of a bulk law is taken at the top of the element, base + height (not
    height alone): 0.1 m stems on a 0.2 m base in 0.6 m of water."""
    comp = VegetationComponent("stems", (5, 20), 800, 0.1, 0.01, base=0.2, law="hu2014",
                               law_conditions="local")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ds = run(make_plan(BATHY, SPEC, [comp], dx=0.5))
    on = ds.present_stems.values.astype(bool)
    # from the output waves: the coefficients are those of the last iteration (tolerance 1e-5)
    U = [_u_top(hr, tp, 0.6, 0.3) for hr, tp in zip(ds.hrms.values[on], ds.tp.values[on])]
    np.testing.assert_allclose(ds.velocity_stems.values[on], U, rtol=1e-5)
    np.testing.assert_allclose(ds.Re_stems.values[on], np.array(U) * 0.01 / 1e-6, rtol=1e-5)
    np.testing.assert_allclose(ds.le_l_stems.values[on], 1.0)


def test_a_law_out_of_its_range_warns_once_as_canopy_not_per_iteration():
    """One CanopyInputWarning per component naming the law (not a DragLawRangeWarning for every
    evaluation of the fixed point); none when every point is inside the fitted range."""
    from canopy.drag_laws import DragLawRangeWarning
    from canopy.errors import CanopyInputWarning
    comp = VegetationComponent("stems", (5, 20), 800, 0.2, 0.01, law="kobayashi1993")
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        run(make_plan(BATHY, SPEC, [comp], dx=0.5))
    kinds = [w.category for w in rec]
    assert kinds.count(CanopyInputWarning) == 1 and DragLawRangeWarning not in kinds
    assert "outside the fitted range of drag law 'kobayashi1993'" in str(
        next(w.message for w in rec if w.category is CanopyInputWarning))
    inside = VegetationComponent("stems", (5, 20), 800, 0.2, 0.01, law="hu2014")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ds = run(make_plan(BATHY, SPEC, [inside], dx=0.5))
    assert not ds.cd_out_of_range_stems.values[ds.present_stems.values.astype(bool)].any()


def test_a_law_that_gives_no_drag_coefficient_is_an_error(monkeypatch):
    """A law returning NaN or a negative C_D at some node stops the run naming the law and the
    component; C_D = 0 (no drag) is a valid answer."""
    from canopy import drag_laws
    real = drag_laws.evaluate
    comp = VegetationComponent("stems", (5, 20), 800, 0.2, 0.01, law="hu2014",
                               law_conditions="local")
    for bad in (np.nan, -0.1, np.inf):
        def stand_in(name, **kw):
            res = real(name, **kw)
            cd = np.array(res.cd, float)
            cd.flat[-1] = bad
            return res._replace(cd=cd)
        monkeypatch.setattr(drag_laws, "evaluate", stand_in)
        with pytest.raises(RuntimeError, match=r"drag law 'hu2014' gave C_D = .* for component "
                                               r"'stems': need finite C_D >= 0"):
            run(make_plan(BATHY, SPEC, [comp], dx=0.5))

    def zero(name, **kw):
        res = real(name, **kw)
        return res._replace(cd=np.zeros_like(np.asarray(res.cd, float)))
    monkeypatch.setattr(drag_laws, "evaluate", zero)
    ds = run(make_plan(BATHY, SPEC, [comp], dx=0.5))
    np.testing.assert_allclose(ds.hs.values, ds.hs.values[0], rtol=1e-12)


# --------------------------------------------------------------------------------------------
# the effective-length method: what goes to blade and what comes back
# --------------------------------------------------------------------------------------------
def test_cylinder_blades_without_cd_take_the_cylinder_value(fake):
    """A cylindrical element (stem) without drag.cd takes the circular cylinder's oscillatory-flow
    law (Cheng 2013 times DNV's wake factor) at its own KC and stem Reynolds number, not Graham's
    flat-plate law (which is 2-5 times larger at these KC)."""
    from blade.coefficients import drag_coefficient_cylinder, drag_coefficient_graham
    D = 0.004
    ds = run(make_plan(BATHY, SPEC, [blades(cross_section="cylinder", thickness=None,
                                            width=D)], dx=0.5))
    KC = ds.KC_blades.values
    Re = ds.velocity_blades.values * D / 1.0e-6
    np.testing.assert_allclose(ds.cd_blades.values, drag_coefficient_cylinder(KC, Re), rtol=1e-3)
    assert np.all(drag_coefficient_graham(KC) > 1.5 * ds.cd_blades.values)


def test_buoyancy_sent_to_blade(monkeypatch):
    """B as blade.dimensionless_groups gives it for a light blade (here 0 < B < 1, so a floor
    of 1 would show); a blade heavier than water is sent B = 0 (buoyancy ignored)."""
    for rho_v, expect_zero in ((1000.0, False), (1100.0, True)):
        f = FakeTable()
        monkeypatch.setattr(blade, "effective_length", f, raising=False)
        comp = blades(material_density=rho_v, youngs_modulus=1e10)
        run(make_plan(BATHY, SPEC, [comp], dx=0.5))
        ref = blade.dimensionless_groups(0.3, 0.005, 3e-4, 1e10, rho_v, 2.0, 0.1, rho=1025.0)
        sent = f.calls[-1]["B"]
        if expect_zero:
            assert ref.B < 0 and np.all(sent == 0.0)
        else:
            assert 0 < ref.B < 1 and sent.ravel()[0] == pytest.approx(ref.B, rel=1e-12)


@pytest.mark.parametrize("bad", [np.nan, -0.2, np.inf])
def test_an_impossible_effective_length_is_an_error_naming_the_first_bad_point(monkeypatch,
                                                                              bad):
    """blade.effective_length returning NaN, a negative or an infinite l_e/l at some point: a
    RuntimeError with the value and the groups of the first such point; l_e/l = 0 is valid."""
    def fn(Ca, B, L, KC):
        v = np.full(np.shape(Ca), 0.5)
        v[Ca > np.median(Ca)] = bad
        return v
    fake = FakeTable(fn)
    monkeypatch.setattr(blade, "effective_length", fake, raising=False)
    with pytest.raises(RuntimeError, match=r"returned (nan|-0\.2|inf) for component 'blades' at "
                                           r"Ca = .*need a finite l_e/l >= 0") as err:
        run(make_plan(BATHY, SPEC, [blades(cd=1.0)], dx=0.5))
    Ca = fake.calls[-1]["Ca"].ravel()
    first = Ca[np.flatnonzero(Ca > np.median(Ca))[0]]
    assert f"Ca = {first:.4g}," in str(err.value)


def test_an_effective_length_of_zero_removes_the_component(monkeypatch):
    monkeypatch.setattr(blade, "effective_length",
                        FakeTable(lambda Ca, B, L, KC: np.zeros(np.shape(Ca))), raising=False)
    ds = run(make_plan(BATHY, SPEC, [blades(cd=1.0)], dx=0.5))
    np.testing.assert_allclose(ds.hs.values, ds.hs.values[0], rtol=1e-12)


def test_out_of_table_points_warn_once_with_the_fraction(monkeypatch):
    """The fraction of flagged points in one CanopyInputWarning naming the table; none when no
    point is flagged."""
    from canopy.errors import CanopyInputWarning

    class Flagging(FakeTable):
        def __call__(self, Ca, B, L, KC, return_extrapolated=False, **kw):
            v = super().__call__(Ca, B, L, KC, **kw)
            m = np.arange(np.size(Ca)).reshape(np.shape(Ca)) % 4 == 0
            return (v, m) if return_extrapolated else v
    monkeypatch.setattr(blade, "effective_length", Flagging(), raising=False)
    with pytest.warns(CanopyInputWarning, match=r"'blades': 2\d\.\d % of the points lie outside "
                                                r"the blade effective-length table") as rec:
        run(make_plan(BATHY, SPEC, [blades(cd=1.0)], dx=0.5))
    assert len([w for w in rec if w.category is CanopyInputWarning]) == 1
    monkeypatch.setattr(blade, "effective_length", FakeTable(), raising=False)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        run(make_plan(BATHY, SPEC, [blades(cd=1.0)], dx=0.5))     # FakeTable: Ca < 1e3 here


def test_a_component_naming_a_table_is_served_by_that_table(fake, monkeypatch):
    from canopy import effective_length

    mine = object()
    monkeypatch.setattr(effective_length, "open_table",
                        lambda comp: None if comp.table == "shipped" else mine)
    for table, expect in (("shipped", None), ("mine.nc", mine)):
        elements._call_effective_length(blades(table=table), np.array([10.0]), 1.0,
                                        np.array([2.0]), np.array([20.0]))
        assert fake.calls[-1]["table"] is expect


def test_per_frequency_options_scale_each_frequency(fake, incident):
    """Per frequency (l_e/l = 0.5 from the fake at every f): the in-canopy flow scales every
    frequency's dissipation by alpha_w^3, and Stokes' factor is that of the representative
    wave over each frequency's layer, from the raised base to base + l_e."""
    from canopy.dissipation.nonlinear import stokes2_dissipation_factor
    from canopy.vegetation_options import VegetationOptions

    comp = blades(mode="per-frequency", cd=1.0, base=0.1)
    opts = VegetationOptions(in_canopy_flow="lowe2005", kinematics="stokes2")
    plan = make_plan(BATHY, SPEC, [comp], dx=0.5, vegetation_options=opts)
    E, nodes = incident(plan)
    c = plan.components[0]
    co = elements.evaluate(c, E, plan, nodes)
    alpha = elements.in_canopy_ratio(c, E, plan, nodes)
    H, T = elements.representative_wave(E, plan.freq, plan.weights, False)
    nl = stokes2_dissipation_factor(H[0], T[0], 0.6, 0.1, 0.1 + 0.5 * 0.3)
    assert co.le_l.shape == (plan.x.size, plan.freq.size) and 0 < alpha[0] < 1
    np.testing.assert_allclose(co.nonlinear, nl, rtol=1e-12)
    np.testing.assert_allclose(co.dissipation_factor,
                               np.broadcast_to(alpha[:, None] ** 3 * nl, co.le_l.shape),
                               rtol=1e-12)
    # the blade meets the reduced velocity
    U, _, _ = elements.velocities(c, E, plan, nodes)
    np.testing.assert_allclose(co.velocity, alpha * U, rtol=1e-12)


def test_coefficients_of_a_scene_table_component_need_the_runs_tables(incident):
    plan = make_plan(BATHY, SPEC, [blades(table="scene", extrapolate=False)], dx=0.5)
    E, nodes = incident(plan)
    with pytest.raises(RuntimeError, match="uses a scene table"):
        elements._coefficients(plan.components[0], E, plan, nodes, None, None)


@pytest.mark.parametrize("section", ["flat", "cylinder"])
def test_steady_drag_coefficients_with_a_4d_table(section):
    """physics.drag_coefficients = "steady" with the 4-D table: Graham's steady flat plate
    (1.95, Luhar & Nepf 2016 section 2.2) or Cheng's (2013) steady cylinder at the element's Re."""
    from blade import coefficients as C

    comp = blades(cross_section=section, thickness=3e-4 if section == "flat" else None)
    U, KC = np.array([0.05, 0.2]), np.array([10.0, 40.0])
    cd = elements._drag_coefficient(comp, U, KC, 1e-6, "steady")
    if section == "flat":
        np.testing.assert_array_equal(cd, 1.95)
    else:
        np.testing.assert_allclose(cd, C.drag_coefficient_cheng2013(U * 0.005 / 1e-6))
        assert np.all(cd != C.drag_coefficient_cylinder(KC, U * 0.005 / 1e-6))


def test_no_present_points_no_extrapolation_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        elements.warn_extrapolated(blades(), elements.Coefficients(
            le_l=np.full(4, np.nan), cd=np.full(4, np.nan), velocity=np.full(4, np.nan),
            extrapolated=np.full(4, np.nan)))
