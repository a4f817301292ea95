"""`canopy run` as a practitioner meets it (issue 19): outputs checked before the run, one-line
errors and exit codes, warnings once as sentences, the memory estimate, the progress bar."""
import os
import subprocess
import sys

import numpy as np
import pytest

from canopy import cli
from tests._paths import ROOT, SCENARIOS

FLUME = SCENARIOS / "flume_lab.toml"


def _no_run(monkeypatch):
    """Replace the run by a failure: the checks under test must stop before computing."""
    import canopy.transect as T

    def boom(*a, **k):
        raise AssertionError("the run started before the outputs were checked")

    monkeypatch.setattr(T, "run", boom)


def _copy(tmp_path, name="flume.toml"):
    scen = tmp_path / name
    scen.write_text(FLUME.read_text())
    return scen


# ---- defect 1: outputs that are an input or each other ----------------------------------------
def test_output_onto_the_scenario_is_refused(tmp_path, capsys, monkeypatch):
    _no_run(monkeypatch)
    scen = _copy(tmp_path)
    text = scen.read_text()
    assert cli.main(["run", str(scen), "-o", str(scen)]) == 2
    err = capsys.readouterr().err
    assert "is the scenario" in err and err.count("\n") == 1
    assert scen.read_text() == text
    assert sorted(p.name for p in tmp_path.iterdir()) == ["flume.toml"]


def test_outputs_naming_one_file_are_refused(tmp_path, capsys, monkeypatch):
    _no_run(monkeypatch)
    scen = _copy(tmp_path)
    same = tmp_path / "same.png"
    assert cli.main(["run", str(scen), "-o", str(same), "--plot", str(same)]) == 2
    assert "-o and --plot both name" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["flume.toml"]


# ---- defect 2: paths and the figure format checked before computing --------------------------
def test_unknown_figure_format_is_refused_before_the_run(tmp_path, capsys, monkeypatch):
    _no_run(monkeypatch)
    scen = _copy(tmp_path)
    rc = cli.main(["run", str(scen), "-o", str(tmp_path / "o.nc"), "--plot",
                   str(tmp_path / "out.jpg2")])
    assert rc == 2
    err = capsys.readouterr().err
    assert "cannot write .jpg2 figures" in err and ".png" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["flume.toml"]


@pytest.mark.parametrize("option", ["-o", "--plot"])
def test_unwritable_output_folder_is_refused_before_the_run(tmp_path, capsys, monkeypatch,
                                                            option):
    # a folder that cannot be made (a file stands in its place); as root, permission bits do
    # not stop a write, a file in the way does
    _no_run(monkeypatch)
    scen = _copy(tmp_path)
    (tmp_path / "afile").write_text("x")
    target = tmp_path / "afile" / ("out.nc" if option == "-o" else "out.png")
    args = ["run", str(scen), "-o", str(tmp_path / "o.nc"), "--plot", str(tmp_path / "o.png")]
    args[args.index(option) + 1] = str(target)
    assert cli.main(args) == 2
    err = capsys.readouterr().err
    assert f"{option} {target}: cannot write there" in err and "is a file, not a folder" in err
    assert ".tmp" not in err and "Errno" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile", "flume.toml"]


def test_a_failed_figure_keeps_the_netcdf(tmp_path, capsys, monkeypatch):
    import xarray as xr

    import canopy.plots as P

    def boom(ds, title=None):
        raise RuntimeError("simulated plot failure")

    monkeypatch.setattr(P, "plot_transect", boom)
    out = tmp_path / "o.nc"
    rc = cli.main(["run", str(FLUME), "-o", str(out), "--plot", str(tmp_path / "o.png"), "-q"])
    assert rc == 1
    assert "simulated plot failure" in capsys.readouterr().err
    assert [p.name for p in tmp_path.iterdir()] == ["o.nc"]
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert float(ds.hs[0]) == pytest.approx(0.1, rel=1e-9)


# ---- defect 4: no traceback, nothing half-written ---------------------------------------------
def test_a_binary_file_as_scenario_is_one_line(tmp_path, capsys):
    nc = tmp_path / "out.nc"
    nc.write_bytes(b"\x89HDF\r\n\x1a\n" + bytes(range(256)))
    assert cli.main(["run", str(nc), "-o", str(tmp_path / "x.nc")]) == 2
    err = capsys.readouterr().err
    assert "is not a text (TOML) file" in err and "Traceback" not in err
    assert err.count("\n") == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.nc"]


