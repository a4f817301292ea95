"""Properties of the scenario loader (hypothesis): a scenario broken at random -- a key removed,
a value replaced by a value of another type or out of any range, an unknown key added, the TOML
text corrupted -- is either still a valid scene or a :class:`canopy.ScenarioError` naming a key
and a fix; never another exception (a traceback). On the command line it is exit code 2 with
the message on stderr, and no file written."""
import copy
import json
import math
import textwrap
import tomllib
import warnings

import pytest
from hypothesis import HealthCheck, assume, given, settings, strategies as st

from canopy import cli
from canopy.errors import ScenarioError
from canopy.scenario import parse_scenario

BASE = tomllib.loads(textwrap.dedent("""
    title = "random breakage"
    [waves]
    type = "jonswap"
    hs = 0.10
    tp = 1.5
    gamma = 3.3
    frequencies = { min = 0.15, max = 4.5, count = 24, spacing = "log" }

    [transect]
    x = [0.0, 10.0, 30.0]
    depth = [0.6, 0.5, 0.5]
    dx = 0.5

    [[vegetation]]
    name = "stems"
    x = [5.0, 25.0]
    density = 1000
    height = 0.20
    width = 0.01
    drag = { method = "bulk", cd = 1.0 }

    [[vegetation]]
    name = "blades"
    x = [5.0, 25.0]
    density = 2000
    height = 0.13
    base = 0.01
    width = 0.003
    thickness = 0.0001
    youngs_modulus = 2.5e9
    material_density = 920
    drag = { method = "effective-length", mode = "representative" }

    [physics]
    breaking = { model = "battjes-janssen", gamma = 0.73 }
    friction = { model = "madsen", roughness = 0.05 }
    vegetation_form = "auto"

    [numerics]
    max_iterations = 30
    """))

#: values a user might put anywhere: wrong types, signs, magnitudes, non-finite numbers
JUNK = st.one_of(
    st.sampled_from([0, -1, 1, 3, 2000, 10**9, 0.0, -0.5, 0.5, 1e-300, 1e300, math.nan,
                     math.inf, -math.inf, True, False, "", "auto", "hs", "local", "madsen",
                     "thornton-guza", "per-frequency", "cylinder", "monochromatic", "file",
                     "tma", "pierson-moskowitz", "effective-length", "bulk", "kobayashi1993",
                     "constant:2", [], [0.0], [1.0, 0.5], [0.0, 0.0], [30.0, 5.0], ["a", 1],
                     {}, {"method": "bulk"}, {"min": 0.1}, {"model": "jonswap"}]),
    st.text(max_size=6),
    st.integers(-10, 10),
    st.floats(allow_nan=True, allow_infinity=True),
    st.lists(st.floats(-1, 100, allow_nan=False), max_size=4),
)


