"""`canopy run`: writes a netCDF and a figure; bad input writes nothing."""
import shutil
import subprocess

import numpy as np
import pytest
import xarray as xr

from canopy import cli
from tests._paths import SCENARIOS



def test_run_writes_netcdf_and_png(tmp_path, capsys):
    out = tmp_path / "flume.nc"
    png = tmp_path / "fig" / "flume.png"
    rc = cli.main(["run", str(SCENARIOS / "flume_lab.toml"), "-o", str(out), "--plot", str(png)])
    assert rc == 0
    assert "wrote" in capsys.readouterr().out
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert set(ds.dims) == {"x", "freq"}
        for v in ("depth", "efth", "hs", "hrms", "tm01", "tm02", "dissipation_vegetation",
                  "le_l_dowels", "cd_dowels"):
            assert v in ds and "units" in ds[v].attrs
        assert ds.attrs["active_terms"] == "vegetation"
        assert "breaking" in ds.attrs["inactive_terms"]
        hs = ds.hs.values
        assert hs[0] == pytest.approx(0.1, rel=1e-9) and hs[-1] < 0.6 * hs[0]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # nothing else left behind (no temporary files)
    assert sorted(p.name for p in tmp_path.rglob("*") if p.is_file()) == ["flume.nc", "flume.png"]


def test_salt_marsh_scenario_runs(tmp_path):
    out = tmp_path / "marsh.nc"
    assert cli.main(["run", str(SCENARIOS / "salt_marsh.toml"), "-o", str(out), "-q"]) == 0
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds.attrs["active_terms"] == "vegetation breaking friction"
        on = ds.present_stems.values.astype(bool)
        # stems emergent in the shallowest part: the element is cut at the surface
        le = ds.le_l_stems.values[on]
        assert le.min() < 1.0 and le.max() == pytest.approx(1.0)
        assert "qb" in ds and float(ds.qb.max()) > 0.05


def test_seagrass_scenario_with_stand_in_tables(tmp_path, monkeypatch):
    import blade
    monkeypatch.setattr(blade, "effective_length",
                        lambda Ca, B, L, KC, kind="dissipation", table=None, method="table",
                        return_extrapolated=False: (np.full(np.shape(Ca), 0.4),
                                                    np.zeros(np.shape(Ca), bool)),
                        raising=False)
    out = tmp_path / "sg.nc"
    png = tmp_path / "sg.png"
    assert cli.main(["run", str(SCENARIOS / "seagrass_meadow.toml"), "-o", str(out),
                     "--plot", str(png), "-q"]) == 0
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        for v in ("le_l_blades", "Ca_blades", "KC_blades", "L_blades", "cd_blades",
                  "dissipation_vegetation_blades", "dissipation_vegetation_sheaths"):
            assert v in ds
        assert "breaking" in ds.attrs["inactive_terms"]
        assert "never approaches breaking" in ds.attrs["term_breaking"]
    assert png.exists()


BAD = {
    "negative depth": ("depth = [1.5, 1.5]", "depth = [1.5, -1.0]", "transect.depth[1]"),
    "patch outside": ("x = [25.0, 125.0]", "x = [25.0, 225.0]", "vegetation[0].x"),
    "GPa": ("youngs_modulus = 1.0e9", "youngs_modulus = 0.9", "vegetation[1].youngs_modulus"),
    "missing material": ("material_density = 700   # kg/m3\n", "", "vegetation[1].drag"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_input_writes_nothing(tmp_path, capsys, monkeypatch, case):
    import blade
    monkeypatch.setattr(blade, "effective_length",
                        lambda Ca, B, L, KC, **kw: np.full(np.shape(Ca), 0.4), raising=False)
    old, new, key = BAD[case]
    text = (SCENARIOS / "seagrass_meadow.toml").read_text()
    assert old in text
    scen = tmp_path / "bad.toml"
    scen.write_text(text.replace(old, new, 1))
    out = tmp_path / "out.nc"
    png = tmp_path / "out.png"
    rc = cli.main(["run", str(scen), "-o", str(out), "--plot", str(png)])
    err = capsys.readouterr().err
    assert rc == 2
    assert f"{scen}: {key}" in err and "Fix:" in err
    assert list(tmp_path.iterdir()) == [scen]            # no output, no partial or temp file


def test_failure_during_run_leaves_no_file(tmp_path, monkeypatch, capsys):
    import canopy.transect as T

    def broken(plan, **kw):
        raise RuntimeError("simulated failure")

    monkeypatch.setattr(T, "run", broken)
    out = tmp_path / "o.nc"
    assert cli.main(["run", str(SCENARIOS / "flume_lab.toml"), "-o", str(out)]) == 1
    assert "simulated failure" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_subcommands_can_be_added_from_another_module(capsys):
    def registrar(sub):
        p = sub.add_parser("hello", help="test command")
        p.set_defaults(func=lambda args: print("hi") or 0)

    cli.add_subcommands(registrar)
    try:
        assert cli.main(["hello"]) == 0
        assert "hi" in capsys.readouterr().out
    finally:
        cli._EXTRA_REGISTRARS.remove(registrar)
    parser = cli.build_parser()
    assert "run" in parser._subparsers._group_actions[0].choices


def test_console_script_help():
    exe = shutil.which("canopy")
    if exe is None:
        pytest.skip("canopy console script not installed (pip install -e .)")
    r = subprocess.run([exe, "run", "--help"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and "SCENARIO" not in r.stderr and "--plot" in r.stdout
