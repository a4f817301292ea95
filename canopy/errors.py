"""Input errors and warnings that name the file, the key path, the value and the fix."""
from __future__ import annotations

import warnings


class ScenarioError(ValueError):
    """Bad input, raised before any computation.

    ``str(err)`` reads ``"<file>: <key> = <value>: <problem>. Fix: <fix>"`` (the file part only
    when the input came from a scenario file).
    """

    def __init__(self, key, value, problem, fix="", file=None):
        self.key = key
        self.value = value
        self.problem = problem
        self.fix = fix
        self.file = file
        super().__init__(self._text())

    def _text(self):
        head = f"{self.file}: " if self.file else ""
        val = "" if self.value is _MISSING else f" = {format_value(self.value)}"
        fix = self.fix or f"set {self.key} to a valid value (schema: docs/scenarios.md)"
        problem = str(self.problem).rstrip()
        # a problem that is a question or a sentence already has its stop
        stop = "" if problem.endswith((".", "?", "!")) else "."
        return f"{head}{self.key}{val}: {problem}{stop} Fix: {fix}"

    def with_file(self, file):
        """The same error attributed to scenario file ``file``."""
        return ScenarioError(self.key, self.value, self.problem, self.fix, file=str(file))

    def prefixed(self, prefix):
        """The same error with ``prefix`` prepended to the key path."""
        return ScenarioError(f"{prefix}{self.key}", self.value, self.problem, self.fix, self.file)


class CanopyInputWarning(UserWarning):
    """A suspicious but possible input value (e.g. a very soft Young's modulus)."""


def format_value(value):
    """A value as the user wrote it in TOML (``true``, ``"flat"``, ``[1, 2]``,
    ``{ cd = 1.0 }``), never a Python or numpy repr (``np.float64(nan)``, ``{'cd': 1.0}``)."""
    if value is _MISSING:
        return repr(value)
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        value = value.tolist()      # numpy scalars and arrays -> Python objects
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "(none)"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, dict):
        inner = ", ".join(f"{k} = {format_value(v)}" for k, v in value.items())
        return "{ " + inner + " }" if inner else "{}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(format_value(v) for v in value) + "]"
    if isinstance(value, float):
        if value != value:
            return "nan"
        if value in (float("inf"), float("-inf")):
            return "inf" if value > 0 else "-inf"
        text = repr(value)              # the shortest text that reads back as the same number
        if "e" in text or abs(value) >= 1e6:
            # the fewest mantissa digits that read back as the same number (formatted by
            # Python, so subnormals such as 5e-324 need no division by 10**exp)
            for digits in range(0, 17):
                mantissa, exp = f"{value:.{digits}e}".split("e")
                if float(f"{mantissa}e{exp}") == value:
                    break
            text = f"{mantissa}e{int(exp)}"
        return text
    return str(value)


class _Missing:
    def __repr__(self):
        return "<missing>"


_MISSING = _Missing()
MISSING = _MISSING


def check_number(key, value, lo=None, hi=None, lo_open=True, unit="", fix="", type_fix=None,
                 range_fix=None):
    """``float(value)``, or a :class:`ScenarioError` for key path ``key``: not a number (bools
    and strings are not), not finite, or outside ``lo < value <= hi`` (``lo <= value`` with
    ``lo_open=False``). The problem is worded by :func:`blade.checks.range_text` (with ``unit``);
    the fix is ``fix`` if given, else ``type_fix`` / "give a finite number" / ``range_fix``."""
    from blade.checks import check_numbers, range_text

    v = check_numbers(value, lo, hi, lo_open)
    if v.ok and not isinstance(v.value, float):
        v = check_numbers(None)   # an array where one number belongs
    if v.ok:
        return v.value
    if v.problem == "type":
        raise ScenarioError(key, value, "must be a number", fix or type_fix or
                            "give a number in SI units")
    if v.problem == "finite":
        raise ScenarioError(key, v.value, "must be finite", fix or "give a finite number")
    if v.problem == "low":
        rng = range_text(lo, None, lo_open, unit=unit)
    else:
        rng = range_text(None, hi, unit=unit)
    raise ScenarioError(key, v.value, f"must be {rng}", fix or (range_fix or "").format(rng=rng))


def warn_input(key, value, problem, fix="", file=None, stacklevel=3):
    """Emit a :class:`CanopyInputWarning` worded like :class:`ScenarioError`."""
    msg = ScenarioError(key, value, problem, fix, file)._text()
    warnings.warn(msg, CanopyInputWarning, stacklevel=stacklevel)


def print_warnings(caught):
    """Print warnings recorded by ``warnings.catch_warnings(record=True)`` for the command line:
    each once, as a sentence with its category (:func:`blade.console.warning_lines`)."""
    from blade.console import print_warnings as _print

    _print(caught, "canopy")
