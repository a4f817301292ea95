"""Effective-length tables: build/resume, shipped table sanity and accuracy, lookup API."""

import re

import numpy as np
import pytest
import xarray as xr

import blade
from blade import tables as T
from blade.tables.direct import solve_point

SMALL = dict(Ca=[0.1, 3.0, 100.0], B=[0.01, 10.0], L=[0.5, 5.0], KC=[10.0, 100.0], n=24,
             steps_per_period=48, chunk=4)


def test_resume_computes_only_missing_points_and_matches_a_fresh_build(tmp_path, monkeypatch):
    spec = T.TableSpec(**SMALL)
    out = tmp_path / "t.nc"
    assert T.build(out, spec, workers=1, progress=False, max_chunks=2) is None  # "interrupted"
    assert not out.exists()
    solved = []
    from blade.tables import builder as build_module
    real = build_module.solve_chunk

    def counting(args):
        solved.append(len(args[1]))
        return real(args)

    monkeypatch.setattr(build_module, "solve_chunk", counting)
    resumed = T.build(out, spec, workers=1, progress=False)
    npts = int(np.prod(spec.shape))
    assert sum(solved) == npts - 2 * spec.chunk  # only the missing chunks were solved
    fresh = T.build(tmp_path / "fresh.nc", spec, workers=1, progress=False)
    for v in T.VARIABLES:
        np.testing.assert_array_equal(resumed[v].values, fresh[v].values)
    assert not (tmp_path / "t.nc.partial").exists()
    reopened = T.open_table(out)
    assert reopened.attrs["S"] == spec.S and reopened.attrs["fingerprint"] == spec.fingerprint()


def test_build_reuses_the_entries_of_a_table_built_with_the_same_settings(tmp_path, monkeypatch):
    """`build(..., reuse=[table])` on a grid with one more Ca node solves only the new node's
    entries and copies the others exactly; a table built with other settings is refused,
    naming the setting, before anything is written."""
    from blade.tables import builder as build_module
    old = T.build(tmp_path / "old.nc", T.TableSpec(**SMALL), workers=1, progress=False)
    finer = T.TableSpec(**{**SMALL, "Ca": [0.1, 1.0, 3.0, 100.0]})
    solved = []
    real = build_module.solve_chunk
    monkeypatch.setattr(build_module, "solve_chunk",
                        lambda args: solved.append(len(args[1])) or real(args))
    new = T.build(tmp_path / "new.nc", finer, workers=1, progress=False,
                  reuse=[tmp_path / "old.nc"])
    assert sum(solved) == np.prod(finer.shape) // 4          # the Ca = 1 plane only
    for var in T.VARIABLES + ("status",):
        np.testing.assert_array_equal(new[var].sel(Ca=[0.1, 3.0, 100.0]).values, old[var].values)
    assert np.all(np.isfinite(new.le_rms.sel(Ca=1.0).values))
    assert new.attrs["fingerprint"] == finer.fingerprint()
    # an entry that failed there is copied as failed (NaN, status 2, filled by this build), and
    # where tables overlap the first given wins
    failed, bumped = old.copy(deep=True), old.copy(deep=True)
    failed["status"][0, 0, 0, 0] = 2
    bumped["le_rms"][0, 0, 0, 1] *= 1.5
    mask, vals = build_module.reused_entries(finer, [failed, bumped, old])
    first = int(np.ravel_multi_index((0, 0, 0, 0), finer.shape))
    second = int(np.ravel_multi_index((0, 0, 0, 1), finer.shape))
    assert mask[first] and np.isnan(vals[first, :4]).all() and vals[first, 4] == 2
    assert vals[second, 0] == float(old.le_rms[0, 0, 0, 1])      # from `failed`, given first
    mask, vals = build_module.reused_entries(finer, [bumped, old])
    assert vals[second, 0] == 1.5 * float(old.le_rms[0, 0, 0, 1])
    other = T.TableSpec(**{**SMALL, "S": 0.05})
    with pytest.raises(ValueError, match="S = 0.03 there, 0.05 here"):
        T.build(tmp_path / "other.nc", other, workers=1, progress=False, reuse=[old])
    assert not (tmp_path / "other.nc.partial").exists() and not (tmp_path / "other.nc").exists()
    with pytest.raises(ValueError, match="CM = 'KC law' there, 2.0 here"):
        T.build(tmp_path / "sub" / "cm.nc", T.TableSpec(**{**SMALL, "CM": 2.0}), workers=1,
                progress=False, reuse=[old])
    assert not (tmp_path / "sub").exists()
    # versions are strings, not numbers: "1.60" is another solver than "1.6"
    from blade.solver import SOLVER_VERSION
    stale = old.copy()
    stale.attrs = {**old.attrs, "solver_version": SOLVER_VERSION + "0", "fingerprint": "0" * 16}
    with pytest.raises(ValueError, match=re.escape(
            f"solver_version = {SOLVER_VERSION + '0'!r} there, {SOLVER_VERSION!r} here")):
        build_module.reused_entries(finer, [stale])
    # a setting a table is older than is named as absent, not taken for today's default
    older = old.copy()
    older.attrs = {k: v for k, v in old.attrs.items() if k != "added_mass"}
    older.attrs["fingerprint"] = "0" * 16
    with pytest.raises(ValueError, match="added_mass absent there .*'rate' here"):
        build_module.reused_entries(finer, [older])


