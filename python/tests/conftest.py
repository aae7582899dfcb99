"""Shared by the Python tests: where the sources and the program are.

CTest runs them twice (tests/test_python.sh): with the build tree's package
(PYTHONPATH=build/python) and with the one installed into a temporary
prefix; GLISSANDO_CLI names the program of the same build."""
import os
import subprocess

import pytest

SOURCE = os.environ.get("GLISSANDO_SOURCE_DIR",
                        os.path.dirname(os.path.dirname(os.path.dirname(
                            os.path.abspath(__file__)))))
EXAMPLE = os.path.join(SOURCE, "examples", "pitch_raise.csv")


@pytest.fixture
def cli():
    path = os.environ.get("GLISSANDO_CLI")
    if not path or not os.access(path, os.X_OK):
        pytest.skip("GLISSANDO_CLI (the glissando program) not given")

    def run(*args):
        return subprocess.run([path] + [str(a) for a in args], check=True,
                              capture_output=True, text=True)
    return run


def numbers(path, column):
    """The text of column in a CSV file glissando wrote, row by row."""
    with open(path) as f:
        rows = [line.rstrip("\n").split(",") for line in f
                if not line.startswith("#")]
    i = rows[0].index(column)
    return [r[i] for r in rows[1:]]
