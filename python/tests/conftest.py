"""Shared fixtures of the Python package's tests: the vibroforce command
that the results are compared with (VIBROFORCE_CLI, set by meson test) and
a way to run it with --json."""
import json
import math
import os
import subprocess

import pytest

CLI = os.environ.get("VIBROFORCE_CLI", "vibroforce")
SOURCE = os.environ.get("VIBROFORCE_SOURCE",
                        os.path.dirname(os.path.dirname(os.path.dirname(__file__))))


def run_cli(*args, check=True):
    """The CLI's JSON object for `vibroforce ARGS --json`."""
    p = subprocess.run([CLI, *map(str, args), "--json"], capture_output=True, text=True,
                       timeout=300)
    if check and p.returncode not in (0, 3):
        raise AssertionError(f"{args}: exit {p.returncode}: {p.stderr}")
    return json.loads(p.stdout), p.returncode, p.stderr


def same(cli_value, py_value):
    """A JSON value (null for NaN, and for an unbounded k_c's inf) equals a
    Python one to the last digit: the CLI prints 17 significant digits,
    which read back to the same double."""
    if cli_value is None:
        return isinstance(py_value, float) and not math.isfinite(py_value)
    if isinstance(cli_value, bool):
        return bool(py_value) == cli_value
    if isinstance(cli_value, (int, float)):
        return float(py_value) == float(cli_value)
    return str(py_value) == cli_value


@pytest.fixture
def cli():
    return run_cli
