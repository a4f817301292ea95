"""Accuracy-driven step control: fast motions the default step cannot resolve are detected by
the predictor error and rerun with more steps; resolved cases are left alone."""
import warnings

import pytest

import blade

FIELD = dict(Ca=6455.0, B=30.0, KC=240.0, L=2.62, S=0.03, rho_ratio=0.9)   # 50 cm seagrass, 4 s
HDPE20 = dict(Ca=36.0, B=0.15, KC=20.6, L=3.03, S=0.02, rho_ratio=0.95)


def test_field_blade_is_refined_to_the_converged_answer():
    """At the default 120 steps this blade is ~17 % off (docs/performance.md); the control must
    find that by itself and land within 1 % of a 1920-step reference. (n = 128: at n = 64 this
    blade has no periodic state -- the runs hit the cycle cap with scattered l_e.)"""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        coarse = blade.solve(**FIELD, n=128, accuracy_control=False).summary
        ref = blade.solve(**FIELD, n=128, steps_per_period=1920, accuracy_control=False,
                           max_cycles=200).summary
        # this blade settles slowly: 67-81 waves at 960 steps, depending on round-off (inside
        # the default cap of 150)
        auto = blade.solve(**FIELD, n=128).summary
    assert coarse["predictor_error"] > 0.1            # the indicator sees the problem
    assert abs(coarse["le_dissipation"] / ref["le_dissipation"] - 1) > 0.05
    assert auto["steps_per_period"] >= 480 and auto["accuracy_refinements"] >= 1
    assert auto["predictor_error"] <= 0.1 and auto["converged"] and ref["converged"]
    assert auto["le_dissipation"] == pytest.approx(ref["le_dissipation"], rel=0.01)


def test_resolved_case_is_left_alone():
    s = blade.solve(**HDPE20, n=64).summary
    assert s["steps_per_period"] == 120 and s["accuracy_refinements"] == 0
    assert s["predictor_error"] < 0.01