def _paths(doc, prefix=()):
    """Every key path of the document (into tables, arrays of tables and inline tables)."""
    out = []
    if isinstance(doc, dict):
        for k, v in doc.items():
            out.append(prefix + (k,))
            out += _paths(v, prefix + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            if isinstance(v, dict):
                out.append(prefix + (i,))
                out += _paths(v, prefix + (i,))
    return out


def _parent(doc, path):
    for p in path[:-1]:
        doc = doc[p]
    return doc


@st.composite
def broken_documents(draw):
    doc = copy.deepcopy(BASE)
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(doc)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = _parent(doc, path)
        action = draw(st.sampled_from(["delete", "replace", "replace", "add"]))
        if action == "delete":
            del parent[path[-1]]
        elif action == "replace":
            parent[path[-1]] = draw(JUNK)
        elif isinstance(parent, dict):
            parent[draw(st.sampled_from(["hsig", "widht", "x", "depth", "extra", "law", "cd",
                                         "conditions", "wave_height", "frequencies"]))] = \
                draw(JUNK)
    return doc


def _parse(doc):
    """parse_scenario(doc): a Plan, or the ScenarioError; anything else propagates."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return parse_scenario(doc, file="broken.toml")
        except ScenarioError as err:
            return err


def test_the_base_document_is_valid():
    assert not isinstance(_parse(copy.deepcopy(BASE)), ScenarioError)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(broken_documents())
def test_a_broken_scenario_is_a_scenario_error_or_a_valid_scene(doc):
    out = _parse(doc)
    if isinstance(out, ScenarioError):
        msg = str(out)
        assert msg.startswith("broken.toml: ") and ". Fix: " in msg, msg
        assert isinstance(out, ValueError)
        assert out.key and out.key in msg
    else:
        assert out.x.size >= 2 and out.freq.size >= 1


# --------------------------------------------------------------------------------------------
# the command line
# --------------------------------------------------------------------------------------------
def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(a) for a in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{json.dumps(k)} = {_toml_value(a)}" for k, a in v.items()) + " }"
    raise TypeError(type(v))


def to_toml(doc):
    """A small TOML writer for these documents (tables, arrays of tables, inline tables)."""
    head, tail = [], []
    for k, v in doc.items():
        key = json.dumps(k)
        if isinstance(v, dict):
            tail.append(f"[{key}]")
            tail += [f"{json.dumps(a)} = {_toml_value(b)}" for a, b in v.items()]
        elif isinstance(v, list) and v and all(isinstance(a, dict) for a in v):
            for item in v:
                tail.append(f"[[{key}]]")
                tail += [f"{json.dumps(a)} = {_toml_value(b)}" for a, b in item.items()]
        else:
            head.append(f"{key} = {_toml_value(v)}")
    return "\n".join(head + tail) + "\n"


def test_the_toml_writer_round_trips():
    assert tomllib.loads(to_toml(BASE)) == BASE


def _cli_rejects(tmp_path, text, capsys):
    scen = tmp_path / "bad.toml"
    scen.write_text(text)
    out = tmp_path / "out.nc"
    png = tmp_path / "fig.png"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rc = cli.main(["run", str(scen), "-o", str(out), "--plot", str(png), "-q"])
    err = capsys.readouterr().err
    assert rc == 2, err
    assert "canopy: error: " in err and "Fix: " in err and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.toml"]


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(broken_documents())
def test_a_broken_scenario_on_the_command_line_is_exit_2_and_writes_nothing(
        tmp_path_factory, capsys, doc):
    assume(isinstance(_parse(doc), ScenarioError))
    _cli_rejects(tmp_path_factory.mktemp("cli"), to_toml(doc), capsys)


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(st.data())
def test_corrupted_toml_text_is_exit_2_and_writes_nothing(tmp_path_factory, capsys, data):
    """Characters deleted or inserted anywhere in the file: a TOML syntax error or a schema
    error, reported as such."""
    text = to_toml(BASE)
    i = data.draw(st.integers(0, len(text) - 1))
    n = data.draw(st.integers(1, 8))
    ins = data.draw(st.sampled_from(["", "=", "[", "]", "\"", "{", ",", "x", "-", "1e999", "\n["]))
    bad = text[:i] + ins + text[i + n:]
    try:
        doc = tomllib.loads(bad)
    except tomllib.TOMLDecodeError:
        doc = None
    assume(doc is None or isinstance(_parse(doc), ScenarioError))
    _cli_rejects(tmp_path_factory.mktemp("cli"), bad, capsys)


@pytest.mark.parametrize("doc", [None, 3, [1, 2], "text"])
def test_a_document_that_is_not_a_table_is_a_scenario_error(doc):
    assert isinstance(_parse(doc), ScenarioError)


@given(st.floats(allow_nan=True, allow_infinity=True))
def test_a_number_in_a_message_reads_back_as_toml_to_the_same_number(x):
    """Messages quote values as TOML (canopy.errors.format_value): any float, subnormals such
    as 5e-324 included (hypothesis found one that raised ZeroDivisionError), reads back with
    tomllib as the same number."""
    from canopy.errors import format_value

    text = format_value(x)
    back = tomllib.loads(f"v = {text}")["v"]
    assert (math.isnan(x) and math.isnan(back)) or back == x, text
    assert format_value(5e-324) == "5e-324" and format_value(2.5e-5) == "2.5e-5"
