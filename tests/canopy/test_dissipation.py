"""Sink terms: the pure reference functions (canopy.dissipation) against closed forms, and the
compiled kernel (canopy._kernel) against the pure functions."""
import math

import numpy as np
import pytest
from scipy import integrate, optimize

from canopy import _kernel as K
from canopy.dissipation import breaking as B
from canopy.dissipation import friction as F
from canopy.dissipation import vegetation as V
from blade.wavetheory import wavenumber
from canopy.waves import frequency_grid, frequency_weights, jonswap_spectrum

RHOG = 1025.0 * 9.81


@pytest.fixture(scope="module")
def spec():
    f = frequency_grid(0.3, 3.0, 48)
    return f, jonswap_spectrum(f, 0.1, 1.5).efth


def test_cosh_cube_factor_is_the_depth_integral():
    k, h, zb, zt = 3.0, 0.5, 0.05, 0.3
    num = integrate.quad(lambda z: math.cosh(k * z) ** 3, zb, zt)[0] / math.cosh(k * h) ** 3
    assert V.cosh_cube_factor(k, h, zb, zt) == pytest.approx(3 * k * num, rel=1e-12)
    # huge kh: no overflow, and the top layer dominates
    assert np.isfinite(V.cosh_cube_factor(500.0, 10.0, 0.0, 10.0))


def test_dalrymple_decay_coefficient_consistent_with_dissipation():
    """H(x) = H0 / (1 + alpha x) solves d(rho g H^2 c_g / 8)/dx = -eps(H) ~ H^3 with
    alpha = 4 H0 eps(1) / (rho g c_g); C_D = 1.3, not 1, so that C_D is not lost in a product,
    and a raised base."""
    H0, T, h = 0.1, 1.5, 0.5
    for base in (0.0, 0.05):
        eps1 = V.dalrymple_1984(1.0, T, h, 1.3, 0.01, 1000, 0.2, base=base)
        from blade.wavetheory import group_velocity
        cg = group_velocity(1 / T, h)
        alpha = 4 * H0 * eps1 / (1025 * 9.81 * cg)
        assert V.dalrymple_decay_coefficient(H0, T, h, 1.3, 0.01, 1000, 0.2, base=base) == \
            pytest.approx(alpha, rel=1e-12)
    assert V.dalrymple_decay_coefficient(H0, T, h, 1.3, 0.01, 1000, 0.2) == pytest.approx(
        V.dalrymple_decay_coefficient(H0, T, h, 1.3, 0.01, 1000, 0.2, base=0.0), rel=1e-15)


def test_mendez_losada_is_rayleigh_average_of_dalrymple():
    hrms, T, h = 0.08, 2.0, 0.6
    eps = lambda H: V.dalrymple_1984(H, T, h, 1.0, 0.01, 500, 0.3)
    p = lambda H: 2 * H / hrms**2 * math.exp(-(H / hrms) ** 2)
    avg = integrate.quad(lambda H: eps(H) * p(H), 0, 10 * hrms)[0]
    assert V.mendez_losada_2004(hrms, T, h, 1.0, 0.01, 500, 0.3) == pytest.approx(avg, rel=1e-8)


def _k(f, h, g=9.81):
    """Dispersion by brentq here (not blade.wavetheory)."""
    return np.array([optimize.brentq(lambda k: g * k * math.tanh(k * h) - (2 * math.pi * fi) ** 2,
                                     1e-10, 1e5, xtol=1e-15, rtol=1e-15)
                     for fi in np.atleast_1d(f)])


