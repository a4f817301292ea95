"""Scene tables (blade.tables.scene): interpolation against direct solves, the cache and its key,
and the element's own coefficient laws."""
import json
import math
import warnings
from dataclasses import asdict, fields, replace

import numpy as np
import pytest

import blade
from blade import coefficients as C
from blade.tables import BladeProperties, build_scene_table
from blade.tables.scene import solve_element

#: a 30 cm seagrass-like blade: Ca ~ 20-700 over U = 0.05-0.3 m/s, quick to solve
BLADE = BladeProperties(length=0.3, width=0.008, thickness=0.0004, density=800.0,
                        flexural_rigidity=1e9 * 0.008 * 0.0004 ** 3 / 12, clearance=0.02)


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("CANOPY_WAVES_CACHE", str(tmp_path))
    return tmp_path / "scene"


def direct(props, U, T):
    _, _, vals, status, _ = solve_element((asdict(props), U * T / props.width, T, {}))
    return vals[0], status


def test_interpolation_is_within_half_a_percent_of_direct_solves(cache):
    """At random points between the nodes (not the check points the build used), the table
    agrees with a direct solve of the same element to the table's tolerance."""
    U = np.geomspace(0.05, 0.3, 12)
    tab = build_scene_table(BLADE, U, 2.5, progress=False)
    npts, worst, _ = tab.check_summary()
    assert npts >= 5 and worst <= 0.005
    rng = np.random.default_rng(7)
    for u in np.exp(rng.uniform(np.log(0.05), np.log(0.3), 6)):
        ref, status = direct(BLADE, u, 2.5)
        got, outside = tab.lookup(u, 2.5)
        assert status == 0 and not outside
        assert float(got) == pytest.approx(ref, rel=0.005)


def test_two_periods_interpolate_in_between(cache):
    """Conditions over a range of periods (rows of constant T): a point at a period between the
    rows, and at a velocity between the nodes, against its direct solve."""
    tab = build_scene_table(BLADE, np.array([0.08, 0.2])[:, None],
                            np.array([2.0, 3.5])[None, :], progress=False)
    assert len(tab.rows) >= 2
    for u, T in ((0.11, 2.6), (0.17, 3.1)):
        ref, _ = direct(BLADE, u, T)
        got, outside = tab.lookup(u, T)
        assert not outside and float(got) == pytest.approx(ref, rel=0.005)


def test_warm_build_solves_nothing_and_the_key_moves_with_every_input(cache):
    build_scene_table(BLADE, [0.1, 0.2], 2.5, progress=False)
    again = build_scene_table(BLADE, [0.1, 0.2], 2.5, progress=False)
    assert again.solved_now == 0 and again.nodes > 0
    keys = {BLADE.key()}
    changed = dict(length=0.31, width=0.009, density=801.0, flexural_rigidity=1.1e-4,
                   thickness=0.00041, section="cylinder", attachment="top", clearance=0.03,
                   rho=1000.0, g=9.8, nu=1.1e-6, CD=1.5, CM=1.1, CF=0.05, added_mass="projected",
                   drag_coefficients="steady")
    for f in fields(BladeProperties):
        keys.add(replace(BLADE, **{f.name: changed[f.name]}).key())
    keys.add(BLADE.key({"n": 64}))
    assert len(keys) == len(fields(BladeProperties)) + 2


def test_a_corrupt_cache_entry_is_recomputed_with_a_warning(cache):
    first = build_scene_table(BLADE, [0.1, 0.2], 2.5, progress=False)
    path = first.cache_path
    path.write_text("{ not json")
    with pytest.warns(RuntimeWarning, match="corrupt"):
        again = build_scene_table(BLADE, [0.1, 0.2], 2.5, progress=False)
    assert again.solved_now > 0
    assert float(again.lookup(0.15, 2.5)[0]) == pytest.approx(float(first.lookup(0.15, 2.5)[0]),
                                                              rel=1e-12)
    assert json.loads(path.read_text())["key"] == BLADE.key()


def test_lookup_outside_is_flagged_and_ensure_extends(cache):
    tab = build_scene_table(BLADE, [0.1, 0.12], 2.5, progress=False)
    _, outside = tab.lookup([0.11, 0.5], 2.5)
    assert list(outside) == [False, True]
    tab.ensure(0.5, 2.5)
    val, outside = tab.lookup(0.5, 2.5)
    assert not outside and float(val) == pytest.approx(direct(BLADE, 0.5, 2.5)[0], rel=0.005)


