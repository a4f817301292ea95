"""Steady means of a blade whose response never repeats (blade.solve(steady_means=True)) and
the batch-means error estimate behind them (blade.solver.averages)."""
import math
import warnings

import numpy as np
import pytest

import blade
from blade.solver import _kernel as K
from blade.solver.averages import LE_ERROR_FLOOR, mean_error_estimate, window_figures
from blade.solver import MEAN_ERROR_LIMIT, MEAN_MIN_CYCLES

# stability-map field point f0140 (Ca 3.9e4, KC 226): never periodic on 128-512 segments; its
# per-wave power scatters by 7 %, its per-wave tip range by 29 %. On 32 segments (grid control
# off, to keep the test cheap) it behaves alike.
F0140 = dict(Ca=38880.5, B=19.4292, KC=225.801, L=4.12557, S=0.00210363, rho_ratio=1.249,
             n=32, grid_control=False)
# f0063 on 32 segments: not periodic at the cap, periodic some 50 waves later
F0063 = dict(Ca=100497.0, B=43.0049, KC=8.88677, L=58.0039, S=0.412791, rho_ratio=1.47583,
             n=32, grid_control=False)


def _rows(power, rms=None):
    rows = np.zeros((len(power), K.NCYC))
    rows[:, K.CYC_POWER] = power
    rows[:, K.CYC_RMS] = 1.0 if rms is None else rms
    return rows


def test_mean_error_estimate_of_independent_waves_is_the_standard_error():
    """Independent per-wave power with a 10 % scatter: the estimate of the relative standard
    error of the mean over W waves is about 0.1 / sqrt(W). Over 200 seeded windows its median
    is within 15 % of that and it is within a factor 2 in 95 % of them (batch means with 10
    batches: the estimate itself scatters by about 1 / sqrt(2 x 9) = 24 %)."""
    rng = np.random.default_rng(1)
    W = 400
    est = [mean_error_estimate(_rows(1.0 + 0.1 * rng.standard_normal(W)), 1.0, 1.0)
           for _ in range(200)]
    ratio = np.array(est) / (0.1 / math.sqrt(W))
    assert abs(np.median(ratio) - 1) < 0.15
    assert np.mean((ratio > 0.5) & (ratio < 2.0)) >= 0.95


def test_mean_error_estimate_ignores_alternation_and_sees_a_drift():
    """A response that alternates from wave to wave (f0063's power: lag-1 autocorrelation
    -0.9) has a steady mean: even batches cancel it exactly. A slow drift is seen by the
    half-window term: a 2 % rise over the window gives at least a quarter of it."""
    alternating = 1.0 + 0.05 * (-1.0) ** np.arange(200)
    assert mean_error_estimate(_rows(alternating), 1.0, 1.0) < 1e-12
    drift = 1.0 + 0.02 * np.linspace(0, 1, 200)
    assert mean_error_estimate(_rows(drift), 1.0, 1.0) >= 0.02 / 4 / 1.01
    # le_rms is the root of the mean square: half the relative error of the mean square
    rms_drift = np.sqrt(drift)
    assert mean_error_estimate(_rows(np.ones(200), rms_drift), 1.0, 1.0) == pytest.approx(
        mean_error_estimate(_rows(drift), 1.0, 1.0) / 2, rel=0.02)
    assert mean_error_estimate(_rows(drift[:19]), 1.0, 1.0) == math.inf   # < 2 per batch


def test_mean_error_of_a_blade_that_removes_almost_nothing_is_absolute():
    """le_dissipation scattering about 0 (+-1e-3 per wave): its error is the standard error of
    the mean, 1e-3 / sqrt(W), relative to LE_ERROR_FLOOR, not to a mean near zero (which would
    call any scatter infinite). Over 200 seeded windows: the median within 15 % of it, 90 %
    within a factor 2 and 99 % within a factor 3 (over 20000 windows: median 1.05, 94.5 % and
    99.7 %; batch means with 10 batches scatter by ~24 %, the drift guard adds a little)."""
    rng = np.random.default_rng(2)
    W = 400
    est = np.array([mean_error_estimate(_rows(1e-3 * rng.standard_normal(W)), 1.0, 1.0)
                    for _ in range(200)])
    ratio = est / (1e-3 / math.sqrt(W) / LE_ERROR_FLOOR)
    assert abs(np.median(ratio) - 1) < 0.15
    assert np.mean((ratio > 0.5) & (ratio < 2.0)) >= 0.90
    assert np.mean((ratio > 1 / 3) & (ratio < 3.0)) >= 0.99


@pytest.fixture(scope="module")
def f0140_runs():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        steady = blade.solve(**F0140)
    steady_warnings = [str(w.message) for w in caught]
    # the same run held to a limit it cannot meet: the means of all 600 waves past the cap
    with pytest.warns(RuntimeWarning, match="no periodic state"):
        long = blade.solve(**F0140, mean_error_limit=1e-6)
    return steady, steady_warnings, long