def test_swan_rate_is_suzuki_et_al_with_swans_mean_wave(spec):
    """SWAN's vegetation term (Suzuki et al. 2012, Eq. 8): D = sqrt(2/pi) g^2 C_D b N
    (k~/sigma~)^3 sqrt(m0) int_{z_b}^{z_t} 3 k~ cosh^3(k~ z) dz / (3 k~ cosh^3 k~h) with SWAN's
    means k~ = (int k^-1/2 E df / m0)^-2, sigma~ = int sigma E df / m0, all computed here (k by
    brentq, moments by numpy's trapezoid, the depth integral by quad). The plain mean
    int k E / m0 is 18 % larger than k~ for this spectrum."""
    f, e = spec
    h, cd, b, N = 0.45, 1.3, 0.0064, 1000
    k = _k(f, h)
    m0 = np.trapezoid(e, f)
    kt = (np.trapezoid(e / np.sqrt(k), f) / m0) ** -2
    st = np.trapezoid(2 * np.pi * f * e, f) / m0
    assert abs(np.trapezoid(k * e, f) / m0 / kt - 1) > 0.15
    assert V.swan_mean_wavenumber(f, e, h) == pytest.approx(kt, rel=1e-12)
    assert V.mean_radian_frequency(f, e) == pytest.approx(st, rel=1e-12)
    for zb, height in ((0.0, 0.3), (0.1, 0.2), (0.0, 1.0)):
        zt = min(zb + height, h)
        integral = integrate.quad(lambda z: math.cosh(kt * z) ** 3, zb, zt, epsabs=0,
                                  epsrel=1e-13)[0] / math.cosh(kt * h) ** 3
        ref = math.sqrt(2 / math.pi) * 9.81**2 * cd * b * N * (kt / st) ** 3 * math.sqrt(m0) \
            * integral
        assert V.swan_vegetation_rate(f, e, h, cd, b, N, height, base=zb) == pytest.approx(
            ref, rel=1e-11)
        np.testing.assert_allclose(
            V.swan_vegetation_dissipation(f, e, h, cd, b, N, height, base=zb), RHOG * ref * e,
            rtol=1e-11)
    assert V.swan_vegetation_rate(f, 0 * e, h, cd, b, N, 0.3) == 0.0
    # elements stand on the bed unless a base is given
    assert V.swan_vegetation_rate(f, e, h, cd, b, N, 0.3) == \
        V.swan_vegetation_rate(f, e, h, cd, b, N, 0.3, base=0.0)
    np.testing.assert_array_equal(V.swan_vegetation_dissipation(f, e, h, cd, b, N, 0.3),
                                  V.swan_vegetation_dissipation(f, e, h, cd, b, N, 0.3, base=0.0))


def test_dalrymple_is_the_time_averaged_drag_work():
    """eps = N int <F_D u> dz with F_D = 1/2 rho C_D b |u| u, u = (g k H / 2 sigma) cosh(kz) /
    cosh(kh) cos(sigma t): <|cos|^3> = 4 / (3 pi) gives (2 / 3pi) rho C_D b N (gkH/2sigma)^3
    int cosh^3(kz) dz / cosh^3(kh) (Dalrymple et al. 1984), the integral by quad here."""
    H, T, h, cd, b, N = 0.12, 1.7, 0.5, 1.3, 0.01, 800
    sigma = 2 * math.pi / T
    k = _k(1 / T, h)[0]
    for zb, height in ((0.0, 0.2), (0.05, 0.2), (0.0, 0.9)):
        zt = min(zb + height, h)
        integral = integrate.quad(lambda z: math.cosh(k * z) ** 3, zb, zt, epsrel=1e-13)[0] \
            / math.cosh(k * h) ** 3
        tavg = integrate.quad(lambda t: abs(math.cos(t)) ** 3, 0, 2 * math.pi)[0] / (2 * math.pi)
        ref = 0.5 * 1025 * cd * b * N * tavg * (9.81 * k * H / (2 * sigma)) ** 3 * integral
        assert V.dalrymple_1984(H, T, h, cd, b, N, height, base=zb) == pytest.approx(ref,
                                                                                    rel=1e-11)


