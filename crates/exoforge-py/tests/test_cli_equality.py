"""The package's results equal the CLI's JSON for the same inputs (1e-12): both make the same
exoforge-study call, so they are the same numbers."""

from __future__ import annotations

import numpy as np
import pytest

import exoforge
from conftest import DATA, assert_same, cli_json, column

PEOPLE = [
    (("--sex", "male", "--stature-m", "1.8", "--mass-kg", "80"), exoforge.Person(sex="male", stature_m=1.8, mass_kg=80.0)),
    (("--sex", "female", "--stature-m", "1.65", "--mass-kg", "60"), exoforge.Person(sex="female", stature_m=1.65, mass_kg=60.0)),
]


@pytest.mark.parametrize("motion", ["winter-walking", "running"])
@pytest.mark.parametrize("person", range(len(PEOPLE)))
@pytest.mark.parametrize("exo", [None, "example"])
def test_torques_equal_the_cli(motion, person, exo):
    flags, p = PEOPLE[person]
    exo_flags = ("--exo", exo) if exo else ()
    want = cli_json("torques", "--motion", motion, *flags, *exo_flags)
    got = exoforge.torques(person=p, motion=exoforge.motion.load(motion), exoskeleton=exo)
    table = got.table()
    assert table.columns == want["columns"]
    for name in want["columns"]:
        assert_same(list(table[name]), column(want["rows"], name), name)
    d = got.to_dict()
    for key in ("stride", "joints", "ground", "ground_scaling", "masses"):
        assert_same(d[key], want["metadata"][key], key)
    assert got.peak_abs_torque_Nm == want["metadata"]["peak_abs_torque_Nm"]
    assert want["notes"][: len(got.notes)] == got.notes
    assert want["title"].endswith(got.motion)


def test_trial_subject_and_paper_method_equal_the_cli():
    want = cli_json("torques")
    got = exoforge.torques()
    assert_same(list(got.table()["hip_torque_Nm"]), column(want["rows"], "hip_torque_Nm"))
    want = cli_json("torques", "--method", "kavalieros2022", "--sex", "male", "--stature-m", "1.8", "--mass-kg", "80")
    got = exoforge.torques(person=PEOPLE[0][1], method="kavalieros2022")
    assert got.power_W is None
    for name in ("hip_torque_Nm", "knee_torque_Nm", "ankle_torque_Nm"):
        assert_same(list(got.table()[name]), column(want["rows"], name), name)


def test_torques_are_numpy_arrays_and_a_dataframe():
    t = exoforge.torques(person=PEOPLE[0][1])
    assert isinstance(t.torque_Nm, np.ndarray) and t.torque_Nm.shape == (len(t.time_s), 3)
    np.testing.assert_allclose(t.power_W, t.torque_Nm * t.velocity_radps, rtol=0, atol=0)
    df = t.to_pandas()
    assert list(df.columns[:4]) == ["time_s", "gait_cycle_pct", "phase", "support_share"]
    assert float(df["hip_torque_Nm"].abs().max()) == t.peak_abs_torque_Nm["hip"]


def _without_run_time(meta):
    return {k: v for k, v in meta.items() if k != "run_time_s"}


@pytest.mark.parametrize("config", [None, DATA / "examples" / "design.toml"])
def test_design_equals_the_cli(config):
    args = ("--config", str(config)) if config else ()
    want = cli_json("design", "--no-progress", *args)
    got = exoforge.design(config)
    assert_same(got.rows, want["rows"])
    assert_same(_without_run_time(got.metadata), _without_run_time(want["metadata"]))
    assert got.title == want["title"]
    timed = lambda notes: [n for n in notes if not n.startswith("run time")]  # noqa: E731
    assert timed(got.notes) == timed(want["notes"])
    # The checks are objects; the chosen candidate's are the CLI's.
    for joint, meta in zip(got.joints, want["metadata"]["joints"]):
        chosen = meta["chosen"]
        if chosen is None:
            assert joint.checks == []
            continue
        assert [c.name for c in joint.checks] == [c["name"] for c in chosen["checks"]]
        for c, w in zip(joint.checks, chosen["checks"]):
            assert_same(
                [c.value, c.limit, c.margin, c.unit, c.status, c.missing, c.note],
                [w["value"], w["limit"], w["margin"], w["unit"], w["status"], w["missing"], w["note"]],
                c.name,
            )
        assert all(c.status != "fail" for c in joint.checks) or not got.verified


def test_hydraulic_equals_the_cli():
    flags, p = PEOPLE[0]
    want = cli_json("hydraulic", *flags, "--exo", "example")
    got = exoforge.hydraulic(person=p, exoskeleton="example")
    assert_same(got.joints, want["rows"])
    assert_same(got.metadata, want["metadata"])
    assert got.notes == want["notes"]
    assert want["title"].startswith(got.title)
    series = cli_json("hydraulic", *flags, "--exo", "example", "--series")
    assert got.series.columns == series["columns"]
    for name in series["columns"]:
        assert_same(list(got.series[name]), column(series["rows"], name), name)