def test_mismatched_partial_build_is_reported(tmp_path):
    out = tmp_path / "t.nc"
    T.build(out, T.TableSpec(**SMALL), workers=1, progress=False, max_chunks=1)
    other = T.TableSpec(**{**SMALL, "S": 0.05})
    with pytest.raises(T.PartialBuildError, match="different settings"):
        T.build(out, other, workers=1, progress=False)


def test_corrupt_chunk_is_reported_and_recomputed(tmp_path):
    out = tmp_path / "t.nc"
    spec = T.TableSpec(**SMALL)
    T.build(out, spec, workers=1, progress=False, max_chunks=2)
    chunk = sorted((tmp_path / "t.nc.partial").glob("chunk_*.npz"))[0]
    chunk.write_bytes(b"not a numpy file")
    with pytest.warns(RuntimeWarning, match="corrupt"):
        ds = T.build(out, spec, workers=1, progress=False)
    fresh = T.build(tmp_path / "fresh.nc", spec, workers=1, progress=False)
    np.testing.assert_array_equal(ds.le_rms.values, fresh.le_rms.values)


def test_default_table_is_physical_and_complete():
    ds = T.default()
    for c in ("Ca", "B", "L", "KC"):
        assert c in ds.coords
    for v in ("le_rms", "le_max", "le_dissipation", "tip_excursion"):
        assert v in ds and np.all(np.isfinite(ds[v].values)), v
    for v in ("le_rms", "le_max", "le_dissipation"):
        a = ds[v].values
        assert a.min() > 0
    assert "S" in ds.attrs and "rho_ratio" in ds.attrs
    # near-rigid corner: l_e/l -> 1 (Ca L << 1, moderate KC)
    rigid = ds.le_rms.sel(Ca=ds.Ca[0], L=ds.L[0]).values
    np.testing.assert_allclose(rigid, 1.0, atol=0.03)
    # le_rms stays at or below ~1.2 except in the inertia-dominated corner KC < 6, where a stiff
    # blade moves against the water (docs/tables.md); le_dissipation is below 1.2 for KC >= 12
    assert float(ds.le_rms.where(ds.KC > 5).max()) <= 1.25
    assert float(ds.le_dissipation.where((ds.KC >= 12) & (ds.status == 0)).max()) <= 1.2
    # the bound where l_e/l may exceed 1 is physical, not a number: only a blade driven below
    # its first natural frequency can (docs/tables.md, blade.linear). Above resonance every
    # value, solved or filled, stays below 0.95 (measured 0.88); every value above 1.2 is at
    # f_n/f > 1.1 (measured 1.16) and below KC = 12, where the drag takes over (measured: up
    # to the node 10.57)
    from blade.linear import natural_frequency_ratio
    fnf = natural_frequency_ratio(Ca=ds.Ca.values[:, None, None, None],
                                  B=ds.B.values[None, :, None, None],
                                  KC=ds.KC.values[None, None, None, :],
                                  L=ds.L.values[None, None, :, None],
                                  S=float(ds.attrs["S"]), rho_ratio=float(ds.attrs["rho_ratio"]),
                                  n=100)
    KC = np.broadcast_to(ds.KC.values[None, None, None, :], fnf.shape)
    for v in ("le_rms", "le_max", "le_dissipation"):
        a = ds[v].transpose("Ca", "B", "L", "KC").values
        assert a[fnf < 1.0].max() < 0.95, v
        above = a > 1.2
        assert fnf[above].min() > 1.1 and KC[above].max() < 12, v
    # drag-dominated (KC >= 12): l_e/l falls with Ca; rises of more than 10 % between solved
    # neighbours are rare jumps between periodic states (0.12 %, docs/tables.md)
    a = ds.le_dissipation.where((ds.status == 0) & (ds.KC >= 12)).values
    rise = a[1:] / a[:-1]
    rise = rise[np.isfinite(rise)]
    assert rise.size > 10000 and np.mean(rise > 1.10) < 0.005


