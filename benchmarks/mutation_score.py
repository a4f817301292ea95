"""Mutation score of the physics and I/O modules: how many small deliberate bugs the tests catch.

A small self-written mutator (no mutmut or cosmic-ray: neither copes with numba kernels and this
layout offline). Each mutant changes one token of one module in a copy of the tree -- an
arithmetic, comparison, boolean or bitwise operator, a number (``n -> n + 1``), ``True``/
``False``, a string compared against (``"hrms" -> "XXhrms"``), ``min``/``max``,
``minimum``/``maximum``, ``any``/``all``, or an ``if`` condition made ``False`` (a check or a
branch removed) -- and the test files of that module are run on it (``pytest -x``). A mutant is
*killed* when they fail (or time out), *survived* when they pass. Survivors are listed with
their place; the ones that change no behaviour (equivalent mutants) are judged by hand and
listed in ``docs/testing.md``.

Not mutated: docstrings and other strings not compared against, f-strings (message wording),
annotations, ``__all__``, ``stacklevel=`` and ``cache=`` (numba's disk cache) values, lines
marked ``# pragma: no mutate``. The
tests run with ``NUMBA_BOUNDSCHECK=1``, so a mutant that makes a kernel index past an array
fails instead of reading whatever memory lies beyond it.

Run by hand, not in CI (an hour or more; on one core, niced)::

    nice -n 10 python benchmarks/mutation_score.py                 # every module group
    nice -n 10 python benchmarks/mutation_score.py canopy/waves    # one group
    python benchmarks/mutation_score.py --list                     # groups, files, mutants

Output: one line per module group ``<group>: killed K of M (P %)``, the survivors, and last a
line ``killed K of M`` over all groups run. ``--json PATH`` writes every mutant's outcome;
``--resume PATH`` (one or more) reuses the killed mutants of such files (same source, same
mutant), so a rerun after new tests only runs the survivors and the new mutants. The file is
rewritten after every mutant, so a run stopped part-way resumes from where it stopped.

Needs only the project's test dependencies (pytest, hypothesis); nothing to install. The
hypothesis tests run with the profile ``mutation`` of ``tests/conftest.py`` (no example
database, derandomized), so a mutant's outcome does not depend on the mutants before it.
"""
from __future__ import annotations

import argparse
import ast
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: module group -> (source files, test files or node ids run on each of its mutants)
GROUPS = {
    "canopy/dissipation": (["canopy/dissipation/vegetation.py", "canopy/dissipation/breaking.py",
                            "canopy/dissipation/friction.py"],
                           ["tests/canopy/test_dissipation.py",
                            "tests/canopy/test_flume_friction.py"]),
    "canopy/waves": (["canopy/waves.py"], ["tests/canopy/test_waves.py"]),
    "canopy/elements": (["canopy/elements.py"],
                        ["tests/canopy/test_elements.py", "tests/canopy/test_transect_odes.py",
                         "tests/canopy/test_vegetation_options.py",
                         "tests/canopy/test_suspended.py"]),
    "canopy/drag_laws": (["canopy/drag_laws.py"], ["tests/canopy/test_drag_laws.py"]),
    "blade/tables lookup": (["blade/tables/lookup.py", "blade/tables/_lookup_kernel.py"],
                            ["tests/blade/test_tables_interpolation.py",
                             "tests/blade/test_tables_properties.py",
                             "tests/blade/test_tables.py::test_lookup_broadcasts_numpy_and_"
                             "xarray_and_flags_extrapolation",
                             "tests/blade/test_tables.py::test_lookup_rejects_bad_input",
                             "tests/blade/test_tables.py::test_dimensional_helper_matches_groups",
                             "tests/blade/test_tables.py::test_direct_lookup_solves_caches_and_"
                             "keys_on_settings"]),
    "blade/coefficients": (["blade/coefficients.py"], ["tests/blade/test_coefficients.py"]),
    "canopy/scenario": (["canopy/scenario.py"],
                        ["tests/canopy/test_scenario.py",
                         "tests/canopy/test_scenario_properties.py",
                         "tests/canopy/test_scenario_key_paths.py"]),
}

