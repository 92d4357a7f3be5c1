"""roughgas.Scenario against the CLI's parser: the resolved TOML `roughgas run` stores in its
output, attribute access to the schema's keys, and round trips through TOML and dicts."""
import h5py
import pytest

import roughgas
from conftest import DROP57, SHORT, cli, set_args


def test_resolved_toml_is_the_clis(tmp_path):
    out = tmp_path / "a.h5"
    cli("run", "-q", "--model", "theory", DROP57, *set_args(SHORT), "-o", out)
    with h5py.File(out) as f:
        stored = f["parameters"].attrs["scenario_toml"]
    stored = stored.decode() if isinstance(stored, bytes) else stored
    assert roughgas.Scenario.load(DROP57, set=SHORT).to_toml() == stored


def test_attributes_read_the_file_and_its_defaults():
    s = roughgas.Scenario.load(DROP57, set={"particles.count": 20})
    assert s.name == "drop57"
    assert s.particles.count == 20
    assert s.contact.normal_restitution == 0.8
    assert s.contact.tangential == "coulomb"
    assert s.box.size == [0.30, 0.30, 0.40]
    assert s.output.histogram_times == [0.0, 1.0, 5.0]
    assert s.run.spacing == "log"
    assert s.compare.interval_window is None  # a schema key drop57 leaves unset
    assert "normal_restitution" in dir(s.contact)


def test_setting_a_key_parses_again():
    s = roughgas.Scenario.load(DROP57)
    s.contact.normal_restitution = 0.7
    s.run.duration = 6
    assert s.contact.normal_restitution == 0.7
    assert s.overrides == ["contact.normal_restitution=0.7", "run.duration=6"]
    # The same scenario as the CLI's --set gives.
    assert s.to_toml() == roughgas.Scenario.load(DROP57, set={"contact.normal_restitution": 0.7,
                                                             "run.duration": 6}).to_toml()


def test_round_trips():
    s = roughgas.Scenario.load(DROP57, set={"effects.rolling_resistance.coefficient": 1e-6, "dem.sensor_particles": [0, 3]})
    assert roughgas.Scenario.from_toml(s.to_toml()).to_toml() == s.to_toml()
    d = roughgas.Scenario.from_dict(s.to_dict(), name="drop57")
    assert d.to_toml() == s.to_toml()
    assert d.to_dict() == s.to_dict()
    assert d.effects.rolling_resistance.coefficient == 1e-6


def test_an_unknown_attribute_names_the_allowed_keys():
    s = roughgas.Scenario.load(DROP57)
    with pytest.raises(AttributeError, match="unknown key 'contact.normal_restitusion'.*normal_restitution"):
        s.contact.normal_restitusion
