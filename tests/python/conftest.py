"""Fixtures of the Python module's tests: the module from the build tree (PYTHONPATH), the CLI
binary beside it (ROUGHGAS_BINARY) and the project's scenarios and data (ROUGHGAS_SOURCE_DIR)."""
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("ROUGHGAS_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("ROUGHGAS_BINARY", str(SOURCE / "build" / "roughgas"))
DROP57 = str(SOURCE / "data" / "scenarios" / "drop57.toml")
DROP57_DATA = str(SOURCE / "data" / "measured" / "drop57.csv")

# drop57 cut short: 1 s of 20 samples keeps each run well under a second.
SHORT = {"run.duration": 1.0, "run.samples": 20, "run.realizations": 2, "output.histogram_times": [0.0, 1.0]}


def cli(*args, expect=0):
    """Runs the CLI binary; returns (status, stdout, stderr), asserting the status."""
    done = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True, cwd=SOURCE)
    assert done.returncode == expect, done.stderr
    return done.returncode, done.stdout, done.stderr


def cli_error(*args):
    """The message of a CLI call that refuses its input (status 2), without 'roughgas: error: '."""
    _, _, err = cli(*args, expect=2)
    prefix = "roughgas: error: "
    assert err.startswith(prefix), err
    return err[len(prefix):].rstrip("\n")


def set_args(overrides):
    """--set options of a dict of dotted keys, the values as TOML."""
    out = []
    for key, value in overrides.items():
        out += ["--set", f"{key}={value}"]
    return out


@pytest.fixture(autouse=True)
def in_source_dir(monkeypatch):
    # Relative data paths (data.file) resolve as the CLI's do from the project's root.
    monkeypatch.chdir(SOURCE)
