"""Accuracy-driven step control: fast motions the default step cannot resolve are detected by
the predictor error and rerun with more steps; resolved cases are left alone."""
import warnings

import pytest

import blade
from blade.solver import PREDICTOR_LIMIT

# stability-map point f0039: Ca 3.5e4, L 0.37, laid flat and turned over every half wave
FIELD = dict(Ca=34930.3, B=4.10438, KC=144.329, L=0.367341, S=0.159956, rho_ratio=1.03995)
HDPE20 = dict(Ca=36.0, B=0.15, KC=20.6, L=3.03, S=0.02, rho_ratio=0.95)


def test_field_blade_is_refined_to_the_converged_answer():
    """At the default 120 steps the turn-over of this blade is not resolved (predictor
    corrections of order 10 rad, n = 64) and le_dissipation is 2.0 % off a 1920-step reference;
    the control must find that by itself and land within 0.5 % of the reference.

    (Before solver 1.6 this test used the 50 cm field seagrass blade, Ca 6455, L 2.62, which was
    17 % off at 120 steps with the paper's projected added mass; with the default rate form that
    blade is resolved at 120 steps, 0.3 % from its 1920-step value.)"""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        coarse = blade.solve(**FIELD, n=64, accuracy_control=False).summary
        ref = blade.solve(**FIELD, n=64, steps_per_period=1920, accuracy_control=False).summary
        auto = blade.solve(**FIELD, n=64).summary
    assert coarse["predictor_error"] > 0.1            # the indicator sees the problem
    assert abs(coarse["le_dissipation"] / ref["le_dissipation"] - 1) > 0.01
    assert auto["steps_per_period"] >= 480 and auto["accuracy_refinements"] >= 1
    assert auto["predictor_error"] <= PREDICTOR_LIMIT and auto["converged"] and ref["converged"]
    assert auto["le_dissipation"] == pytest.approx(ref["le_dissipation"], rel=0.005)


def test_seagrass_blade_is_resolved_at_the_default_step():
    """The 50 cm field seagrass blade in 4 s waves: the default step is enough (predictor
    corrections below the accuracy limit, no refinement) and within 0.5 % of a 1920-step run."""
    seagrass = dict(Ca=6455.0, B=30.0, KC=240.0, L=2.62, S=0.03, rho_ratio=0.9)
    auto = blade.solve(**seagrass, n=128).summary
    ref = blade.solve(**seagrass, n=128, steps_per_period=1920, accuracy_control=False).summary
    assert auto["accuracy_refinements"] == 0 and auto["predictor_error"] < PREDICTOR_LIMIT
    assert auto["converged"] and ref["converged"]
    assert auto["le_dissipation"] == pytest.approx(ref["le_dissipation"], rel=0.005)


def test_resolved_case_is_left_alone():
    s = blade.solve(**HDPE20, n=64).summary
    assert s["steps_per_period"] == 120 and s["accuracy_refinements"] == 0
    assert s["predictor_error"] < 0.01