def test_blade_that_never_repeats_converges_to_steady_means(f0140_runs):
    """f0140 reaches the cycle cap without a periodic state; it runs on until the standard
    error of its means is below MEAN_ERROR_LIMIT, and is then converged. Its figures are the
    means of the waves past the cap, and they agree with the means over 600 waves past the cap
    within three estimated standard errors (when written: 151 waves, estimate 0.33 %;
    le_dissipation and le_rms both 0.09 % from the 600-wave means, whose own estimate is
    0.13 %; the 10-wave means at the cap were 0.85 % off them)."""
    steady, messages, long = f0140_runs
    s = steady.summary
    assert s["converged"] and s["stopped_by"] == "steady_means" and s["period_multiple"] == 0
    assert s["mean_error"] <= MEAN_ERROR_LIMIT
    assert MEAN_MIN_CYCLES <= s["averaged_cycles"] < 600
    assert len(steady.cycle_metrics) == s["cycles"] > 150 + s["averaged_cycles"] - 1
    assert not any("cycle cap" in m for m in messages), messages
    # the stored wave is the last one: its time axis ends after all the waves
    assert steady.time[-1] == pytest.approx(2 * np.pi * s["cycles"], rel=1e-12)
    window = steady.cycle_metrics[-s["averaged_cycles"]:]
    f = window_figures(window)
    assert s["le_dissipation"] == pytest.approx(f["power"] / s["rigid_power"], rel=1e-12)
    assert s["le_rms"] == pytest.approx(f["force_rms"] / s["rigid_force_rms"], rel=1e-12)
    assert s["tip_excursion"] == pytest.approx(F0140["L"] * f["tip_range"] / 2, rel=1e-12)
    ls = long.summary
    assert not ls["converged"] and ls["stopped_by"] == "cycle_cap"
    assert ls["averaged_cycles"] == 600 and ls["mean_error"] > 1e-6
    # the long run is the same trajectory: its first waves past the cap are the steady run's
    n = s["averaged_cycles"]
    np.testing.assert_allclose(long.cycle_metrics[-600:][:n], window, rtol=1e-9)
    for k in ("le_dissipation", "le_rms"):
        assert abs(s[k] / ls[k] - 1) <= 3 * s["mean_error"], k


def test_run_on_that_becomes_periodic_is_a_periodic_result():
    """f0063 on 32 segments is not periodic at the cycle cap but becomes periodic while it
    runs on: the result is the periodic state, counted with all its waves, with no cycle-cap
    warning."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        r = blade.solve(**F0063)
    s = r.summary
    assert s["converged"] and s["stopped_by"] == "periodic" and s["mean_error"] is None
    assert 150 < s["cycles"] < 150 + 600
    assert not any("cycle cap" in str(w.message) for w in caught)
    # the periodic state itself: the last wave repeats the one before to the tolerance
    last, before = r.cycle_metrics[-1], r.cycle_metrics[-2]
    assert abs(last[K.CYC_RMS] / before[K.CYC_RMS] - 1) < 1e-4


def test_steady_means_can_be_turned_off():
    with pytest.warns(RuntimeWarning, match="cycle cap"):
        r = blade.solve(**F0140, steady_means=False)
    assert not r.summary["converged"] and r.summary["averaged_cycles"] == 10
    assert r.summary["cycles"] == 150 and r.summary["mean_error"] is None


def test_failed_run_on_keeps_the_cap_means_and_says_so(fail_runs_where):
    """The first run past the cap fails: the result is the cycle cap's, its 10-wave means,
    flagged, with a warning that says why."""
    fail_runs_where(lambda k: k["max_cycles"] == MEAN_MIN_CYCLES)
    with pytest.warns(RuntimeWarning) as caught:
        s = blade.solve(**F0140).summary
    messages = [str(w.message) for w in caught]
    assert any(m.startswith("blade solver hit the cycle cap") for m in messages)
    assert any("no steady means past the cycle cap (a failure" in m for m in messages)
    assert not s["converged"] and s["stopped_by"] == "cycle_cap"
    assert s["averaged_cycles"] == 10 and s["cycles"] == 150 and s["mean_error"] is None


def test_run_on_that_fails_later_keeps_the_means_so_far(fail_runs_where):
    """A later run past the cap fails: the means of the waves run so far are reported,
    flagged, with their estimate and a warning."""
    # the runs past the cap continue the last one exactly as given; the first asks for
    # MEAN_MIN_CYCLES waves and succeeds, the next (however many waves the estimate asks for:
    # that depends on this never-periodic blade's trajectory to the last bit) fails
    continuations = []

    def second_continuation(k):
        if k["warm_levels"] is None or not k["as_given"]:
            return False
        continuations.append(k["max_cycles"])
        return len(continuations) > 1

    fail_runs_where(second_continuation)
    with pytest.warns(RuntimeWarning, match="stopped by a failure"):
        s = blade.solve(**F0140).summary
    assert not s["converged"] and s["stopped_by"] == "cycle_cap"
    assert continuations[0] == MEAN_MIN_CYCLES and len(continuations) == 2
    assert s["averaged_cycles"] == MEAN_MIN_CYCLES and s["cycles"] == 150 + MEAN_MIN_CYCLES
    assert math.isfinite(s["mean_error"]) and s["mean_error"] > MEAN_ERROR_LIMIT
