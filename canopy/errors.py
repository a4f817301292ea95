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
        val = "" if self.value is _MISSING else f" = {self.value!r}"
        fix = self.fix or f"set {self.key} to a valid value (schema: docs/scenarios.md)"
        fix = f". Fix: {fix}"
        return f"{head}{self.key}{val}: {self.problem}{fix}"

    def with_file(self, file):
        """The same error attributed to scenario file ``file``."""
        return ScenarioError(self.key, self.value, self.problem, self.fix, file=str(file))

    def prefixed(self, prefix):
        """The same error with ``prefix`` prepended to the key path."""
        return ScenarioError(f"{prefix}{self.key}", self.value, self.problem, self.fix, self.file)


class CanopyInputWarning(UserWarning):
    """A suspicious but possible input value (e.g. a very soft Young's modulus)."""


class _Missing:
    def __repr__(self):
        return "<missing>"


_MISSING = _Missing()
MISSING = _MISSING


def warn_input(key, value, problem, fix="", file=None, stacklevel=3):
    """Emit a :class:`CanopyInputWarning` worded like :class:`ScenarioError`."""
    msg = ScenarioError(key, value, problem, fix, file)._text()
    warnings.warn(msg, CanopyInputWarning, stacklevel=stacklevel)


def print_warnings(caught):
    """Print warnings recorded by ``warnings.catch_warnings(record=True)`` for the command line."""
    import sys
    for w in caught:
        print(f"canopy: warning: {w.message}", file=sys.stderr)
