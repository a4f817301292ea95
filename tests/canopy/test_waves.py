"""Spectra and moments (canopy.waves)."""
import math

from pathlib import Path

import numpy as np
import pytest

from canopy import waves as W


@pytest.mark.parametrize("maker", ["jonswap", "pm", "tma"])
def test_constructed_spectra_have_requested_hs_and_peak(maker):
    f = W.frequency_grid(0.2, 3.0, 96)
    if maker == "jonswap":
        s = W.jonswap_spectrum(f, 0.3, 2.0, gamma=3.3)
    elif maker == "pm":
        s = W.pierson_moskowitz_spectrum(f, 0.3, 2.0)
    else:
        s = W.tma_spectrum(f, 0.3, 2.0, depth=1.0)
    assert s.hs == pytest.approx(0.3, rel=1e-12)
    # parabolic peak within a few per cent of the requested Tp on a 96-point log grid
    # (TMA's depth factor moves the peak slightly)
    assert s.tp == pytest.approx(2.0, rel=0.03)


def test_jonswap_shape_is_wavespectras():
    from wavespectra.construct.frequency import jonswap
    f = W.frequency_grid(0.3, 3.0, 40)
    s = W.jonswap_spectrum(f, 0.1, 1.5, gamma=2.0)
    ref = jonswap(f, fp=1 / 1.5, gamma=2.0).values
    ratio = s.efth / ref
    np.testing.assert_allclose(ratio, ratio[0], rtol=1e-12)


def test_pierson_moskowitz_and_tma_shapes_are_wavespectras():
    # the shapes are evaluated here (importing wavespectra costs the command line a second):
    # the same formulas as wavespectra's, TMA with the exact dispersion relation where
    # wavespectra takes the Chen & Thomson approximation
    from wavespectra.construct.frequency import pierson_moskowitz, tma
    f = W.frequency_grid(0.2, 3.0, 60)
    pm = W.pierson_moskowitz_spectrum(f, 0.3, 2.0).efth / pierson_moskowitz(f, fp=0.5).values
    np.testing.assert_allclose(pm, pm[0], rtol=1e-12)
    for depth in (0.3, 1.0, 5.0):
        ours = W.tma_spectrum(f, 0.3, 2.0, depth).efth
        ref = tma(f, fp=0.5, dep=depth).values
        ref = ref / np.sum(W.frequency_weights(f) * ref) * (0.3 / 4) ** 2
        np.testing.assert_allclose(ours, ref, rtol=2e-3)


def test_kitaigorodskii_factor_limits():
    # deep water: phi -> 1; shallow water: phi -> (kh)^2 / 2 (Bouws et al. 1985, omega_h < 1:
    # phi = omega_h^2 / 2 with omega_h = 2 pi f sqrt(h / g))
    assert W.kitaigorodskii_factor(2.0, 50.0) == pytest.approx(1.0, abs=1e-12)
    f, h = 0.01, 0.5
    omega_h = 2 * math.pi * f * math.sqrt(h / 9.80665)
    assert W.kitaigorodskii_factor(f, h) == pytest.approx(omega_h**2 / 2, rel=1e-3)