def test_mendez_losada_decay_coefficient_consistent_with_dissipation():
    """Hrms(x) = Hrms0 / (1 + beta x) solves d(rho g Hrms^2 c_g / 8)/dx = -eps ~ Hrms^3 on a
    flat bed with beta = 4 eps(Hrms0) / (rho g c_g Hrms0^2) (c_g from its definition here)."""
    H0, T, h = 0.08, 2.0, 0.6
    k = _k(1 / T, h)[0]
    cg = 0.5 * (1 + 2 * k * h / math.sinh(2 * k * h)) * 2 * math.pi / T / k
    eps = V.mendez_losada_2004(H0, T, h, 1.1, 0.01, 500, 0.3, base=0.02)
    beta = V.mendez_losada_decay_coefficient(H0, T, h, 1.1, 0.01, 500, 0.3, base=0.02)
    assert beta == pytest.approx(4 * eps / (RHOG * cg * H0**2), rel=1e-11)
    assert V.mendez_losada_decay_coefficient(H0, T, h, 1.1, 0.01, 500, 0.3) == pytest.approx(
        4 * V.mendez_losada_2004(H0, T, h, 1.1, 0.01, 500, 0.3) / (RHOG * cg * H0**2), rel=1e-11)


def test_drag_inputs_are_checked():
    """Negative or non-finite drag inputs are errors, also as one bad entry of an array; zero
    (no drag) is allowed and dissipates nothing."""
    for bad in (dict(cd=-1.0), dict(width=np.nan), dict(density=-5.0), dict(cd=[1.0, -1.0]),
                dict(width=[0.01, np.inf]), dict(density=[np.nan, 100.0])):
        args = dict(cd=1.0, width=0.01, density=100.0)
        args.update(bad)
        name = next(iter(bad))
        with pytest.raises(ValueError, match=f"^{name} = "):
            V.dalrymple_1984(0.1, 2.0, 0.5, args["cd"], args["width"], args["density"], 0.2)
        with pytest.raises(ValueError, match=f"^{name} = "):
            V.mendez_losada_2004(0.1, 2.0, 0.5, args["cd"], args["width"], args["density"], 0.2)
    np.testing.assert_allclose(V.element_top([0.0, 0.1], [0.2, 0.9], 0.5), [0.2, 0.5])
    assert V.dalrymple_1984(0.1, 2.0, 0.5, 0.0, 0.01, 100.0, 0.2) == 0.0
    assert V.mendez_losada_2004(0.1, 2.0, 0.5, 1.0, 0.0, 100.0, 0.2) == 0.0
    f = np.linspace(0.4, 0.6, 5)
    assert V.swan_vegetation_rate(f, np.ones(5), 0.5, 1.0, 0.01, 0.0, 0.2) == 0.0


def test_jacobsen_narrow_band_equals_mendez_losada():
    # narrow Gaussian spectrum: the Borgman linearisation is exact in the mean for Gaussian u
    fp = 0.5
    f = np.linspace(fp * 0.97, fp * 1.03, 61)
    e = np.exp(-0.5 * ((f - fp) / (0.004 * fp)) ** 2)
    e *= 0.01**2 / 8 * 8 / np.sum(frequency_weights(f) * e)  # Hrms = 0.1 m... m0 = 1e-4/8*8
    m0 = np.sum(frequency_weights(f) * e)
    hrms = math.sqrt(8 * m0)
    h = 1.0
    d = V.jacobsen_2019(f, e, h, 1.2, 0.01, 400, 0.6, base=0.0)
    total = np.sum(frequency_weights(f) * d)
    ml = V.mendez_losada_2004(hrms, 1 / fp, h, 1.2, 0.01, 400, 0.6)
    assert total == pytest.approx(ml, rel=2e-3)


def test_jacobsen_elements_start_on_the_bed_and_nothing_above_the_water():
    """Without a base the elements stand on the bed; an element whose base is above the water
    (or of zero height) dissipates nothing -- not a negative amount."""
    f = np.linspace(0.4, 0.6, 21)
    e = np.exp(-((f - 0.5) / 0.03) ** 2) * 1e-3
    a = V.jacobsen_2019(f, e, 0.5, 1.2, 0.01, 400, 0.3)
    np.testing.assert_array_equal(a, V.jacobsen_2019(f, e, 0.5, 1.2, 0.01, 400, 0.3, base=0.0))
    assert np.all(a > 0)
    assert not np.any(V.jacobsen_2019(f, e, 0.5, 1.2, 0.01, 400, 0.3, base=0.6))
    assert not np.any(V.jacobsen_2019(f, e, 0.5, 1.2, 0.01, 400, 0.0))