def test_lookup_broadcasts_numpy_and_xarray_and_flags_extrapolation():
    Ca = np.array([[1.0], [100.0]])
    out = blade.effective_length(Ca=Ca, B=1.0, L=np.array([0.5, 2.0, 8.0]), KC=20.0)
    assert out.shape == (2, 3) and np.all(np.isfinite(out))
    assert np.all(out[1] < out[0])  # more flexible -> shorter effective length
    da = xr.DataArray(np.geomspace(1, 1e4, 5), dims="x")
    res = blade.effective_length(Ca=da, B=1.0, L=3.0, KC=50.0, kind="rms")
    assert isinstance(res, xr.DataArray) and res.dims == ("x",)
    with pytest.warns(T.ExtrapolationWarning):
        v, ext = blade.effective_length(Ca=np.array([10.0, 1e7]), B=1.0, L=3.0, KC=50.0,
                                        return_extrapolated=True)
    assert list(ext) == [False, True]
    # continued with the (Ca L)^(-1/4) law beyond Ca_max at L = 3
    edge = blade.effective_length(Ca=float(T.default().Ca.max()), B=1.0, L=3.0, KC=50.0,
                                  warn=False)
    np.testing.assert_allclose(v[1], edge * (1e7 / float(T.default().Ca.max())) ** -0.25,
                               rtol=1e-9)


def test_lookup_rejects_bad_input():
    with pytest.raises(ValueError, match="Ca"):
        blade.effective_length(Ca=-1.0, B=1.0, L=1.0, KC=10.0)
    with pytest.raises(ValueError, match="B"):
        blade.effective_length(Ca=1.0, B=-1.0, L=1.0, KC=10.0)
    with pytest.raises(ValueError, match="kind"):
        blade.effective_length(Ca=1.0, B=1.0, L=1.0, KC=10.0, kind="mean")


def test_shipped_table_accuracy_on_a_small_random_sample():
    """Interpolation error against direct solves at the table's own settings (the 300- and
    1000-point figures are in docs/tables.md, from benchmarks/table_accuracy.py).

    On the 300-point sample the median is 0.11 % and the 95th percentile 2.1 % (target <= 1 %
    and <= 3 %); pooled over 2179 points of four samples, 0.13 % and 2.93 %. On this 40-point
    sample the 31 clean cells give a p95 of 0.97 %; one point next to a solver failure puts the
    p95 of all 32 solved points at 4.2 %, which is why that one is not asserted on so small a
    sample.
    """
    r = T.check_accuracy(points=40, seed=7)
    clean = r["clean"]
    assert clean.size >= 25
    assert np.median(clean) <= 0.01
    assert np.percentile(clean, 95) <= 0.03
    assert np.median(r["errors"]) <= 0.01
    rec = r["records"]
    assert len(rec) == r["errors"].size and all(np.isfinite(x["direct"]) for x in rec)


def test_dimensional_helper_matches_groups():
    g = blade.dimensionless_groups(0.2, 0.02, 0.0004, 0.93e9, 950.0, 2.0, 0.206, section=1 / 6)
    a = blade.effective_length_dimensional(0.2, 0.02, 0.0004, 0.93e9, 950.0, 2.0, 0.206,
                                           section=1 / 6)
    b = blade.effective_length(Ca=g.Ca, B=g.B, L=g.L, KC=g.KC)
    np.testing.assert_allclose(a, b)