_BINOPS = {ast.Add: ("+", "-"), ast.Sub: ("-", "+"), ast.Mult: ("*", "/"), ast.Div: ("/", "*"),
           ast.Pow: ("**", "*"), ast.FloorDiv: ("//", "/"), ast.Mod: ("%", "//"),
           ast.BitOr: ("|", "&"), ast.BitAnd: ("&", "|"), ast.RShift: (">>", "<<"),
           ast.LShift: ("<<", ">>")}
_CMPOPS = {ast.Lt: ("<", "<="), ast.LtE: ("<=", "<"), ast.Gt: (">", ">="), ast.GtE: (">=", ">"),
           ast.Eq: ("==", "!="), ast.NotEq: ("!=", "=="), ast.In: ("in", "not in"),
           ast.NotIn: ("not in", "in"), ast.Is: ("is", "is not"), ast.IsNot: ("is not", "is")}
_SWAP_NAMES = {"min": "max", "max": "min", "minimum": "maximum", "maximum": "minimum",
               "any": "all", "all": "any", "nanmin": "nanmax", "nanmax": "nanmin"}


@dataclass
class Mutant:
    file: str
    start: int          # byte offsets of the replaced span in the file
    end: int
    new: str
    line: int
    what: str

    @property
    def ident(self):
        return f"{self.file}:{self.start}:{self.end}:{self.new}"


def _offsets(src: bytes):
    starts = [0]
    for i, b in enumerate(src):
        if b == 10:
            starts.append(i + 1)
    return starts