def test_rms_velocity_of_single_component():
    # one frequency with weight: sigma_u = a sigma cosh(kz)/sinh(kh) / sqrt(2)
    f = np.array([0.4, 0.5, 0.6])
    e = np.array([0.0, 1.0, 0.0])
    w = frequency_weights(f)
    a = math.sqrt(2 * w[1])
    k = wavenumber(2 * np.pi * 0.5, 1.0)
    expect = a * 2 * np.pi * 0.5 * math.cosh(k * 0.3) / math.sinh(k) / math.sqrt(2)
    assert V.rms_orbital_velocity(f, e, 1.0, 0.3) == pytest.approx(expect, rel=1e-12)


def test_qb_satisfies_the_implicit_relation():
    beta = np.array([0.05, 0.2, 0.4, 0.6, 0.8, 0.9, 0.99, 0.9999])
    qb = B.fraction_of_breaking_waves(beta, 1.0)
    inner = qb > 1e-300
    np.testing.assert_allclose((1 - qb[inner]) / np.log(qb[inner]), -beta[inner] ** 2, rtol=1e-10)
    assert B.fraction_of_breaking_waves(1.2, 1.0) == 1.0
    assert B.fraction_of_breaking_waves(0.0, 1.0) == 0.0
    # calm nodes beside breaking ones: every node gets its own root, the calm ones 0
    np.testing.assert_array_equal(B.fraction_of_breaking_waves(np.r_[0.0, beta, 0.0], 1.0),
                                  np.r_[0.0, qb, 0.0])
    # monotone in beta
    assert np.all(np.diff(qb) > 0)
    # brentq on the original relation agrees
    q_ref = optimize.brentq(lambda q: (1 - q) / math.log(q) + 0.6**2, 1e-12, 1 - 1e-12, xtol=1e-15)
    assert qb[3] == pytest.approx(q_ref, rel=1e-9)
    # kernel version
    for b_, q in zip(beta, qb):
        assert K.qb_battjes_janssen(b_**2) == pytest.approx(q, rel=1e-12, abs=1e-300)


def test_thornton_guza_forms():
    """Thornton & Guza (1983), written out here: <eps_b> = 3 sqrt(pi)/16 rho g B^3 f_mean
    Hrms^7 / (gamma^4 h^5) (power weighting), and Hrms^5 / (gamma^2 h^3)
    [1 - (1 + (Hrms/gamma h)^2)^(-5/2)] in place of Hrms^7/(gamma^4 h^5) (bounded). B = 0.8 and
    1.3: with B = 1 a wrong power of B would not show."""
    hr, h, fm = 0.3, 1.0, 0.2
    for Bc, gamma in ((0.8, 0.42), (1.3, 0.5)):
        pre = 3 * math.sqrt(math.pi) / 16 * RHOG * Bc**3 * fm
        d1 = B.thornton_guza_1983(hr, h, fm, B=Bc, gamma=gamma)
        assert d1 == pytest.approx(pre * hr**7 / (gamma**4 * h**5), rel=1e-13)
        d2 = B.thornton_guza_1983(hr, h, fm, B=Bc, gamma=gamma, weighting="bounded")
        r2 = (hr / (gamma * h)) ** 2
        assert d2 == pytest.approx(pre * hr**5 / (gamma**2 * h**3) * (1 - (1 + r2) ** -2.5),
                                   rel=1e-13)
    # bounded form -> 5/2 x power form for small Hrms/(gamma h)
    d2 = B.thornton_guza_1983(0.01, h, fm, weighting="bounded")
    d1s = B.thornton_guza_1983(0.01, h, fm)
    assert d2 == pytest.approx(2.5 * d1s, rel=1e-3)  # 1-(1+r)^-2.5 ~ 2.5 r
    with pytest.raises(ValueError, match="weighting"):
        B.thornton_guza_1983(hr, h, fm, weighting="square")
    # the defaults are Thornton & Guza's field values B = 1, gamma = 0.42
    assert B.thornton_guza_1983(hr, h, fm) == pytest.approx(
        3 * math.sqrt(math.pi) / 16 * RHOG * fm * hr**7 / (0.42**4 * h**5), rel=1e-13)