def test_hydraulic_with_geometry_and_pressure_equals_the_cli():
    geometry = DATA / "examples" / "hydraulic_leg.toml"
    want = cli_json("hydraulic", "--geometry", str(geometry), "--pressure-MPa", "12")
    got = exoforge.hydraulic(geometry=geometry, pressure_MPa=12.0)
    assert_same(got.joints, want["rows"])
    assert got.supply_MPa == 12.0


def test_control_simulate_equals_the_cli():
    config = DATA / "examples" / "control_knee_lower_limb.toml"
    want = cli_json("control", "simulate", "--config", str(config))
    got = exoforge.control.simulate(config)
    assert_same(got.metadata, want["metadata"])
    assert got.notes == want["notes"]
    first = got.experiments[0]
    series = cli_json("control", "simulate", "--config", str(config), "--experiment", first.name, "--series")
    names = [c for c in series["columns"] if c != "experiment"]
    assert first.series.columns == names
    for name in names:
        assert_same(list(first.series[name]), column(series["rows"], name), name)


def test_control_simulate_without_config_is_the_bundled_limpact_example_as_in_the_cli():
    want = cli_json("control", "simulate", "--experiment", "slow")
    got = exoforge.control.simulate(experiment="slow")
    assert_same(got.metadata, want["metadata"])
    assert [e.name for e in got.experiments] == ["slow"]


def test_population_equals_the_cli():
    want = cli_json("population", "--sample", "3000", "--seed", "7", "--no-progress", "--actuators-for", "male,1.738,85")
    got = exoforge.population(sample=3000, seed=7, actuators_for=("male", 1.738, 85.0))
    assert_same(got.statistics, want["metadata"]["statistics"])
    assert_same(got.coverage, want["metadata"]["coverage"])
    assert got.subjects == want["metadata"]["subjects"] == 3000
    # The CLI adds its run time and threads; every other note is the same.
    assert got.notes == [n for n in want["notes"] if " subjects in " not in n]
    assert _without_run_time(got.metadata) == _without_run_time(want["metadata"])
    df = got.to_pandas()
    assert set(df["group"]) == {"female", "male", "all"}


def test_population_of_women_with_an_exoskeleton_and_limits_equals_the_cli(tmp_path):
    limits = {"hip": {"peak_torque_Nm": 90.0, "rms_torque_Nm": 40.0}, "knee": {"peak_power_W": 150.0}}
    path = tmp_path / "actuators.json"
    import json

    path.write_text(json.dumps(limits))
    exo = DATA / "examples" / "exo_lower_limb.toml"
    want = cli_json("population", "--sample", "500", "--sex", "female", "--source", "ansur", "--exo", str(exo), "--actuators", str(path), "--coverage", "0.9", "--no-progress")
    got = exoforge.population(sample=500, sex="female", source="ansur", exoskeleton=exo, actuators=limits, coverage=0.9)
    assert_same(got.statistics, want["metadata"]["statistics"])
    assert_same(got.coverage, want["metadata"]["coverage"])


def test_catalog_list_equals_the_cli():
    want = cli_json("catalog", "list", "--kind", "motor", "--columns", "all")
    got = exoforge.Catalog().list(kind="motor")
    for name in want["columns"]:
        assert_same(list(got[name]), column(want["rows"], name), name)
    filtered = cli_json("catalog", "list", "--where", "mass_kg < 1", "--kind", "gearbox", "--columns", "part")
    assert list(exoforge.Catalog().list(kind="gearbox", where="mass_kg < 1")["part"]) == column(filtered["rows"], "part")


def test_catalog_add_import_export_on_the_same_file_as_the_cli(tmp_path):
    cat = exoforge.Catalog(tmp_path / "c.sqlite")
    added = cat.add(
        {"part": "py-test-motor", "manufacturer": "Test", "nominal_torque_mNm": 444, "mass_g": 500, "source": "pytest"},
        kind="brushless",
    )
    assert added["part"] == "py-test-motor" and added["nominal_torque_Nm"] == pytest.approx(0.444, rel=1e-12)
    assert added["mass_kg"] == pytest.approx(0.5, rel=1e-12) and added["origin"] == "user"
    shown = cli_json("catalog", "--catalog", str(tmp_path / "c.sqlite"), "list", "--kind", "motor", "--columns", "part,nominal_torque_Nm")
    assert "py-test-motor" in column(shown["rows"], "part")
    # Export from Python and from the CLI: the same file.
    n = cat.export_csv(tmp_path / "py.csv", kind="motor")
    cli_json("catalog", "--catalog", str(tmp_path / "c.sqlite"), "export", str(tmp_path / "cli.csv"), "--kind", "motor")
    assert (tmp_path / "py.csv").read_text() == (tmp_path / "cli.csv").read_text()
    assert n == len(shown["rows"])
    # And it imports back into another catalog, replacing what is there.
    other = exoforge.Catalog(tmp_path / "d.sqlite")
    summary = other.import_csv(tmp_path / "py.csv", kind="motor", replace=True)
    assert summary["rows"] == n
    assert list(other.list(kind="motor")["part"]) == list(cat.list(kind="motor")["part"])