class _Finder(ast.NodeVisitor):
    """Collects the mutants of one file as byte spans of its source."""

    def __init__(self, path: str, src: bytes):
        self.path, self.src = path, src
        self.lines = _offsets(src)
        self.out: list[Mutant] = []
        self.skip_lines = {i + 1 for i, line in enumerate(src.split(b"\n"))
                           if b"pragma: no mutate" in line}

    # -- positions
    def _pos(self, lineno, col):
        return self.lines[lineno - 1] + col

    def _start(self, node):
        return self._pos(node.lineno, node.col_offset)

    def _end(self, node):
        return self._pos(node.end_lineno, node.end_col_offset)

    def _add(self, start, end, new, line, what):
        if line in self.skip_lines:
            return
        self.out.append(Mutant(self.path, start, end, new, line, what))

    def _token_between(self, a_end, b_start, token, line, new, what):
        """The operator ``token`` in the gap between two operands (outside parentheses and
        comments)."""
        gap = self.src[a_end:b_start].decode("utf-8")
        # strip comments, keep offsets
        clean = re.sub(r"#[^\n]*", lambda m: " " * len(m.group(0)), gap)
        if token.isalpha() or " " in token:
            pat = r"(?<![\w])" + r"\s+".join(map(re.escape, token.split())) + r"(?![\w])"
        else:
            pat = r"(?<![*/<>=!&|%])" + re.escape(token) + r"(?![*/<>=!&|%])"
        hits = [m for m in re.finditer(pat, clean)]
        if len(hits) != 1:
            return
        m = hits[0]
        s = a_end + len(gap[:m.start()].encode("utf-8"))
        e = a_end + len(gap[:m.end()].encode("utf-8"))
        self._add(s, e, new, line, what)

    # -- what is never mutated
    def visit_Expr(self, node):
        if isinstance(node.value, ast.Constant) and isinstance(node.value.value, str):
            return  # docstring
        self.generic_visit(node)

    def visit_JoinedStr(self, node):
        return  # message wording

    def visit_AnnAssign(self, node):
        if node.value is not None:
            self.visit(node.value)

    def visit_arg(self, node):
        return  # annotations of arguments

    def visit_FunctionDef(self, node):
        for d in node.decorator_list:
            self.visit(d)
        self.visit(node.args)
        for stmt in node.body:
            self.visit(stmt)

    visit_AsyncFunctionDef = visit_FunctionDef

    def visit_Assign(self, node):
        if any(isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets):
            return
        self.generic_visit(node)

    def visit_keyword(self, node):
        if node.arg in ("stacklevel", "cache"):   # where a warning points; numba's disk cache
            return
        self.generic_visit(node)

    def visit_If(self, node):
        t = node.test
        if (isinstance(t, ast.Compare) and isinstance(t.left, ast.Name)
                and t.left.id == "__name__"):
            return
        if not (isinstance(t, ast.Constant)):
            self._add(self._start(t), self._end(t), "False", t.lineno, "if condition -> False")
        self.generic_visit(node)

    # -- operators
    def visit_BinOp(self, node):
        ops = _BINOPS.get(type(node.op))
        if ops:
            tok, new = ops
            self._token_between(self._end(node.left), self._start(node.right), tok,
                                node.lineno, new, f"{tok} -> {new}")
        self.generic_visit(node)

    def visit_AugAssign(self, node):
        ops = _BINOPS.get(type(node.op))
        if ops:
            tok, new = ops
            self._token_between(self._end(node.target), self._start(node.value), tok + "=",
                                node.lineno, new + "=", f"{tok}= -> {new}=")
        self.generic_visit(node)

    def visit_UnaryOp(self, node):
        s = self._start(node)
        if isinstance(node.op, ast.USub):
            self._add(s, s + 1, "", node.lineno, "-x -> x")
        elif isinstance(node.op, ast.Not):
            self._add(s, self._start(node.operand), "", node.lineno, "not x -> x")
        elif isinstance(node.op, ast.Invert):
            self._add(s, s + 1, "", node.lineno, "~x -> x")
        self.generic_visit(node)

    def visit_Compare(self, node):
        prev = node.left
        for op, right in zip(node.ops, node.comparators):
            tok, new = _CMPOPS[type(op)]
            self._token_between(self._end(prev), self._start(right), tok, node.lineno, new,
                                f"{tok} -> {new}")
            prev = right
        for c in [node.left] + node.comparators:
            if isinstance(c, ast.Constant) and isinstance(c.value, str):
                self._add(self._start(c), self._end(c), repr("XX" + c.value), c.lineno,
                          f"{c.value!r} -> {'XX' + c.value!r}")
        self.generic_visit(node)

    def visit_BoolOp(self, node):
        tok, new = ("and", "or") if isinstance(node.op, ast.And) else ("or", "and")
        for a, b in zip(node.values, node.values[1:]):
            self._token_between(self._end(a), self._start(b), tok, node.lineno, new,
                                f"{tok} -> {new}")
        self.generic_visit(node)

    def visit_Constant(self, node):
        v = node.value
        s, e = self._start(node), self._end(node)
        if isinstance(v, bool):
            self._add(s, e, str(not v), node.lineno, f"{v} -> {not v}")
        elif isinstance(v, int):
            self._add(s, e, str(v + 1), node.lineno, f"{v} -> {v + 1}")
        elif isinstance(v, float):
            self._add(s, e, repr(v + 1.0), node.lineno, f"{v!r} -> {v + 1.0!r}")

    def visit_Call(self, node):
        f = node.func
        if isinstance(f, ast.Name) and f.id in _SWAP_NAMES:
            self._add(self._start(f), self._end(f), _SWAP_NAMES[f.id], f.lineno,
                      f"{f.id} -> {_SWAP_NAMES[f.id]}")
        elif isinstance(f, ast.Attribute) and f.attr in _SWAP_NAMES:
            e = self._end(f)
            self._add(e - len(f.attr), e, _SWAP_NAMES[f.attr], f.end_lineno,
                      f".{f.attr} -> .{_SWAP_NAMES[f.attr]}")
        self.generic_visit(node)


def find_mutants(relpath: str, root: Path = ROOT) -> list[Mutant]:
    src = (root / relpath).read_bytes()
    finder = _Finder(relpath, src)
    finder.visit(ast.parse(src))
    seen, out = set(), []
    for m in sorted(finder.out, key=lambda m: (m.start, m.end, m.new)):
        if m.ident in seen:
            continue
        seen.add(m.ident)
        mutated = src[:m.start] + m.new.encode() + src[m.end:]
        try:
            compile(mutated, relpath, "exec")
        except SyntaxError:
            continue
        out.append(m)
    return out