def test_battjes_janssen_dissipation_and_spreading():
    """D = alpha/4 rho g f_mean Q_b Hmax^2, Hmax = gamma h; spread in proportion to E so that the
    spectrum's total is D; checks of the inputs."""
    d, qb = B.battjes_janssen_1978(0.4, 0.8, 0.15, alpha=1.2, gamma=0.6)
    q_ref = optimize.brentq(lambda q: (1 - q) / math.log(q) + (0.4 / 0.48) ** 2, 1e-12, 1 - 1e-12,
                            xtol=1e-15)
    assert qb == pytest.approx(q_ref, rel=1e-9)
    assert d == pytest.approx(0.3 * RHOG * 0.15 * q_ref * 0.48**2, rel=1e-9)
    f = np.linspace(0.1, 0.5, 9)
    e = np.exp(-((f - 0.3) / 0.1) ** 2)
    dist = B.distribute_over_spectrum(7.0, f, e)
    assert np.trapezoid(dist, f) == pytest.approx(7.0, rel=1e-12)
    np.testing.assert_allclose(dist / e, dist[0] / e[0], rtol=1e-12)
    assert not np.any(B.distribute_over_spectrum(7.0, f, 0 * e))
    for hrms, hmax, what in ((0.1, 0.0, "hmax"), (0.1, np.nan, "hmax"), (-0.1, 1.0, "hrms"),
                             (np.inf, 1.0, "hrms"), (0.1, [1.0, -1.0], "hmax"),
                             (0.1, [1.0, np.inf], "hmax"), ([0.1, -0.1], 1.0, "hrms"),
                             ([np.nan, 0.1], 1.0, "hrms")):
        with pytest.raises(ValueError, match=what):
            B.fraction_of_breaking_waves(hrms, hmax)
    assert B.fraction_of_breaking_waves(np.array([0.0, 2.0]), 1.0).tolist() == [0.0, 1.0]


def _madsen_fw(ab, kn):
    """Madsen et al. (1988) as in the SWAN manual: 1/(4 sqrt fw) + log10(1/(4 sqrt fw)) =
    -0.08 + log10(a_b/K_N); fw = 0.3 for a_b/K_N < 1.57."""
    if ab / kn < 1.57:
        return 0.3
    y = optimize.brentq(lambda y: y + math.log10(y) + 0.08 - math.log10(ab / kn), 1e-3, 1e6,
                        xtol=1e-15)
    return min(0.3, 1 / (16 * y * y))


def test_madsen_friction_factor():
    # Jonsson/Madsen relation holds at the solution; 0.3 cap below a_b/K_N = 1.57
    fw = F.madsen_friction_factor(2.0, 0.01)
    y = 1 / (4 * math.sqrt(fw))
    assert y + math.log10(y) == pytest.approx(-0.08 + math.log10(200.0), rel=1e-12)
    assert F.madsen_friction_factor(0.01, 0.01) == 0.3
    for ab in (0.0158, 0.02, 0.1, 1.0, 30.0):
        assert F.madsen_friction_factor(ab, 0.01) == pytest.approx(_madsen_fw(ab, 0.01),
                                                                   rel=1e-11)
    with pytest.raises(ValueError, match="roughness"):
        F.madsen_friction_factor(1.0, 0.0)


