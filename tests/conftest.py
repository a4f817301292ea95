"""Shared test helpers."""
import pytest

try:
    from hypothesis import settings
except ImportError:  # the property tests need it (the "test" extra); the others do not
    pass
else:
    #: for benchmarks/mutation_score.py (``--hypothesis-profile=mutation``): no example database
    #: and derandomized, so that a mutant's outcome does not depend on the mutants run before it
    settings.register_profile("mutation", database=None, derandomize=True)


@pytest.fixture
def fail_runs_where(monkeypatch):
    """``fail_runs_where(fails)`` makes every run of the solver whose settings satisfy ``fails``
    raise a stand-in DivergenceError, for the tests of what a control keeps when a run fails.

    ``fails`` is a predicate on the run's :class:`blade.solver.march.GridRun` settings as a dict
    (``n``, ``steps_per_period``, ``max_steps``, ``max_cycles``, ``warm_levels``,
    ``as_given``, ``max_seconds``); every run of a solve goes through
    :func:`blade.solver.march.solve_on_grid`, the seam the controls share."""
    from dataclasses import fields

    from blade.solver import DivergenceError, march
    real = march.solve_on_grid

    def install(fails):
        def stand_in(problem, run):
            if fails({f.name: getattr(run, f.name) for f in fields(run)}):
                raise DivergenceError("stand-in failure", time=0.0, cycle=1, params={})
            return real(problem, run)
        monkeypatch.setattr(march, "solve_on_grid", stand_in)
    return install


@pytest.fixture
def incident():
    """``incident(plan)`` -> ``(E, nodes)``: the offshore waves at every node of a flat-bed
    plan, shape (nx, nf), before any dissipation, and all node indices (for the
    canopy.elements functions that take the local wave field)."""
    import numpy as np

    def waves_everywhere(plan):
        E = np.array([plan.waves.variance]) if plan.monochromatic else plan.waves.efth
        return np.broadcast_to(E, (plan.x.size, E.size)).copy(), np.arange(plan.x.size)

    return waves_everywhere
