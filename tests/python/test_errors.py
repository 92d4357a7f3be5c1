"""Errors a user can fix reach Python as roughgas.InputError (a ValueError) carrying the CLI's
message: a value out of range, a typo of a key, a bad line of a scenario file, bad measured data."""
import h5py
import numpy as np
import pytest

import roughgas
from conftest import DROP57, DROP57_DATA, SOURCE, cli_error


def message(call):
    with pytest.raises(roughgas.InputError) as e:
        call()
    assert isinstance(e.value, ValueError)
    return str(e.value)


@pytest.mark.parametrize("override,value", [
    ("contact.normal_restitution", 1.5),
    ("contact.normal_restitusion", 0.5),
    ("run.samples", 1.5),
    ("box.boundary", "open"),
    ("particles.count", 100000),
])
def test_set_messages_are_the_clis(override, value):
    text = f'"{value}"' if isinstance(value, str) else value
    expected = cli_error("run", "-q", DROP57, "--set", f"{override}={text}", "-o", "/tmp/unused.h5")
    assert message(lambda: roughgas.Scenario.load(DROP57, set={override: value})) == expected


def test_an_attribute_is_refused_with_the_clis_message():
    s = roughgas.Scenario.load(DROP57)
    expected = cli_error("run", "-q", DROP57, "--set", "contact.normal_restitution=1.5", "-o", "/tmp/unused.h5")
    assert message(lambda: setattr(s.contact, "normal_restitution", 1.5)) == expected
    assert s.contact.normal_restitution == 0.8  # left as it was


def test_a_file_line_is_named(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(open(DROP57).read().replace("count = 57", "count = -57"))
    expected = cli_error("run", "-q", bad, "-o", tmp_path / "x.h5")
    assert f"{bad}:" in expected and "particles.count = -57" in expected
    assert message(lambda: roughgas.Scenario.load(bad)) == expected


def seed_columns():
    """The columns of drop57's data, read with NumPy: the '#' lines, the column line, the rows."""
    lines = open(DROP57_DATA).read().splitlines()
    skip = sum(line.startswith("#") for line in lines)
    values = np.loadtxt(DROP57_DATA, delimiter=",", skiprows=skip + 1)
    return dict(zip(lines[skip].split(","), values.T))


def seed_header():
    header = {}
    for line in open(DROP57_DATA):
        if line.startswith("# ") and ":" in line:
            key, value = line[2:].split(":", 1)
            header[key.strip()] = value.strip()
    return header


def test_bad_arrays_are_refused_as_a_bad_file(tmp_path):
    columns = seed_columns()
    columns["translational_energy_sigma"][3] = 0.0
    path = tmp_path / "bad.h5"
    with h5py.File(path, "w") as f:
        f.attrs["format"] = "roughgas measured-data v1"
        for key, value in seed_header().items():
            f.attrs[key] = value
        for name, values in columns.items():
            f[name] = values
    expected = cli_error("fit", "--data", path, "-o", tmp_path / "fit")
    assert "(row 3): translational_energy_sigma = 0 is zero" in expected
    got = message(lambda: roughgas.fit(columns, header=seed_header()))
    assert got == expected.replace(str(path), "<arrays>")


def test_a_missing_header_key_is_named():
    header = seed_header()
    del header["mass"]
    assert "missing header key 'mass'" in message(lambda: roughgas.fit(seed_columns(), header=header))


def test_an_unknown_model_lists_the_models():
    got = message(lambda: roughgas.run(roughgas.Scenario.load(DROP57), model="md"))
    assert "md" in got and all(m in got for m in roughgas.models())


def test_a_dict_is_named_as_the_source():
    got = message(lambda: roughgas.Scenario.from_dict({"particles": {"count": 57}}))
    assert got.startswith("<dict>: missing required key 'box.size'"), got


@pytest.mark.parametrize("value", ["x", 2])
def test_fixed_values_are_refused_with_the_clis_message(value):
    expected = cli_error("fit", "--data", DROP57_DATA, "--fix", f"contact.normal_restitution={value}")
    got = message(lambda: roughgas.fit(DROP57_DATA, model="theory", fix={"contact.normal_restitution": value}))
    assert got == expected


def test_a_watchdogs_stop_is_a_watchdog_alarm():
    # parabolic120 with the design speed of its fastest sphere at the start: the drive heats the
    # spheres to impacts the DEM's time step was not designed for (as cli.reliability).
    s = roughgas.Scenario.load(str(SOURCE / "data" / "scenarios" / "parabolic120.toml"),
                               set={"dem.max_impact_speed": 0.07, "run.duration": 1.0, "compare.steady_start": 0.5,
                                    "compare.interval_window": [0.2, 0.8]})
    with pytest.raises(roughgas.WatchdogAlarm, match="overlapped") as e:
        roughgas.run(s, model="dem")
    assert isinstance(e.value, RuntimeError)