def test_friction_as_written_in_the_swan_manual(spec):
    """S = C_b sigma^2 / (g^2 sinh^2 kh) E per rho g; JONSWAP C_b = 0.038 m2 s-3; Madsen
    C_b = f_w g U_rms / sqrt 2 with U_rms^2 = int sigma^2 E / sinh^2 kh df and the excursion
    a_b^2 = 2 int E / sinh^2 kh df (SWAN manual Sec. 2.3.4), all computed here. The numpy twin
    and the kernel both; 1/sqrt(2) matters: 41 % of the dissipation."""
    f, e = spec
    h, kn = 0.3, 0.02
    sig = 2 * np.pi * f
    k = _k(f, h)
    s2 = np.sinh(k * h) ** 2
    urms = math.sqrt(np.trapezoid(sig**2 * e / s2, f))
    ab = math.sqrt(2 * np.trapezoid(e / s2, f))
    assert F.bottom_orbital_velocity(f, e, h) == pytest.approx(urms, rel=1e-11)
    assert F.bottom_excursion(f, e, h) == pytest.approx(ab, rel=1e-11)
    shape = sig**2 / (9.81**2 * s2) * e
    np.testing.assert_allclose(F.friction_jonswap(f, e, h), RHOG * 0.038 * shape, rtol=1e-11)
    np.testing.assert_allclose(F.friction_jonswap(f, e, h, cf=0.067), RHOG * 0.067 * shape,
                               rtol=1e-11)
    cb = _madsen_fw(ab, kn) * 9.81 * urms / math.sqrt(2)
    np.testing.assert_allclose(F.friction_madsen(f, e, h, kn), RHOG * cb * shape, rtol=1e-10)
    # SWAN's default roughness K_N = 0.05 m, on swell whose excursion (0.9 m) is far above the
    # f_w = 0.3 cap's 1.57 K_N, so that the roughness matters
    fs = np.linspace(0.06, 0.2, 30)
    es = jonswap_spectrum(fs, 1.0, 10.0).efth
    ks = _k(fs, 3.0)
    s2s = np.sinh(ks * 3.0) ** 2
    abs_ = math.sqrt(2 * np.trapezoid(es / s2s, fs))
    assert abs_ > 10 * 1.57 * 0.05
    cb05 = _madsen_fw(abs_, 0.05) * 9.81 * math.sqrt(np.trapezoid((2 * np.pi * fs) ** 2 * es / s2s,
                                                                   fs)) / math.sqrt(2)
    np.testing.assert_allclose(F.friction_madsen(fs, es, 3.0),
                               RHOG * cb05 * (2 * np.pi * fs) ** 2 / (9.81**2 * s2s) * es,
                               rtol=1e-10)
    wf = frequency_weights(f)
    for code, c in ((1, 0.038), (2, cb)):
        _, _, rf, _ = K.point_rates(e, wf, sig, k, h, 1, np.zeros(0), np.zeros((0, 1)),
                                    np.zeros(0), np.zeros((0, 1)), fric_model=code, fric_kn=kn)
        np.testing.assert_allclose(rf * e, c * shape, rtol=1e-10)
    np.testing.assert_allclose(F.inverse_sinh_squared(np.array([0.1, 1.0, 5.0])),
                               1 / np.sinh([0.1, 1.0, 5.0]) ** 2, rtol=1e-12)
    assert F.inverse_sinh_squared(1000.0) == pytest.approx(4 * math.exp(-2000.0), rel=1e-12)


def test_kernel_thornton_guza_with_b_not_one(spec):
    """The kernel's Thornton-Guza rate with B = 0.8 against the formula written out here."""
    f, e = spec
    h, Bc, gamma = 0.12, 0.8, 0.42
    sig = 2 * np.pi * f
    k = _k(f, h)
    wf = frequency_weights(f)
    m0 = np.trapezoid(e, f)
    hrms = math.sqrt(8 * m0)
    fm = np.trapezoid(f * e, f) / m0
    pre = 3 * math.sqrt(math.pi) / 16 * Bc**3 * fm
    r2 = (hrms / (gamma * h)) ** 2
    for code, d in ((2, pre * hrms**7 / (gamma**4 * h**5)),
                    (3, pre * hrms**5 / (gamma**2 * h**3) * (1 - (1 + r2) ** -2.5))):
        _, rb, _, qb = K.point_rates(e, wf, sig, k, h, 1, np.zeros(0), np.zeros((0, 1)),
                                     np.zeros(0), np.zeros((0, 1)), brk_model=code, brk_B=Bc,
                                     brk_gamma=gamma)
        np.testing.assert_allclose(rb, d / m0, rtol=1e-11)
        assert qb == 0.0