def test_constructing_a_spectrum_imports_no_wavespectra():
    import subprocess
    import sys
    code = ("import sys; from canopy import waves as W; "
            "W.tma_spectrum(W.frequency_grid(0.2, 3.0, 20), 0.1, 1.5, 1.0); "
            "W.jonswap_spectrum(W.frequency_grid(0.2, 3.0, 20), 0.1, 1.5); "
            "print('wavespectra' in sys.modules)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       cwd=str(Path(__file__).resolve().parents[2]), timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "False"


def test_reading_a_spectrum_file_leaves_logging_alone(tmp_path):
    # importing wavespectra runs logging.basicConfig(level="INFO") (then every library's INFO
    # lines reach the terminal); the reader puts the root logger back. In a fresh process:
    # under pytest the root logger has handlers already and basicConfig would do nothing
    import subprocess
    import sys
    ds = _directional_spectrum()
    nc = tmp_path / "bc.nc"
    ds.to_netcdf(nc, engine="h5netcdf")
    code = ("import logging, sys; from canopy import waves as W; "
            f"W.read_spectrum({str(nc)!r}); r = logging.getLogger(); "
            "print(r.level, len(r.handlers))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       cwd=str(Path(__file__).resolve().parents[2]), timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == [str(30), "0"]     # WARNING, no handler


def test_moments_on_analytic_spectrum():
    # E(f) = f on [1, 2]: m0 = 3/2, m1 = 7/3, m2 = 15/4; trapezoid exact for m0, O(df^2) else
    f = np.linspace(1.0, 2.0, 2001)
    e = f.copy()
    assert W.spectral_moment(e, f, 0) == pytest.approx(1.5, rel=1e-12)
    assert W.mean_period_tm01(e, f) == pytest.approx(1.5 / (7 / 3), rel=1e-6)
    assert W.mean_period_tm02(e, f) == pytest.approx(math.sqrt(1.5 / 3.75), rel=1e-6)
    assert W.significant_wave_height(e, f) == pytest.approx(4 * math.sqrt(1.5), rel=1e-12)
    assert W.rms_wave_height(e, f) == pytest.approx(math.sqrt(12.0), rel=1e-12)


def test_peak_period_parabolic_refinement():
    f = np.geomspace(0.1, 1.0, 30)          # grid ratio 1.083: the discrete peak is off by <= 4 %
    fp = 0.3131
    e = np.exp(-((np.log(f) - np.log(fp)) ** 2) / 0.02)
    err_refined = abs(W.peak_period(e, f) * fp - 1)
    err_discrete = abs(fp / f[np.argmax(e)] - 1)
    assert err_refined < 5e-3
    assert err_refined < err_discrete / 4


def test_bad_spectrum_inputs():
    f = W.frequency_grid(0.3, 3.0, 20)
    with pytest.raises(ValueError, match="outside the frequency grid"):
        W.jonswap_spectrum(f, 0.1, 10.0)
    with pytest.raises(ValueError, match="gamma"):
        W.jonswap_spectrum(f, 0.1, 1.5, gamma=0.5)
    with pytest.raises(ValueError, match="negative"):
        W.Spectrum(f, -np.ones_like(f))
    with pytest.raises(ValueError, match="NaN"):
        W.Spectrum(f, np.full_like(f, np.nan))


def _directional_spectrum():
    import xarray as xr
    from wavespectra.construct.direction import cartwright
    from wavespectra.construct.frequency import jonswap
    f = np.geomspace(0.05, 0.5, 30)
    d = np.arange(0.0, 360.0, 15.0)
    ef = jonswap(f, fp=0.1, hs=1.5)
    D = cartwright(xr.DataArray(d, dims="dir", coords={"dir": d}), dm=270, dspr=30)
    e2 = (ef * D).rename("efth")
    return e2.expand_dims(time=[np.datetime64("2020-01-01")]).to_dataset(name="efth")


def test_read_swan_and_netcdf_spectra(tmp_path):
    ds = _directional_spectrum()
    swan = tmp_path / "bc.spec"
    ds.spec.to_swan(str(swan))
    nc = tmp_path / "bc.nc"
    ds.to_netcdf(nc, engine="h5netcdf")
    for path, fmt in ((swan, "swan"), (nc, "netcdf")):
        s = W.read_spectrum(path)
        assert s.meta["format"] == fmt
        # direction-integrated: Hs of the 2-D spectrum (SWAN ASCII keeps ~4 significant digits)
        assert s.hs == pytest.approx(1.5, rel=3e-3)
        assert s.tp == pytest.approx(10.0, rel=0.03)
    # onto a computational grid
    f = W.frequency_grid(0.06, 0.45, 50)
    s = W.read_spectrum(nc, freq=f)
    np.testing.assert_array_equal(s.freq, f)
    with pytest.raises(ValueError, match="time index"):
        W.read_spectrum(nc, time=3)


# --------------------------------------------------------------------------------------------
# references independent of the module's own quadrature and shapes
# --------------------------------------------------------------------------------------------
def _wavenumber_brentq(f, h, g=9.81):
    """Linear dispersion solved here with brentq (independent of blade.wavetheory)."""
    from scipy.optimize import brentq
    out = []
    for fi in np.atleast_1d(f):
        s2 = (2 * math.pi * fi) ** 2
        out.append(brentq(lambda k: g * k * math.tanh(k * h) - s2, 1e-12, 1e5, xtol=1e-15,
                          rtol=1e-15))
    return np.array(out)


def test_frequency_weights_integrate_linear_functions_exactly_on_any_grid():
    """The trapezoid rule is exact for straight lines: sum w_i (a + b f_i) equals
    a (f1 - f0) + b (f1^2 - f0^2) / 2 whatever the spacing; a single frequency weighs 1."""
    rng = np.random.default_rng(4)
    f = np.sort(rng.uniform(0.1, 3.0, 17))
    w = W.frequency_weights(f)
    assert np.sum(w) == pytest.approx(f[-1] - f[0], rel=1e-14)
    assert np.sum(w * (2.0 + 3.0 * f)) == pytest.approx(
        2.0 * (f[-1] - f[0]) + 1.5 * (f[-1] ** 2 - f[0] ** 2), rel=1e-13)
    # end cells are half cells: the first weight is half the first spacing
    assert w[0] == pytest.approx(0.5 * (f[1] - f[0]), rel=1e-14)
    assert w[-1] == pytest.approx(0.5 * (f[-1] - f[-2]), rel=1e-14)
    assert W.frequency_weights([0.5]).tolist() == [1.0]
    with pytest.raises(ValueError, match="increasing"):
        W.frequency_weights([0.3, 0.2, 0.4])
    with pytest.raises(ValueError, match="non-empty"):
        W.frequency_weights([])


def test_pierson_moskowitz_level_is_the_closed_form():
    """PM in Hs form, E(f) = 5/16 Hs^2 fp^4 f^-5 exp(-5/4 (fp/f)^4), integrates to Hs^2/16
    exactly over (0, inf); on [0.4 fp, 12 fp] the grid misses 7e-5 of it (mostly the f^-5 tail),
    so the spectrum scaled to Hs on a dense grid is the closed form to 1e-4, not just in shape."""
    hs, tp = 0.3, 2.0
    fp = 1 / tp
    f = np.geomspace(0.4 * fp, 12 * fp, 3000)
    s = W.pierson_moskowitz_spectrum(f, hs, tp)
    closed = 5 / 16 * hs**2 * fp**4 * f**-5 * np.exp(-1.25 * (fp / f) ** 4)
    np.testing.assert_allclose(s.efth, closed, rtol=2e-4)


@pytest.mark.parametrize("maker", ["jonswap", "pm", "tma"])
def test_constructed_spectra_hs_by_an_independent_quadrature(maker):
    """The requested Hs measured with Simpson's rule (scipy) on the spectrum's own points,
    not with the trapezoid weights the spectrum was scaled with: the two quadratures agree to
    the discretisation error of the dense grid."""
    from scipy.integrate import simpson
    f = W.frequency_grid(0.2, 4.0, 801, "linear")
    s = {"jonswap": lambda: W.jonswap_spectrum(f, 0.3, 2.0, gamma=3.3),
         "pm": lambda: W.pierson_moskowitz_spectrum(f, 0.3, 2.0),
         "tma": lambda: W.tma_spectrum(f, 0.3, 2.0, depth=1.0)}[maker]()
    assert 4 * math.sqrt(simpson(s.efth, x=f)) == pytest.approx(0.3, rel=1e-4)
    assert 4 * math.sqrt(np.trapezoid(s.efth, f)) == pytest.approx(0.3, rel=1e-12)


@pytest.mark.parametrize("depth", [0.3, 1.0, 3.0])
def test_tma_is_jonswap_times_the_kitaigorodskii_depth_factor(depth):
    """Bouws et al. (1985): E_TMA(f) = E_JONSWAP(f) phi(f, h) with the Kitaigorodskii factor
    phi = tanh^2(kh) / (1 + 2kh / sinh 2kh) (k from the exact dispersion relation here). Both
    scaled to the same Hs, their ratio is phi up to one constant (wavespectra takes k from the
    Hunt-type approximation of Chen & Thomson, good to ~1e-3)."""
    f = W.frequency_grid(0.2, 3.0, 64)
    tma = W.tma_spectrum(f, 0.2, 2.0, depth=depth)
    jon = W.jonswap_spectrum(f, 0.2, 2.0)
    k = _wavenumber_brentq(f, depth)
    kh = k * depth
    phi = np.tanh(kh) ** 2 / (1 + 2 * kh / np.sinh(2 * kh))
    ratio = tma.efth / jon.efth / phi
    np.testing.assert_allclose(ratio, ratio[0], rtol=5e-3)
    assert np.ptp(phi) > 0.3          # the factor does vary over the band at these depths


def test_tma_in_deep_water_is_jonswap():
    # kh >= 12.9 over the band: phi = 1 to 1e-10
    f = W.frequency_grid(0.8, 3.0, 40)
    np.testing.assert_allclose(W.tma_spectrum(f, 0.1, 1 / 1.1, depth=5.0).efth,
                               W.jonswap_spectrum(f, 0.1, 1 / 1.1).efth, rtol=1e-9)
    with pytest.raises(ValueError, match="depth"):
        W.tma_spectrum(f, 0.1, 1 / 1.1, depth=-1.0)


def test_peak_period_is_exact_for_a_parabola_in_log_frequency():
    """The refinement fits a parabola in ln f through the largest value and its neighbours:
    on data that is such a parabola near the peak the vertex, hence Tp, is exact, for a peak
    anywhere between grid points (not only at a node). At an end of the grid, the end's period."""
    f = np.geomspace(0.2, 2.0, 25)
    for fp in (0.4123, 0.5, 0.77, 1.31):
        e = np.maximum(1.0 - 3.0 * (np.log(f) - np.log(fp)) ** 2, 0.0)
        assert W.peak_period(e, f) == pytest.approx(1 / fp, rel=1e-12)
    rising = f.copy()
    assert W.peak_period(rising, f) == pytest.approx(1 / f[-1], rel=1e-14)
    assert W.peak_period(rising[::-1], f) == pytest.approx(1 / f[0], rel=1e-14)
    # along an axis: one Tp per row
    two = np.stack([np.maximum(1.0 - 3.0 * (np.log(f) - np.log(fp)) ** 2, 0.0)
                    for fp in (0.4123, 0.77)])
    np.testing.assert_allclose(W.peak_period(two, f), [1 / 0.4123, 1 / 0.77], rtol=1e-12)
    np.testing.assert_allclose(W.peak_period(two.T, f, axis=0), [1 / 0.4123, 1 / 0.77],
                               rtol=1e-12)


def test_moments_along_an_axis_and_higher_orders():
    """m_n on a 2-D array along either axis; E = f on [1, 2]: m1 = 7/3 and m2 = 15/4 to the
    trapezoid's O(df^2) (1/12 df^2 f'' terms: 2e-7 at df = 5e-4)."""
    f = np.linspace(1.0, 2.0, 2001)
    e = np.stack([f, 2 * f])
    np.testing.assert_allclose(W.spectral_moment(e, f, 1), [7 / 3, 14 / 3], rtol=1e-6)
    np.testing.assert_allclose(W.spectral_moment(e.T, f, 2, axis=0), [3.75, 7.5], rtol=1e-6)
    with pytest.raises(ValueError, match="zero variance"):
        W.mean_period_tm01(np.zeros_like(f), f)
    with pytest.raises(ValueError, match="zero variance"):
        W.mean_period_tm02(np.zeros_like(f), f)


def test_frequency_grids_and_default_band():
    g = W.frequency_grid(0.1, 1.0, 10)
    assert g.size == 10 and g[0] == pytest.approx(0.1) and g[-1] == pytest.approx(1.0)
    np.testing.assert_allclose(g[1:] / g[:-1], 10 ** (1 / 9), rtol=1e-12)     # log: constant ratio
    lin = W.frequency_grid(0.1, 1.0, 10, "linear")
    np.testing.assert_allclose(np.diff(lin), 0.1, rtol=1e-12)
    for args, match in (((0.0, 1.0, 10), "fmin"), ((0.5, 0.5, 10), "fmax"),
                        ((0.1, 1.0, 2), "at least 3"), ((0.1, 1.0, 10, "cubic"), "spacing")):
        with pytest.raises(ValueError, match=match):
            W.frequency_grid(*args)
    band = W.default_frequency_range(2.0)
    assert band == {"min": 0.25, "max": 2.5, "count": 48, "spacing": "log"}


def test_monochromatic_waves_and_spectrum_checks():
    m = W.Monochromatic(0.2, 4.0)
    assert m.frequency == 0.25 and m.variance == pytest.approx(0.2**2 / 8, rel=1e-15)
    for h, t in ((0.0, 2.0), (0.1, -1.0), (math.nan, 2.0), (0.1, math.inf)):
        with pytest.raises(ValueError, match="must be a finite number > 0"):
            W.Monochromatic(h, t)
    f = W.frequency_grid(0.3, 3.0, 20)
    with pytest.raises(ValueError, match="at least 3"):
        W.Spectrum(f[:2], np.ones(2))
    with pytest.raises(ValueError, match="20 frequencies"):
        W.Spectrum(f, np.ones(19))
    with pytest.raises(ValueError, match="increasing"):
        W.Spectrum(f[::-1], np.ones(20))
    with pytest.raises(ValueError, match="no energy"):
        W.Spectrum(f, np.zeros(20))
    s = W.Spectrum(f, np.where(np.arange(20) == 7, 1.0, 0.0))
    assert s.hs == pytest.approx(4 * math.sqrt(0.5 * (f[8] - f[6])), rel=1e-14)
    np.testing.assert_array_equal(s.weights, W.frequency_weights(f))
    with pytest.raises(ValueError, match="hs"):
        W.jonswap_spectrum(f, 0.0, 1.5)


def test_spectrum_format_from_suffix():
    for name, fmt in (("a.spec", "swan"), ("b.SP1", "swan"), ("c.sp2", "swan"),
                      ("d.swn", "swan"), ("e.nc", "netcdf"), ("f.nc4", "netcdf"),
                      ("g.netcdf", "netcdf"), ("h.txt", None)):
        assert W.guess_spectrum_format(name) == fmt, name


# --------------------------------------------------------------------------------------------
# edges of the inputs (each check at its limit)
# --------------------------------------------------------------------------------------------
def test_peak_period_next_to_the_ends_and_on_three_points():
    """The refinement needs a neighbour on each side: a peak at the second or the last-but-one
    point is still refined (exact for a parabola in ln f), on a grid of only three points too;
    (The first maximum is never level with its lower neighbour, so the parabola always has a
    vertex for an inner peak; the guard against a degenerate one only sees the end points.)"""
    f = np.geomspace(0.2, 2.0, 25)
    for i in (1, f.size - 2):
        fp = f[i] * 1.02
        e = np.maximum(1.0 - 3.0 * (np.log(f) - np.log(fp)) ** 2, 0.0)
        assert np.argmax(e) == i
        assert W.peak_period(e, f) == pytest.approx(1 / fp, rel=1e-12)
    f3 = np.array([0.4, 0.5, 0.6])
    fp = 0.52
    e3 = 1.0 - 3.0 * (np.log(f3) - np.log(fp)) ** 2
    assert W.peak_period(e3, f3) == pytest.approx(1 / fp, rel=1e-12)
    # on a peak that is no parabola the three points matter: the maximum and its two
    # neighbours, the vertex of numpy's polyfit through them
    for i in (1, 7, f.size - 2):
        e = np.exp(-((np.log(f) - np.log(f[i] * 1.03)) ** 2) / 0.01)
        assert np.argmax(e) == i
        a, b, _ = np.polyfit(np.log(f[i - 1:i + 2]), e[i - 1:i + 2], 2)
        assert W.peak_period(e, f) == pytest.approx(np.exp(b / (2 * a)), rel=1e-10)


def test_mean_periods_do_not_depend_on_the_level_of_the_spectrum():
    """Tm01, Tm02 are ratios of moments: scaling E by 1e-6 leaves them (a spectrum of small
    moments is no zero-variance spectrum); one row of zeros among others is an error."""
    f = np.linspace(1.0, 2.0, 201)
    e = f**-3
    for fn in (W.mean_period_tm01, W.mean_period_tm02):
        assert fn(1e-6 * e, f) == pytest.approx(fn(e, f), rel=1e-12)
        with pytest.raises(ValueError, match="zero variance"):
            fn(np.stack([e, 0 * e]), f)


def test_grids_and_spectra_at_their_size_limits():
    assert W.frequency_grid(0.1, 1.0, 3).size == 3
    f3 = np.array([0.4, 0.5, 0.6])
    assert W.Spectrum(f3, np.ones(3)).hs == pytest.approx(4 * np.sqrt(0.2), rel=1e-14)
    with pytest.raises(ValueError, match="increasing"):
        W.frequency_weights([0.2, 0.2, 0.3])       # a repeated frequency


@pytest.mark.parametrize("freq,efth,match", [
    ([0.2, np.nan, 0.4], [1, 1, 1], "finite"), ([0.0, 0.2, 0.4], [1, 1, 1], "> 0 Hz"),
    ([0.2, 0.2, 0.4], [1, 1, 1], "increasing"), ([0.2, 0.3, np.inf], [1, 1, 1], "finite"),
    ([0.2, 0.3, 0.4], [1, np.nan, 1], "NaN"),
    ([0.2, 0.3, 0.4], [1, np.inf, 1], "NaN"), ([0.2, 0.3, 0.4], [1, -1e-9, 1], "negative"),
])
def test_one_bad_entry_makes_a_spectrum_invalid(freq, efth, match):
    with pytest.raises(ValueError, match=match):
        W.Spectrum(np.array(freq, float), np.array(efth, float))


def test_spectra_are_immutable():
    import dataclasses
    s = W.jonswap_spectrum(W.frequency_grid(0.3, 3.0, 20), 0.1, 1.5)
    for obj, name, value in ((s, "source", "x"), (W.Monochromatic(0.1, 2.0), "height", 1.0)):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(obj, name, value)


def test_the_peak_frequency_must_lie_strictly_inside_the_grid():
    f = np.array([0.3, 0.4, 2.8, 3.0])
    for fp in (0.31, 0.35, 2.9, 2.99):              # between the end points and their neighbours
        s = W.jonswap_spectrum(f, 0.1, 1 / fp)
        assert s.meta["tp"] == 1 / fp
    for fp in (0.3, 3.0, 0.29, 3.1):
        with pytest.raises(ValueError, match="outside the frequency grid"):
            W.jonswap_spectrum(f, 0.1, 1 / fp)


def test_jonswap_with_gamma_one_is_pierson_moskowitz():
    """gamma = 1 (no peak enhancement) is the Pierson-Moskowitz shape (Hasselmann et al. 1973);
    any gamma >= 1 is accepted, below 1 not."""
    f = W.frequency_grid(0.3, 3.0, 40)
    np.testing.assert_allclose(W.jonswap_spectrum(f, 0.1, 1.5, gamma=1.0).efth,
                               W.pierson_moskowitz_spectrum(f, 0.1, 1.5).efth, rtol=1e-12)
    assert W.jonswap_spectrum(f, 0.1, 1.5, gamma=1.5).hs == pytest.approx(0.1, rel=1e-12)
    with pytest.raises(ValueError, match="gamma"):
        W.jonswap_spectrum(f, 0.1, 1.5, gamma=0.999)
    with pytest.raises(ValueError, match="depth"):
        W.tma_spectrum(f, 0.1, 1.5, depth=0.0)


def test_a_shape_with_no_energy_on_the_grid_is_refused():
    """Beyond 1e70 Hz the f^-5 tail underflows and below 0.1 fp the exponential does: nothing
    left to scale to Hs."""
    with pytest.raises(ValueError, match="no energy on the frequency grid"):
        W.jonswap_spectrum(np.array([0.1, 1e70, 2e70]), 0.1, 1.0)


def test_read_spectrum_takes_the_first_site_unless_told(tmp_path):
    import xarray as xr
    from wavespectra.construct.frequency import jonswap
    f = np.geomspace(0.05, 0.5, 30)
    e = xr.concat([jonswap(f, fp=0.1, hs=1.0), jonswap(f, fp=0.1, hs=3.0)], dim="site")
    e.rename("efth").to_dataset().to_netcdf(tmp_path / "sites.nc", engine="h5netcdf")
    assert W.read_spectrum(tmp_path / "sites.nc").hs == pytest.approx(1.0, rel=1e-3)
    assert W.read_spectrum(tmp_path / "sites.nc", site=1).hs == pytest.approx(3.0, rel=1e-3)


def _two_time_spectrum(path, extra_dim=None):
    import xarray as xr
    from wavespectra.construct.frequency import jonswap
    f = np.geomspace(0.05, 0.5, 30)
    e = xr.concat([jonswap(f, fp=0.1, hs=1.0), jonswap(f, fp=0.1, hs=2.0)], dim="time")
    e = e.assign_coords(time=[np.datetime64("2020-01-01"), np.datetime64("2020-01-02")])
    if extra_dim:
        e = xr.concat([e, e], dim=extra_dim)
    e.rename("efth").to_dataset().to_netcdf(path, engine="h5netcdf")
    return path


def test_read_spectrum_records_formats_and_grid(tmp_path):
    """The first record by default, negative indices from the end, an index beyond either end
    refused; a missing file and an unknown format are errors; onto a wider grid the spectrum is
    zero outside the file's frequencies; a dimension that cannot be reduced is named."""
    nc = _two_time_spectrum(tmp_path / "two.nc")
    assert W.read_spectrum(nc).hs == pytest.approx(1.0, rel=1e-3)
    assert W.read_spectrum(nc, time=1).hs == pytest.approx(2.0, rel=1e-3)
    assert W.read_spectrum(nc, time=-2).hs == pytest.approx(1.0, rel=1e-3)
    for bad in (2, -3):
        with pytest.raises(ValueError, match="time index"):
            W.read_spectrum(nc, time=bad)
    with pytest.raises(FileNotFoundError, match="does not exist"):
        W.read_spectrum(tmp_path / "none.nc")
    with pytest.raises(ValueError, match="format = 'grib'"):
        W.read_spectrum(nc, format="grib")
    wide = W.read_spectrum(nc, freq=W.frequency_grid(0.02, 0.8, 60))
    outside = (wide.freq < 0.05) | (wide.freq > 0.5)
    assert outside.sum() > 10 and not np.any(wide.efth[outside])
    bad = _two_time_spectrum(tmp_path / "lat.nc", extra_dim="lat")
    with pytest.raises(ValueError, match=r"cannot reduce dimensions \['lat'\]"):
        W.read_spectrum(bad)


def test_jonswap_shape_at_unit_alpha_and_its_published_defaults():
    """``jonswap_shape`` is the JONSWAP spectrum at alpha = 1, level included: wavespectra's
    ``jonswap`` with alpha = 1 (not rescaled to an Hs), and by default the mean JONSWAP
    parameters of Hasselmann et al. (1973), gamma 3.3, sigma_a 0.07, sigma_b 0.09."""
    from blade.constants import GRAVITY
    from wavespectra.construct.frequency import jonswap
    fp = 1 / 1.5
    f = np.sort(np.append(W.frequency_grid(0.3, 3.0, 41), fp))     # the peak itself too
    g_ratio = (GRAVITY / 9.80665) ** 2             # wavespectra: scipy.constants.g = 9.80665
    np.testing.assert_allclose(W.jonswap_shape(f, fp),
                               g_ratio * jonswap(f, fp=fp, alpha=1.0).values, rtol=1e-12)
    np.testing.assert_allclose(W.jonswap_shape(f, fp, 2.0, 0.1, 0.2),
                               g_ratio * jonswap(f, fp=fp, alpha=1.0, gamma=2.0, sigma_a=0.1,
                                                 sigma_b=0.2).values, rtol=1e-12)


@pytest.mark.parametrize("depth", [0.0, -1.0, math.nan, math.inf])
def test_tma_refuses_a_depth_that_is_not_positive_and_finite(depth):
    with pytest.raises(ValueError, match=r"depth = .* m: must be > 0"):
        W.tma_spectrum(W.frequency_grid(0.2, 3.0, 20), 0.1, 1.5, depth)


def test_peak_period_is_the_vertex_of_the_parabola_through_the_maximum_and_its_neighbours():
    """Documented rule of peak_period, the vertex found with numpy.polyfit: a Gaussian peak in
    ln f next to the low end of the grid (a parabola through other points would put it
    elsewhere); at an end of the grid the grid frequency, also on a grid of three."""
    f = np.geomspace(0.1, 1.0, 8)
    lf = np.log(f)
    e = np.exp(-((lf - (lf[1] + 0.3 * (lf[2] - lf[1]))) / 0.4) ** 2)
    assert int(np.argmax(e)) == 1
    a, b, _ = np.polyfit(lf[0:3], e[0:3], 2)
    assert W.peak_period(e, f) == pytest.approx(math.exp(b / (2 * a)), rel=1e-12)
    f3 = np.array([0.2, 0.3, 0.5])
    assert W.peak_period(np.array([1.0, 2.0, 3.0]), f3) == pytest.approx(2.0, rel=1e-15)
    assert W.peak_period(np.array([3.0, 2.0, 1.0]), f3) == pytest.approx(5.0, rel=1e-15)


def test_the_spectrum_readers_lift_the_command_lines_dask_mark(monkeypatch):
    """canopy.cli hides dask from xarray with ``sys.modules["dask"] = None``; a spectrum reader
    may need dask, so importing wavespectra through canopy removes the mark."""
    import sys

    monkeypatch.setitem(sys.modules, "dask", None)
    W.import_wavespectra()
    assert sys.modules.get("dask", "absent") is not None