def test_default_kc_axis_has_nodes_on_the_coefficient_kinks():
    """Linear interpolation across a kink of C_M(KC) or C_D(KC) is first order, so the default
    KC axis puts nodes on them. Each returned KC is a kink: the one-sided slopes of the
    coefficient law differ there, and the laws are continuous."""
    from blade.coefficients import (added_mass_coefficient_keulegan_carpenter as cm,
                                    drag_coefficient_graham as cd)
    up, down, floor = T.kc_kinks()
    assert 9.0 < up < 9.5 and 25.5 < down < 26.5 and floor == pytest.approx(134.864, rel=1e-4)
    eps = 1e-4
    for k, law in ((up, cm), (down, cm), (floor, cd)):
        left = (law(k) - law(k * (1 - eps))) / (k * eps)
        right = (law(k * (1 + eps)) - law(k)) / (k * eps)
        assert abs(left - right) > 0.01 * max(abs(left), abs(right), 1e-3), k
        assert law(k * (1 + 1e-9)) == pytest.approx(law(k * (1 - 1e-9)), abs=1e-6)
    axis = T.TableSpec().KC
    for k in (up, down, floor):
        assert min(abs(np.log(np.asarray(axis) / k))) < 1e-9
    ds = T.default()
    np.testing.assert_allclose(sorted(ds.KC.values), axis, rtol=1e-9)


def test_default_kc_axis_spacing_over_the_field_range():
    """KC is interpolated linearly in log KC, so its error grows with the square of the node
    spacing. Over the seagrass field range (KC 6-1000, Luhar & Nepf 2016 section 3.2) no
    interval of the default axis may be wider than 1.66x (the Ca and L axes are 1.47x; the
    previous 13-node axis had 2.3-2.7x above KC 26, docs/tables.md "Grid"), and each added
    node is the geometric midpoint of two nodes of that axis, which stay nodes exactly (so a
    build can reuse the previous table's entries)."""
    k = np.asarray(T.TableSpec().KC)
    assert np.all(np.diff(k) > 0) and k[0] == 3.0 and k[-1] == 1000.0
    field = (k[1:] > 6.0) & (k[:-1] < 1000.0)
    assert np.max(k[1:][field] / k[:-1][field]) <= 1.66
    up, down, floor = T.kc_kinks()
    previous = (list(np.geomspace(3.0, up, 5)) + list(np.geomspace(up, down, 5)[1:])
                 + [np.sqrt(down * floor), floor, np.sqrt(floor * 1000.0), 1000.0])
    assert set(previous) <= set(k.tolist())
    for x in sorted(set(k.tolist()) - set(previous)):
        i = np.searchsorted(previous, x)
        assert x == pytest.approx(np.sqrt(previous[i - 1] * previous[i]), rel=1e-12)


def test_cli_table_build_custom_axes_keep_the_kc_kinks(tmp_path, capsys):
    """`blade table build` with a custom KC range: log-spaced nodes plus the coefficient kinks
    inside it; axes not given stay the shipped ones (here only their ranges are shrunk)."""
    from blade.cli import main
    out = tmp_path / "t.nc"
    rc = main(["table", "build", "--Ca-min", "0.1", "--Ca-max", "10", "--Ca-points", "2",
               "--B-min", "1", "--B-max", "10", "--B-points", "2", "--L-min", "1", "--L-max", "3",
               "--L-points", "2", "--KC-min", "5", "--KC-max", "30", "--KC-points", "2",
               "--workers", "1", "-o", str(out)])
    assert rc == 0
    ds = T.open_table(out)
    up, down, _ = T.kc_kinks()
    np.testing.assert_allclose(ds.KC.values, [5.0, up, down, 30.0], rtol=1e-12)
    assert ds.le_rms.shape == (2, 2, 2, 4) and np.all(np.isfinite(ds.le_rms.values))
    # a usage error: exit 2 with one line (issue 19; it was SystemExit with code 1)
    capsys.readouterr()
    assert main(["table", "build", "--KC-min", "50", "--KC-max", "10", "-o",
                 str(tmp_path / "x.nc")]) == 2
    assert "--KC-min 50 / --KC-max 10" in capsys.readouterr().err