# --------------------------------------------------------------------------------------------
class Sandbox:
    """A copy of the project (and a link to ../shared) in which one file at a time is mutated."""

    def __init__(self):
        self.dir = Path(tempfile.mkdtemp(prefix="mutation_score_"))
        self.repo = self.dir / "repo"
        ignore = shutil.ignore_patterns("__pycache__", ".hypothesis", ".pytest_cache", "*.nc.partial")
        self.repo.mkdir()
        for name in ("blade", "canopy", "tests", "scenarios", "pyproject.toml"):
            src = ROOT / name
            if src.is_dir():
                shutil.copytree(src, self.repo / name, ignore=ignore)
            elif src.exists():
                shutil.copy2(src, self.repo / name)
        shared = ROOT.parent / "shared"
        if shared.exists():
            (self.dir / "shared").symlink_to(shared)
        # bounds checks in the numba kernels: a mutant that indexes past an array fails instead
        # of reading whatever lies beyond it
        self.env = {**os.environ, "PYTHONPATH": str(self.repo), "PYTHONDONTWRITEBYTECODE": "1",
                    "NUMBA_CACHE_DIR": str(self.dir / "numba_cache"), "MPLBACKEND": "Agg",
                    "NUMBA_BOUNDSCHECK": "1"}
        self.fork = False

    def preload(self):
        """Import the third-party stack once here, so that each mutant's test run is a fork of
        this process that imports only the project (from the sandbox) -- a second or two saved
        per mutant. The project itself is never imported here."""
        os.environ.update({k: self.env[k] for k in ("NUMBA_CACHE_DIR", "MPLBACKEND",
                                                    "PYTHONDONTWRITEBYTECODE",
                                                    "NUMBA_BOUNDSCHECK")})
        import numpy, scipy.integrate, scipy.optimize, scipy.stats, scipy.interpolate  # noqa
        import xarray, pandas, numba, matplotlib, hypothesis, pytest  # noqa
        try:
            import wavespectra, h5netcdf  # noqa
        except ImportError:
            pass
        assert not any(m.split(".")[0] in ("blade", "canopy", "tests") for m in sys.modules)
        self.fork = True

    def _pytest_args(self, tests):
        return ["-x", "-q", "-p", "no:cacheprovider", "--hypothesis-profile=mutation", *tests]

    def run_tests(self, tests, timeout):
        t0 = time.perf_counter()
        if self.fork:
            rc = self._run_forked(tests, timeout)
        else:
            cmd = [sys.executable, "-m", "pytest", *self._pytest_args(tests)]
            try:
                rc = subprocess.run(cmd, cwd=self.repo, env=self.env, capture_output=True,
                                    text=True, timeout=timeout).returncode
            except subprocess.TimeoutExpired:
                rc = "timeout"
        return rc, time.perf_counter() - t0

    def _run_forked(self, tests, timeout):
        pid = os.fork()
        if pid == 0:  # child: the tests on the sandbox, output discarded
            try:
                os.chdir(self.repo)
                sys.path.insert(0, str(self.repo))
                fd = os.open(os.devnull, os.O_WRONLY)
                os.dup2(fd, 1)
                os.dup2(fd, 2)
                import pytest
                code = int(pytest.main(self._pytest_args(tests)))
            except BaseException:
                code = 99
            os._exit(code)
        deadline = time.monotonic() + timeout
        while True:
            done, status = os.waitpid(pid, os.WNOHANG)
            if done:
                return os.waitstatus_to_exitcode(status)
            if time.monotonic() > deadline:
                os.kill(pid, 9)
                os.waitpid(pid, 0)
                return "timeout"
            time.sleep(0.05)

    def close(self):
        shutil.rmtree(self.dir, ignore_errors=True)


def _sha(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]


