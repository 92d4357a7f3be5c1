"""roughgas.fit and compare return what `roughgas fit` writes into diagnosis.json and `roughgas
compare` into summary.json, from a file and from arrays."""
import json

import pytest

import roughgas
from conftest import DROP57, DROP57_DATA, SHORT, cli, set_args
from test_errors import seed_columns, seed_header

# The theory as the inner model, one candidate: a fit of a few seconds.
FIT = {"model": "theory", "candidates": ["rolling_resistance"], "max_effects": 1}


@pytest.fixture(scope="module")
def cli_diagnosis(tmp_path_factory):
    out = tmp_path_factory.mktemp("fit")
    cli("fit", "-q", "--data", DROP57_DATA, "--model", "theory", "--candidates", "rolling_resistance", "--max-effects", 1,
        "-o", out)
    return json.loads((out / "diagnosis.json").read_text())


def test_fit_of_a_file_is_the_clis(cli_diagnosis):
    assert roughgas.fit(DROP57_DATA, **FIT) == cli_diagnosis


def test_fit_of_arrays_is_the_clis(cli_diagnosis):
    got = roughgas.fit(seed_columns(), header=seed_header(), **FIT)
    assert got == cli_diagnosis
    assert set(got["baseline"]["fitted"]) >= {"contact.normal_restitution"}


def test_fit_with_config_set_and_fix_is_the_clis(tmp_path):
    cli("fit", "-q", "--data", DROP57_DATA, "--config", DROP57, "--set", "contact.tangential_restitution=0.3", "--fix",
        "contact.normal_restitution=0.8", "--model", "theory", "--candidates", "rolling_resistance", "--max-effects", 1,
        "-o", tmp_path)
    expected = json.loads((tmp_path / "diagnosis.json").read_text())
    got = roughgas.fit(DROP57_DATA, config=DROP57, set={"contact.tangential_restitution": 0.3},
                       fix={"contact.normal_restitution": 0.8}, **FIT)
    assert got == expected
    assert "contact.normal_restitution" not in got["baseline"]["fitted"]


def test_compare_is_the_clis(tmp_path):
    cli("compare", "-q", DROP57, "--models", "theory", *set_args(SHORT), "-o", tmp_path)
    expected = json.loads((tmp_path / "summary.json").read_text())
    s = roughgas.Scenario.load(DROP57, set=SHORT)
    assert roughgas.compare(s, models=["theory"]) == expected
    assert roughgas.compare(s, models=["theory"], data=s.data.file) == expected


def test_fit_with_a_freed_parameter_is_the_clis(tmp_path):
    cli("fit", "-q", "--data", DROP57_DATA, "--free", "contact.tangential_restitution", "--model", "theory",
        "--candidates", "rolling_resistance", "--max-effects", 1, "-o", tmp_path)
    expected = json.loads((tmp_path / "diagnosis.json").read_text())
    got = roughgas.fit(DROP57_DATA, free=["contact.tangential_restitution"], **FIT)
    assert got == expected
    assert "contact.tangential_restitution" in got["baseline"]["fitted"]


def test_compare_by_default_runs_the_clis_models(tmp_path):
    # The project's own models, as `roughgas compare` without --models: not LAMMPS.
    cli("compare", "-q", DROP57, *set_args(SHORT), "-o", tmp_path)
    expected = json.loads((tmp_path / "summary.json").read_text())
    got = roughgas.compare(roughgas.Scenario.load(DROP57, set=SHORT))
    assert without_timings(got) == without_timings(expected)
    assert set(got["scenarios"]["drop57"]["models"]) == {"edmd", "dem", "theory"}


def without_timings(summary):
    """summary.json less the wall-clock seconds, which differ from run to run."""
    if isinstance(summary, dict):
        return {k: without_timings(v) for k, v in summary.items() if k != "wall_seconds"}
    if isinstance(summary, list):
        return [without_timings(v) for v in summary]
    return summary


def test_compare_of_arrays_is_the_clis(tmp_path):
    cli("compare", "-q", DROP57, "--models", "theory", *set_args(SHORT), "-o", tmp_path)
    expected = json.loads((tmp_path / "summary.json").read_text())
    expected["scenarios"]["drop57"]["data"]["file"] = "<arrays>"  # the data's name, as in the messages
    s = roughgas.Scenario.load(DROP57, set=SHORT)
    assert roughgas.compare(s, models=["theory"], data=seed_columns(), header=seed_header()) == expected
