"""Bad input raises exoforge.InputError (a ValueError) with the message the CLI prints after
`error: ` for the same input."""

from __future__ import annotations

import pytest

import exoforge
from conftest import DATA, cli_error


def _raises(call) -> str:
    with pytest.raises(exoforge.InputError) as e:
        call()
    assert isinstance(e.value, ValueError)
    return str(e.value)


def test_body_mass_out_of_range():
    want = cli_error("torques", "--sex", "male", "--stature-m", "1.8", "--mass-kg", "-5")
    got = _raises(lambda: exoforge.torques(person=exoforge.Person(sex="male", stature_m=1.8, mass_kg=-5.0)))
    assert got == want and "allowed" in got


def test_missing_motion_file(tmp_path):
    path = str(tmp_path / "nope.csv")
    want = cli_error("torques", "--motion", path, "--sex", "male", "--stature-m", "1.8", "--mass-kg", "80")
    assert _raises(lambda: exoforge.motion.load(path)) == want
    assert _raises(lambda: exoforge.torques(person=exoforge.Person("male", 1.8, 80.0), motion=path)) == want


def test_person_not_fully_given_for_a_motion_without_a_subject():
    want = cli_error("torques", "--motion", "children-walking-6-9", "--cycle-duration-s", "0.9")
    got = _raises(
        lambda: exoforge.torques(motion=exoforge.motion.load("children-walking-6-9", cycle_duration_s=0.9))
    )
    assert got == want


def test_bad_exoskeleton_file(tmp_path):
    exo = tmp_path / "exo.toml"
    exo.write_text("name = 'x'\n[frame]\nthigh_mass_kg = -1\n")
    want = cli_error("torques", "--exo", str(exo))
    assert _raises(lambda: exoforge.torques(exoskeleton=exo)) == want
    assert str(exo) in want


def test_bad_design_config(tmp_path):
    cfg = tmp_path / "design.toml"
    cfg.write_text("[selection]\nmax_iterations = 0\n")
    want = cli_error("design", "--config", str(cfg), "--no-progress")
    assert _raises(lambda: exoforge.design(cfg)) == want


def test_bad_hydraulic_pressure():
    want = cli_error("hydraulic", "--pressure-MPa=-3")
    assert _raises(lambda: exoforge.hydraulic(pressure_MPa=-3.0)) == want


def test_missing_control_config(tmp_path):
    path = tmp_path / "none.toml"
    want = cli_error("control", "simulate", "--config", str(path))
    assert _raises(lambda: exoforge.control.simulate(path)) == want


def test_unknown_control_experiment():
    config = DATA / "examples" / "control_knee_lower_limb.toml"
    want = cli_error("control", "simulate", "--config", str(config), "--experiment", "nope")
    assert _raises(lambda: exoforge.control.simulate(config, experiment="nope")) == want


def test_population_input_errors():
    want = cli_error("population", "--sample", "10", "--shard", "3/2", "--part", "/tmp/x.json")
    assert _raises(lambda: exoforge.population(sample=10, shard=(3, 2))) == want
    want = cli_error("population", "--sample", "0")
    assert _raises(lambda: exoforge.population(sample=0)) == want


def test_catalog_bad_filter_and_unknown_kind():
    want = cli_error("catalog", "list", "--where", "mass_kg <")
    assert _raises(lambda: exoforge.Catalog().list(where="mass_kg <")) == want
    want = cli_error("catalog", "list", "--kind", "teapot")
    assert _raises(lambda: exoforge.Catalog().list(kind="teapot")) == want


def test_python_argument_errors_are_input_errors():
    assert "allowed: right, left" in _raises(lambda: exoforge.motion.load("winter-walking", side="up"))
    assert "allowed: dynamic, static" in _raises(lambda: exoforge.torques(mode="fast"))
    assert "allowed: mass, price, margin" in _raises(lambda: exoforge.design(rank_by="colour"))