def test_table_build_cli_sets_the_control_threshold(tmp_path, capsys):
    """`blade table build --control-above-CaL X` builds the spec with that threshold (its
    fingerprint and attribute), `none` means the fixed settings everywhere, the default is the
    shipped table's, and a non-positive value is refused by name."""
    from blade.cli import build_parser, main
    out = tmp_path / "t.nc"
    grid = ["--Ca-min", "0.1", "--Ca-max", "10", "--Ca-points", "2", "--B-min", "1", "--B-max",
            "10", "--B-points", "2", "--L-min", "1", "--L-max", "3", "--L-points", "2",
            "--KC-min", "10", "--KC-max", "20", "--KC-points", "2"]
    assert main(["table", "build", *grid, "--control-above-CaL", "5", "--workers", "1", "-o",
                 str(out)]) == 0
    ds = T.open_table(out)
    spec = T.TableSpec(Ca=[0.1, 10.0], B=[1.0, 10.0], L=[1.0, 3.0],
                       KC=list(ds.KC.values), control_above_CaL=5.0)
    assert ds.attrs["control_above_CaL"] == 5.0 and ds.attrs["fingerprint"] == spec.fingerprint()
    # its entries cannot seed a build with another threshold: refused by name, nothing written
    assert main(["table", "build", *grid, "--control-above-CaL", "none", "--reuse", str(out),
                 "-o", str(tmp_path / "u.nc")]) == 2
    assert "control_above_CaL = 5.0 there, None here" in capsys.readouterr().err
    assert not list(tmp_path.glob("u.nc*"))
    parse = build_parser().parse_args
    assert parse(["table", "build", "-o", "x.nc", "--control-above-CaL", "none"]).control_above_CaL is None
    for bad in ("0", "-5", "inf", "abc"):
        with pytest.raises(SystemExit):
            parse(["table", "build", "-o", "x.nc", "--control-above-CaL", bad])
        assert f"control_above_CaL = {bad!r}: must be a positive" in capsys.readouterr().err
    assert T.TableSpec().control_above_CaL == T.default().attrs["control_above_CaL"] == 1e3


def test_shipped_table_is_reproducible_by_its_build_command():
    """The shipped table is what `benchmarks/build_default_table.py` (TableSpec defaults) builds
    with the current solver: same fingerprint (axes, fixed inputs, control threshold,
    SOLVER_VERSION), and grid points re-solved now (at the fixed settings and with the controls)
    give the stored values. A change to the solver's answers without a
    rebuild (or a version bump) fails here."""
    import dataclasses
    ds = T.default()
    spec = T.TableSpec()
    assert ds.attrs["fingerprint"] == spec.fingerprint()
    rng = np.random.default_rng(11)
    ok = np.argwhere(ds.status.values == 0)
    # entries on both sides of the control threshold: fixed settings and accuracy controls
    above = np.array([spec.solve_settings(ds.Ca.values[i], ds.L.values[k])["accuracy_control"]
                      for i, _, k, _ in ok])
    assert above.any() and (~above).any()
    picks = np.concatenate([rng.choice(np.flatnonzero(~above), 4, replace=False),
                            rng.choice(np.flatnonzero(above), 3, replace=False)])
    for idx in ok[picks]:
        Ca, B, L, KC = (float(ds[c].values[i]) for c, i in zip(("Ca", "B", "L", "KC"), idx))
        vals = solve_point(Ca=Ca, B=B, KC=KC, L=L, spec=dataclasses.asdict(spec))
        for var, v in zip(T.VARIABLES, vals[:4]):
            assert v == pytest.approx(float(ds[var].values[tuple(idx)]), rel=1e-9), (var, Ca, B,
                                                                                     L, KC)


def test_direct_lookup_solves_caches_and_keys_on_settings(tmp_path, monkeypatch):
    """method="direct" returns the solver's own figure, reads it back from the disk cache on
    the second call (no solve), and a different setting is a different cache entry."""
    monkeypatch.setenv("CANOPY_WAVES_CACHE", str(tmp_path))
    pt = dict(Ca=36.0, B=0.15, L=3.03, KC=20.6)
    ref = blade.solve(Ca=36.0, B=0.15, KC=20.6, L=3.03, S=0.03, rho_ratio=0.9, n=32).summary
    got = blade.effective_length(**pt, kind="rms", method="direct", n=32)
    assert float(got) == pytest.approx(ref["le_rms"], rel=1e-12)
    assert len(list((tmp_path / "direct").glob("*.json"))) == 1

    import blade.solver as S
    calls = []
    monkeypatch.setattr(S, "solve", lambda *a, **k: calls.append(a) or pytest.fail("re-solved"))
    again = blade.effective_length(**pt, kind="dissipation", method="direct", n=32)
    assert float(again) == pytest.approx(ref["le_dissipation"], rel=1e-12) and not calls
    monkeypatch.undo()

    monkeypatch.setenv("CANOPY_WAVES_CACHE", str(tmp_path))
    blade.effective_length(**pt, kind="rms", method="direct", n=24)
    assert len(list((tmp_path / "direct").glob("*.json"))) == 2


