"""Fixtures of the Python package's tests: the repository's files and the gatebot CLI to
compare with (``GATEBOT_BIN``, else the workspace's release or debug build)."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


def _cli_path():
    given = os.environ.get("GATEBOT_BIN")
    if given:
        return Path(given)
    for build in ("release", "debug"):
        path = ROOT / "target" / build / "gatebot"
        if path.exists():
            return path
    return None


@pytest.fixture(scope="session")
def cli():
    """Runs the gatebot CLI: ``cli(*args)`` returns the completed process."""
    path = _cli_path()
    if path is None or not path.exists():
        if os.environ.get("CI") == "true":
            pytest.fail("no gatebot binary: set GATEBOT_BIN or build the workspace")
        pytest.skip("no gatebot binary: set GATEBOT_BIN or build the workspace")

    def run(*args, check=True):
        done = subprocess.run([str(path), *map(str, args)], capture_output=True, text=True)
        if check and done.returncode != 0:
            raise AssertionError(f"gatebot {' '.join(map(str, args))}: {done.stderr}")
        return done

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """``cli_json(*args)``: the CLI's ``--json`` output, parsed."""
    return lambda *args: json.loads(cli(*args, "--json").stdout)


@pytest.fixture(scope="session")
def root():
    return ROOT
