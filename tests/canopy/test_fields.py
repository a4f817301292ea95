"""The output written without xarray (canopy.fields) against the Dataset written by xarray."""
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
import xarray as xr

from blade.io import write_netcdf
from canopy.fields import RunFields
from canopy.scenario import load_scenario
from canopy.summary import summarize
from canopy.transect import run

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def _raw_attributes(path):
    """Every attribute's shape and dtype as HDF5 holds them (the dimension-scale links aside)."""
    with h5py.File(path, "r") as f:
        out = {"/": {k: (np.shape(v), np.asarray(v).dtype) for k, v in f.attrs.items()}}
        for name in f:
            out[name] = {k: (np.shape(v), np.asarray(v).dtype) for k, v in f[name].attrs.items()
                         if k not in ("DIMENSION_LIST", "REFERENCE_LIST")}
    return out


@pytest.mark.parametrize("name", ["flume_lab", "salt_marsh"])
def test_the_file_is_the_one_xarray_writes(tmp_path, name):
    """Spectral runs with vegetation only, and with breaking and friction: the same variables,
    values, attributes and _FillValues as Dataset.to_netcdf (blade.io.write_netcdf), and the
    same attribute layout in HDF5."""
    fields = run(load_scenario(SCENARIOS / f"{name}.toml"), progress=False, as_fields=True)
    fields.to_netcdf(tmp_path / "fields.nc")
    write_netcdf(fields.to_xarray(), tmp_path / "xarray.nc")
    with xr.open_dataset(tmp_path / "fields.nc") as a, xr.open_dataset(tmp_path / "xarray.nc") as b:
        xr.testing.assert_identical(a, b)
        for v in b.variables:
            assert a[v].encoding.get("_FillValue", "none") is b[v].encoding.get("_FillValue",
                                                                                  "none") \
                or np.isnan(a[v].encoding["_FillValue"]) and np.isnan(b[v].encoding["_FillValue"])
        assert "_FillValue" not in b["x"].encoding and "_FillValue" in b["hs"].encoding
    assert _raw_attributes(tmp_path / "fields.nc") == _raw_attributes(tmp_path / "xarray.nc")


def test_the_summary_reads_the_fields_as_it_reads_the_dataset():
    fields = run(load_scenario(SCENARIOS / "salt_marsh.toml"), progress=False, as_fields=True)
    a, b = summarize(fields), summarize(fields.to_xarray())
    assert a.keys() == b.keys()
    for k in a:
        assert a[k] == b[k] or (a[k] != a[k] and b[k] != b[k]), k


def test_inconsistent_dimensions_and_boolean_attributes_are_refused(tmp_path):
    bad = RunFields({"x": ("x", np.arange(3.0), {})}, {"h": ("x", np.ones(4), {})})
    with pytest.raises(ValueError, match="h: dimension x has length 4"):
        bad.to_netcdf(tmp_path / "bad.nc")
    flag = RunFields({"x": ("x", np.arange(3.0), {})}, {}, {"breaking": True})
    with pytest.raises(TypeError, match="no booleans"):
        flag.to_netcdf(tmp_path / "flag.nc")
    assert list(tmp_path.iterdir()) == []


def test_a_flume_run_from_the_command_line_imports_no_xarray(tmp_path):
    """What the start-up target rests on (docs/cli.md, "Start-up"): the run, its netCDF and its
    printed summary need neither xarray nor pandas."""
    code = ("import sys; from canopy import cli; "
            f"rc = cli.main(['run', {str(SCENARIOS / 'flume_lab.toml')!r}, '-o', "
            f"{str(tmp_path / 'o.nc')!r}]); "
            "print(rc, 'xarray' in sys.modules, 'pandas' in sys.modules)")
    # from tmp_path: in tests/ the folder tests/canopy would shadow the package
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                       cwd=tmp_path)
    assert r.stdout.strip().splitlines()[-1] == "0 False False", r.stdout + r.stderr
    with xr.open_dataset(tmp_path / "o.nc") as ds:
        assert ds.attrs["summary_kt_transect"] < 1 and ds.hs.attrs["standard_name"] == \
            "sea_surface_wave_significant_height"