def test_ctrl_c_exits_130_and_writes_nothing(tmp_path, capsys, monkeypatch):
    import canopy.transect as T

    def interrupted(plan, **kw):
        raise KeyboardInterrupt

    monkeypatch.setattr(T, "run", interrupted)
    assert cli.main(["run", str(FLUME), "-o", str(tmp_path / "o.nc"), "-q"]) == 130
    err = capsys.readouterr().err
    assert err.startswith("canopy: interrupted") and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_ctrl_c_while_writing_leaves_no_temporary_file(tmp_path, monkeypatch):
    import canopy.fields as F

    calls = []

    def interrupted(nc, name, f, fill):
        calls.append(name)
        if len(calls) == 3:          # with two variables already in the temporary file
            raise KeyboardInterrupt
        return write(nc, name, f, fill)

    write = F._variable
    monkeypatch.setattr(F, "_variable", interrupted)
    assert cli.main(["run", str(FLUME), "-o", str(tmp_path / "o.nc"), "-q"]) == 130
    assert len(calls) == 3 and list(tmp_path.iterdir()) == []


# ---- defect 8: messages and warnings as sentences ---------------------------------------------
def test_values_in_messages_read_as_toml(tmp_path, capsys):
    scen = tmp_path / "typo.toml"
    scen.write_text(FLUME.read_text().replace("[physics]", "[phyiscs]"))
    assert cli.main(["run", str(scen)]) == 2
    err = capsys.readouterr().err
    assert "phyiscs = { breaking = false" in err and "{'" not in err and "did you mean" in err
    prof = tmp_path / "p.csv"
    prof.write_text("x,depth\n0,0.45\n10,nan\n30,0.45\n")
    scen.write_text(FLUME.read_text().replace("x = [0.0, 30.0]    # m\ndepth = [0.45, 0.45]",
                                              'file = "p.csv"'))
    assert cli.main(["run", str(scen)]) == 2
    err = capsys.readouterr().err
    assert "np.float64" not in err and "line 3 = { x = 10.0, depth = nan }" in err