@pytest.mark.parametrize("form", [1, 2])
def test_kernel_vegetation_matches_pure_functions(spec, form):
    f, e = spec
    h = 0.45
    sig = 2 * np.pi * f
    k = wavenumber(sig, h)
    wf = frequency_weights(f)
    cdbn = 1.0 * 0.0064 * 1000
    for zb, height in ((0.0, 0.3), (0.05, 0.2), (0.0, 1.0)):  # submerged, raised, emergent
        rv, _, _, _ = K.point_rates(e, wf, sig, k, h, form, [1], [cdbn], [zb], [zb + height])
        if form == 1:
            ref = V.swan_vegetation_dissipation(f, e, h, 1.0, 0.0064, 1000, height, base=zb)
            np.testing.assert_allclose(RHOG * rv[0] * e, ref, rtol=1e-12)
        else:
            ref = V.jacobsen_2019(f, e, h, 1.0, 0.0064, 1000, height, base=zb, nquad=200)
            # piecewise-linear sigma_u on 33 heights: total within 5e-4, each frequency 2e-3
            got = RHOG * rv[0] * e
            assert np.sum(wf * got) == pytest.approx(np.sum(wf * ref), rel=5e-4)
            np.testing.assert_allclose(got, ref, rtol=2e-3)


def test_kernel_frequency_dependent_top_matches_pure(spec):
    f, e = spec
    h = 0.6
    sig = 2 * np.pi * f
    k = wavenumber(sig, h)
    wf = frequency_weights(f)
    le = np.linspace(0.4, 0.1, f.size)        # l_e(f): shorter at high frequency
    rv, _, _, _ = K.point_rates(e, wf, sig, k, h, 2, [1], [2.0], [0.02], [0.02 + le])
    ref = V.jacobsen_2019(f, e, h, 2.0, 1.0, 1.0, le, base=0.02, nquad=200)
    np.testing.assert_allclose(RHOG * rv[0] * e, ref, rtol=2e-3)


def test_kernel_breaking_and_friction_match_pure(spec):
    f, e = spec
    h = 0.12
    sig = 2 * np.pi * f
    k = wavenumber(sig, h)
    wf = frequency_weights(f)
    m0 = np.sum(wf * e)
    hrms = math.sqrt(8 * m0)
    fm = np.sum(wf * f * e) / m0
    for code, ref in ((1, B.battjes_janssen_1978(hrms, h, fm)[0]),
                      (2, B.thornton_guza_1983(hrms, h, fm, 1.0, 0.42, "power")),
                      (3, B.thornton_guza_1983(hrms, h, fm, 1.0, 0.42, "bounded"))):
        gamma = 0.73 if code == 1 else 0.42
        _, rb, _, qb = K.point_rates(e, wf, sig, k, h, 1, np.zeros(0), np.zeros((0, 1)),
                                     np.zeros(0), np.zeros((0, 1)), brk_model=code, brk_gamma=gamma)
        np.testing.assert_allclose(RHOG * rb * e, B.distribute_over_spectrum(ref, f, e), rtol=1e-12)
    for code, ref in ((1, F.friction_jonswap(f, e, h)), (2, F.friction_madsen(f, e, h, 0.02))):
        _, _, rf, _ = K.point_rates(e, wf, sig, k, h, 1, np.zeros(0), np.zeros((0, 1)),
                                    np.zeros(0), np.zeros((0, 1)), fric_model=code, fric_kn=0.02)
        np.testing.assert_allclose(RHOG * rf * e, ref, rtol=1e-12)
