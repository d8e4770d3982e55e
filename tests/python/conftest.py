"""Shared fixtures of the Python module's tests (tests/python/, docs/python.md).

ctest runs them with PYTHONPATH at build/python, GRANLC_BINARY (the granlc executable the
module is compared with) and GRANLC_SOURCE_DIR (tests/CMakeLists.txt).
"""
import json
import os
import subprocess

import pytest

BINARY = os.environ.get("GRANLC_BINARY", "build/granlc")
SOURCE_DIR = os.environ.get("GRANLC_SOURCE_DIR", ".")
CALIBRATION = os.path.join(SOURCE_DIR, "data", "calibration-spheroids.h5")


class Cli:
    """The granlc executable, run as a separate process."""

    def __init__(self, directory):
        self.directory = directory

    def run(self, *args, out=None):
        """(exit status, summary dict or None, stderr text, output path)."""
        out = out or os.path.join(self.directory, f"cli-{len(os.listdir(self.directory))}.h5")
        p = subprocess.run([BINARY, *args, "--json", "--quiet", "--out", out],
                           capture_output=True, text=True, check=False)
        summary = json.loads(p.stdout.splitlines()[-1]) if p.returncode == 0 else None
        return p.returncode, summary, p.stderr, out

    def ok(self, *args, out=None):
        status, summary, err, path = self.run(*args, out=out)
        assert status == 0, err
        return summary, path

    def error_message(self, *args):
        """The CLI's message for an input error (exit 2), without the 'granlc CMD: error: '."""
        status, _, err, _ = self.run(*args)
        assert status == 2, err
        line = [x for x in err.splitlines() if ": error: " in x][-1]
        return line.split(": error: ", 1)[1]


@pytest.fixture
def cli(tmp_path):
    return Cli(str(tmp_path))


@pytest.fixture(scope="session")
def dem_run(tmp_path_factory):
    """A tiny granlc dem run file (400 spheres, strain 1; about 2 s)."""
    path = str(tmp_path_factory.mktemp("dem") / "run.h5")
    subprocess.run([BINARY, "dem", "--grains", "400", "--strain-end", "1", "--strain-stats", "0.5",
                    "--snapshots", "10", "--inertial-number", "0.3", "--out", path, "--quiet"],
                   check=True, capture_output=True)
    return path