def test_warnings_print_once_with_their_category(tmp_path, capsys, monkeypatch):
    import warnings as W

    import canopy.transect as T
    from canopy.errors import CanopyInputWarning

    real = T.run

    def noisy(plan, **kw):
        for _ in range(3):
            W.warn("vegetation coefficients converged only to 2e-4", RuntimeWarning)
        W.warn_explicit("unclosed file", ResourceWarning, "/site-packages/wavespectra/io.py", 1)
        W.warn("soft blade; is it in kPa?", CanopyInputWarning)
        return real(plan, **kw)

    monkeypatch.setattr(T, "run", noisy)
    assert cli.main(["run", str(FLUME), "-o", str(tmp_path / "o.nc"), "-q"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert err == ["canopy: warning (RuntimeWarning): vegetation coefficients converged only "
                   "to 2e-4.",
                   "canopy: warning (CanopyInputWarning): soft blade; is it in kPa?"]


def test_unit_slip_warning_has_one_stop(tmp_path, capsys):
    from canopy.errors import ScenarioError
    msg = str(ScenarioError("vegetation[0].youngs_modulus", 5e4,
                            "very soft for a plant or a mimic (< 1e5 Pa); is it in kPa?",
                            "give Young's modulus in Pa"))
    assert "is it in kPa? Fix: give" in msg and "?." not in msg
    assert "= 50000.0" in msg


def test_no_info_log_lines_on_a_first_plot(tmp_path):
    # a fresh matplotlib config dir: the font cache is built; no INFO:... line may reach stderr
    env = dict(os.environ, PYTHONPATH=str(ROOT), MPLCONFIGDIR=str(tmp_path / "mpl"))
    r = subprocess.run([sys.executable, "-m", "canopy.cli", "run", str(FLUME), "-o",
                        str(tmp_path / "o.nc"), "--plot", str(tmp_path / "o.png"), "-q"],
                       env=env, capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "INFO" not in r.stderr and "Traceback" not in r.stderr
    assert (tmp_path / "o.png").exists()


# ---- defect 9: memory estimate and progress ----------------------------------------------------
def test_memory_estimate_warns_with_the_dx_that_fits(tmp_path, capsys):
    from canopy.resources import estimate
    from canopy.scenario import load_scenario

    out = tmp_path / "o.nc"
    assert cli.main(["run", str(FLUME), "-o", str(out), "-q", "--max-memory", "0.002"]) == 0
    err = capsys.readouterr().err
    assert err.startswith("canopy: warning (memory): this run needs about ")
    assert "more than the 0.002 GB limit" in err
    dx_fit = float(err.split("transect.dx = ")[1].split()[0])
    # the suggestion fits: the estimate of the scene at that dx is under the limit
    scen = tmp_path / "fit.toml"
    scen.write_text(FLUME.read_text().replace("dx = 0.05", f"dx = {dx_fit}"))
    assert estimate(load_scenario(scen)).memory_bytes <= 0.002e9
    assert estimate(load_scenario(FLUME)).memory_bytes > 0.002e9
    assert out.exists()


def test_no_memory_warning_within_the_limit(tmp_path, capsys):
    assert cli.main(["run", str(FLUME), "-o", str(tmp_path / "o.nc"), "-q"]) == 0
    assert "memory" not in capsys.readouterr().err


def test_progress_bar_on_long_runs(tmp_path, capsys, monkeypatch):
    import canopy.transect as T
    monkeypatch.setattr(T, "PROGRESS_AFTER_S", 0.0)
    assert cli.main(["run", str(FLUME), "-o", str(tmp_path / "o.nc")]) == 0
    assert "node" in capsys.readouterr().err
    assert cli.main(["run", str(FLUME), "-o", str(tmp_path / "o.nc"), "--no-progress"]) == 0
    assert "node" not in capsys.readouterr().err


# ---- start-up: what the command imports ---------------------------------------------------------
_IMPORTS = (
    "import sys; sys.argv = ['canopy'] + sys.argv[1:]\n"
    "from canopy import cli\n"
    "rc = cli.main()\n"
    "heavy = ('wavespectra', 'dask', 'distributed', 'matplotlib', 'canopy.comparison', 'tqdm')\n"
    "print(rc, ' '.join(m for m in heavy if sys.modules.get(m) is not None) or '-')\n")


def _command(tmp_path, *args):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    env.pop("CANOPY_DASK", None)
    r = subprocess.run([sys.executable, "-c", _IMPORTS] + [str(a) for a in args], env=env,
                       capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert "Traceback" not in r.stderr, r.stderr
    rc, *mods = r.stdout.splitlines()[-1].split()
    return rc, mods


def test_the_run_imports_nothing_it_does_not_use(tmp_path):
    # no spectrum file, no figure, a short run: wavespectra, dask (xarray's probes),
    # matplotlib, the comparison package and tqdm stay out of the process
    assert _command(tmp_path, "run", FLUME, "-o", tmp_path / "o.nc", "-q") == ("0", ["-"])


def test_a_spectrum_file_scenario_still_reads_its_file(tmp_path):
    # the spectrum readers need wavespectra (and it imports dask): the command lifts its mark
    from canopy.waves import frequency_grid, jonswap_spectrum
    import xarray as xr
    sp = jonswap_spectrum(frequency_grid(0.3, 3.5, 40), 0.1, 1.5)
    xr.Dataset({"efth": ("freq", sp.efth)}, coords={"freq": sp.freq}).to_netcdf(
        tmp_path / "bc.nc", engine="h5netcdf")
    scen = tmp_path / "file.toml"
    scen.write_text(FLUME.read_text().replace(
        'type = "jonswap"\nhs = 0.10          # m\ntp = 1.5           # s\ngamma = 3.3\n'
        'frequencies = { min = 0.3, max = 3.5, count = 48, spacing = "log" }',
        'type = "file"\npath = "bc.nc"'))
    rc, mods = _command(tmp_path, "run", scen, "-o", tmp_path / "o.nc", "-q")
    assert rc == "0" and "wavespectra" in mods
    import xarray as xr
    with xr.open_dataset(tmp_path / "o.nc", engine="h5netcdf") as ds:
        assert float(ds.hs[0]) == pytest.approx(0.1, rel=1e-3)


def test_compare_help_lists_the_methods(capsys):
    with pytest.raises(SystemExit):
        cli.main(["compare", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "effective-length" in out and "constant:<C_D>" in out