def test_a_build_through_a_dask_scheduler_equals_a_local_build(tmp_path):
    """``build(scheduler=address)`` runs the chunks on a dask.distributed cluster (here a
    LocalCluster in this process) and must keep every result: the table equals the local
    build's, value for value, and the partial folder is gone."""
    distributed = pytest.importorskip(
        "dask.distributed", reason="dask.distributed not installed: the scheduler path of "
        "blade.tables.build is untested (pip install 'canopy-waves[test]')")
    spec = T.TableSpec(Ca=[0.1, 3.0], B=[0.01, 10.0], L=[0.5, 5.0], KC=[10.0, 100.0], n=24,
                       steps_per_period=48, chunk=4)
    local = T.build(tmp_path / "local.nc", spec, workers=1, progress=False)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:
        ds = T.build(tmp_path / "dask.nc", spec, scheduler=cluster.scheduler_address,
                     progress=False)
    assert ds is not None and (tmp_path / "dask.nc").exists()
    assert not (tmp_path / "dask.nc.partial").exists()
    for v in T.VARIABLES + ("status", "filled"):
        np.testing.assert_array_equal(ds[v].values, local[v].values)
    reopened = T.open_table(tmp_path / "dask.nc")
    np.testing.assert_array_equal(reopened.le_dissipation.values, local.le_dissipation.values)


def test_control_above_CaL_solves_exactly_the_entries_at_or_above_it_with_the_controls():
    """TableSpec.control_above_CaL = X: an entry with Ca L >= X (up to rounding of the axes) gets
    the solver's accuracy controls with the single-solve cycle cap and refinements; below X, and
    with None, the fixed table settings; the threshold is part of the fingerprint (a partial
    build with another threshold cannot be resumed into this one)."""
    from blade.solver.options import DEFAULT_MAX_CYCLES, MAX_REFINEMENTS

    fixed = T.TableSpec(control_above_CaL=None)
    ctl = T.TableSpec(control_above_CaL=1e3)
    assert fixed.fingerprint() != ctl.fingerprint() != T.TableSpec(control_above_CaL=1e4).fingerprint()
    assert T.TableSpec(control_above_CaL=1000).fingerprint() == ctl.fingerprint()  # int or float
    for bad in (0.0, -1e3, float("inf"), float("nan")):
        with pytest.raises(ValueError, match="control_above_CaL"):
            T.TableSpec(control_above_CaL=bad)
    for Ca, L in [(1e2, 9.99), (250.0, 3.99), (1e3, 1.0 - 1e-6)]:    # below the limit
        assert ctl.solve_settings(Ca, L) == fixed.solve_settings(Ca, L)
        assert ctl.solve_settings(Ca, L)["accuracy_control"] is False
    # at the limit, and on the grid's Ca L = 1e3 diagonal whatever its last bits
    diagonal = [(Ca, L) for Ca in ctl.Ca for L in ctl.L if abs(Ca * L / 1e3 - 1) < 1e-9]
    assert len(diagonal) == 19
    for Ca, L in [(1e3, 1.0), (1e3, 1.0 - 1e-12), (1e3, 1.0 + 1e-12)] + diagonal:
        s = ctl.solve_settings(Ca, L)
        assert s["accuracy_control"] is True, (Ca, L)
    assert (s["max_cycles"], s["max_refinements"]) == (DEFAULT_MAX_CYCLES, MAX_REFINEMENTS)
    assert (s["n"], s["steps_per_period"]) == (fixed.n, fixed.steps_per_period)
    assert fixed.solve_settings(1e5, 100.0)["accuracy_control"] is False