# --------------------------------------------------------------------------------------------
# cylinders: the published laws and the stem's own table
# --------------------------------------------------------------------------------------------
def test_cylinder_laws_against_their_sources():
    # Cheng (2013): the standard drag curve of a smooth cylinder, C_D ~ 1.0 at Re = 1e3 and
    # ~1.2 at Re = 1e4 (e.g. White, Fluid Mechanics, Fig. 7.16a); hand-evaluated formula
    Re = 1000.0
    hand = 11 * Re ** -0.75 + 0.9 * (1 - math.exp(-1)) + 1.2 * (1 - math.exp(-(Re / 4500) ** 0.7))
    assert C.drag_coefficient_cheng2013(Re) == pytest.approx(hand, rel=1e-12)
    assert 0.9 < C.drag_coefficient_cheng2013(1e3) < 1.1
    assert 1.0 < C.drag_coefficient_cheng2013(1e4) < 1.25
    # DNV-RP-C205 6.7.2: C_pi = 1.5 - 0.024 (12/C_DS - 10); psi = C_pi + 0.1 (KC - 12) for
    # 2 <= KC < 12, C_pi - 1 for 0.75 <= KC < 2; 1 at KC >= 60
    cds = 1.05
    cpi = 1.5 - 0.024 * (12 / cds - 10)
    assert C.wake_amplification_dnv(7.0, cds) == pytest.approx(cpi - 0.5, rel=1e-12)
    assert C.wake_amplification_dnv(1.0, cds) == pytest.approx(cpi - 1.0, rel=1e-12)
    assert C.wake_amplification_dnv(12.0, cds) == pytest.approx(cpi, rel=1e-12)
    assert C.wake_amplification_dnv([60.0, 500.0], cds) == pytest.approx([1.0, 1.0])
    # continuous across the pieces, and within 5 % of DNV's curve (rough cylinder, read off
    # Fig. 6-10: 1.25 at KC 20, 1.18 at 30, 1.10 at 40, 1.03 at 50)
    for kc, curve in ((20, 1.25), (30, 1.18), (40, 1.10), (50, 1.03)):
        assert C.wake_amplification_dnv(kc, cds) == pytest.approx(curve, rel=0.06)
    for k in C.cylinder_kinks():
        lo, hi = C.wake_amplification_dnv([k * (1 - 1e-9), k * (1 + 1e-9)], cds)
        assert lo == pytest.approx(hi, abs=1e-6)


def test_a_marsh_stem_is_solved_with_the_cylinder_law(cache):
    """A stem's table value is a direct solve with C_D = C_DS(Re) psi(KC) and C_M = 1 (not the
    flat-plate law of a blade, which would give it a C_D of 2-5 and a smaller l_e/l)."""
    stem = BladeProperties(length=0.4, width=0.005, density=900.0, section="cylinder",
                           flexural_rigidity=5e7 * math.pi * 0.005 ** 4 / 64, clearance=0.0)
    U, T = 0.15, 3.0
    tab = build_scene_table(stem, np.geomspace(0.1, 0.2, 4), T, progress=False)
    g = stem.groups(U, T)
    cd = C.drag_coefficient_cylinder(g.KC, U * 0.005 / 1e-6)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ref = blade.solve(**g.as_dict(), CD=cd, CM=1.0, bed_gap=0.0).summary["le_dissipation"]
        flat = blade.solve(**g.as_dict(), bed_gap=0.0).summary["le_dissipation"]
    assert float(tab.lookup(U, T)[0]) == pytest.approx(ref, rel=0.005)
    assert 0.8 < cd < 1.3 and flat < 0.95 * ref


def test_a_solve_over_its_wall_time_guard_is_flagged_not_converged(monkeypatch):
    """The default guard (SOLVE_SECONDS) stops a solve and flags it (status 1) instead of
    letting one node hold up the scene; the options' own ``max_seconds = None`` lifts it and
    the same point is periodic (status 0)."""
    from blade.tables import scene

    task = (asdict(BLADE), 20.0, 2.0)
    monkeypatch.setattr(scene, "SOLVE_SECONDS", 1e-3)
    _, _, vals, status, _ = solve_element(task + ({},))
    assert status == scene.NOT_CONVERGED and math.isfinite(vals[0])
    _, _, vals, status, _ = solve_element(task + ({"max_seconds": None},))
    assert status == scene.OK
