"""Shared test helpers."""
import pytest


@pytest.fixture
def fail_runs_where(monkeypatch):
    """``fail_runs_where(fails)`` makes every run of the solver's controls whose settings
    satisfy ``fails`` (a predicate on the keyword arguments of ``blade.solver._solve_on_grid``)
    raise a stand-in DivergenceError, for the tests of what a control keeps when a run fails."""
    import blade.solver as S
    real = S._solve_on_grid

    def install(fails):
        def stand_in(*a, **k):
            if fails(k):
                raise S.DivergenceError("stand-in failure", time=0.0, cycle=1, params={})
            return real(*a, **k)
        monkeypatch.setattr(S, "_solve_on_grid", stand_in)
    return install