def run_group(name, sandbox, cache, verbose, progress=None):
    files, tests = GROUPS[name]
    present = [t for t in tests if (ROOT / t.split("::")[0]).exists()]
    rc, base = sandbox.run_tests(present, timeout=1800)
    if rc != 0:
        raise SystemExit(f"{name}: the unmutated tests do not pass (pytest exit {rc}); fix that "
                         "first")
    timeout = 4 * base + 30
    results = []
    for f in files:
        target = sandbox.repo / f
        original = target.read_bytes()
        sha = _sha(target)
        mutants = find_mutants(f, sandbox.repo)   # the copy: the tree may change meanwhile
        try:
            for i, m in enumerate(mutants):
                key = f"{sha}:{m.ident}"
                if cache.get(key) == "killed":
                    # the key kept, so that a resumed run can itself be resumed from
                    results.append({**asdict(m), "outcome": "killed", "cached": True,
                                    "key": key})
                    continue
                target.write_bytes(original[:m.start] + m.new.encode() + original[m.end:])
                rc, dt = sandbox.run_tests(present, timeout)
                outcome = "survived" if rc == 0 else "killed"
                results.append({**asdict(m), "outcome": outcome, "rc": rc, "seconds": round(dt, 1),
                                "key": key})
                if verbose:
                    print(f"  [{i + 1}/{len(mutants)}] {f}:{m.line} {m.what}: {outcome} "
                          f"({dt:.1f} s)", flush=True)
                if progress is not None:
                    progress(results)
        finally:
            target.write_bytes(original)
    return results, base


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("groups", nargs="*", help=f"module groups (default all): {', '.join(GROUPS)}")
    ap.add_argument("--list", action="store_true", help="list groups and mutant counts, run nothing")
    ap.add_argument("--json", type=Path, help="write every mutant's outcome here")
    ap.add_argument("--resume", type=Path, action="append", default=[],
                    help="reuse the killed mutants of an earlier --json (may be given several "
                         "times; a group stopped part-way resumes too)")
    ap.add_argument("-v", "--verbose", action="store_true", help="one line per mutant")
    ap.add_argument("--no-fork", action="store_true",
                    help="run each mutant's tests in a fresh interpreter (slower; the default "
                         "forks a process that has imported numpy, scipy, xarray, numba, ...)")
    a = ap.parse_args(argv)
    groups = a.groups or list(GROUPS)
    for g in groups:
        if g not in GROUPS:
            ap.error(f"unknown group {g!r}; choose from {', '.join(GROUPS)}")
    if a.list:
        total = 0
        for g in groups:
            files, tests = GROUPS[g]
            n = sum(len(find_mutants(f)) for f in files)
            total += n
            print(f"{g}: {n} mutants in {', '.join(files)}; tests {' '.join(tests)}")
        print(f"{total} mutants")
        return 0
    cache = {}
    for path in a.resume:
        if path.exists():
            for r in json.loads(path.read_text())["mutants"]:
                if "key" in r and r["outcome"] == "killed":
                    cache[r["key"]] = "killed"
    import signal
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))   # still remove the sandbox
    sandbox = Sandbox()
    if not a.no_fork and hasattr(os, "fork"):
        sandbox.preload()
    allres = []
    summary = {}
    try:
        def write(partial_group=None, partial=()):
            if a.json:
                rows = allres + [{**r, "group": partial_group} for r in partial]
                tmp = a.json.with_name(a.json.name + ".partial")
                tmp.write_text(json.dumps({"summary": summary, "mutants": rows}, indent=1))
                os.replace(tmp, a.json)

        for g in groups:
            t0 = time.perf_counter()
            res, base = run_group(g, sandbox, cache, a.verbose,
                                  progress=lambda rows, g=g: write(g, rows))
            k = sum(r["outcome"] == "killed" for r in res)
            summary[g] = (k, len(res))
            for r in res:
                r["group"] = g
            allres += res
            print(f"{g}: killed {k} of {len(res)} ({100 * k / max(len(res), 1):.1f} %) "
                  f"[tests {base:.0f} s per run, {time.perf_counter() - t0:.0f} s]", flush=True)
            for r in res:
                if r["outcome"] == "survived":
                    line = (sandbox.repo / r["file"]).read_text().splitlines()[r["line"] - 1]
                    line = line.strip()
                    print(f"    survived {r['file']}:{r['line']}  {r['what']}   | {line[:90]}")
            write()
    finally:
        sandbox.close()
    K = sum(k for k, _ in summary.values())
    M = sum(m for _, m in summary.values())
    print(f"killed {K} of {M}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
