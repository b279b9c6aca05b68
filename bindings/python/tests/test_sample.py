"""Plan.sample against trajectory.csv written by the CLI, on every shipped scenario, and the Samples API."""
import pathlib
import pydoc

import numpy as np
import pytest

import walkrun
from conftest import SCENARIOS, cli_plan, read_json, read_trajectory_csv


@pytest.mark.parametrize("scenario", SCENARIOS, ids=lambda p: p.stem)
def test_samples_equal_trajectory_csv_to_the_last_printed_digit(scenario):
    header, cells = read_trajectory_csv(cli_plan(scenario) / "trajectory.csv")
    assert header == walkrun.Samples.trajectory_columns
    plan = walkrun.plan(walkrun.load_scenario(scenario))
    times = np.array([float(c) for c in cells["t"]])
    # The CSV's times are walkrun.sample_times(duration, 1 ms), bit for bit.
    assert np.array_equal(times, np.array(walkrun.sample_times(plan.duration, 0.001)))
    s = plan.sample(times)
    assert len(s) == len(times) > 1000
    for name in header:
        got = s.column(name)
        if name in ("gait", "phase"):
            assert list(got) == cells[name], name
            continue
        # No tolerance: the CSV prints 17 significant digits (%.17g), which round-trip a double exactly, so equal
        # digits mean equal values; compare both the printed strings and the parsed numbers.
        printed = ["%.17g" % v for v in got]
        mismatches = [k for k in range(len(printed)) if printed[k] != cells[name][k]]
        assert not mismatches, f"{name}: row {mismatches[0]}: {printed[mismatches[0]]} != {cells[name][mismatches[0]]}"
        assert np.array_equal(got, np.array([float(c) for c in cells[name]])), name


def test_named_arrays_have_the_shapes_and_views_of_trajectory_quantities():
    plan = walkrun.plan(SCENARIOS[0])
    t = np.linspace(-0.1, plan.duration + 0.1, 501)
    s = plan.sample(t)
    for name in ("com", "com_velocity", "com_acceleration", "dcm", "dcm_velocity", "vrp", "ecmp", "leg_force",
                 "left_foot", "left_foot_velocity", "left_foot_acceleration", "right_foot", "right_foot_velocity",
                 "right_foot_acceleration"):
        a = getattr(s, name)
        assert a.shape == (501, 3) and a.dtype == np.float64, name
        assert not a.flags.writeable, name
        assert np.all(np.isfinite(a)), name
    assert np.array_equal(s.times, t)
    assert s.left_contact.dtype == np.bool_ and s.phase_index.shape == (501,)
    # Columns are views of the (n, 3) arrays.
    assert np.array_equal(s.column("dcm_y"), s.dcm[:, 1])
    assert np.array_equal(s.column("force_z"), s.leg_force[:, 2])
    # Before 0 and after the end the robot stands.
    assert s.gait_names()[0] == "stand" and s.phase_names()[-1] == "stand"
    assert walkrun.GAITS[s.gait[250]] in ("walk", "run")
    # eCMP and leg force follow from CoM and VRP: r_ecmp = v − [0 0 Δz], F = m/b² (x − r_ecmp), (3.4)/(3.5). NumPy
    # evaluates the same IEEE operations in the same order as Plan::evaluate_in_phase, so they agree exactly.
    c = plan.constants
    assert np.array_equal(s.ecmp, s.vrp - [0.0, 0.0, c["vrp_height"]])
    assert np.array_equal(s.leg_force, c["mass"] / (c["b"] * c["b"]) * (s.com - s.ecmp))
    with pytest.raises(KeyError):
        s.column("com_w")


def test_sampling_is_independent_of_order_and_matches_single_times():
    plan = walkrun.plan(SCENARIOS[-1])
    rng = np.random.default_rng(19)  # seeded
    t = rng.uniform(-0.5, plan.duration + 0.5, 2000)
    a = plan.sample(t)
    b = plan.sample(np.sort(t))
    order = np.argsort(t)
    assert np.array_equal(a.com[order], b.com) and np.array_equal(a.vrp[order], b.vrp)
    one = plan.sample([t[7]])  # a list is accepted (converted once)
    assert np.array_equal(one.dcm[0], a.dcm[7])


def test_out_is_overwritten_in_place_and_must_fit():
    plan = walkrun.plan(SCENARIOS[0])
    t1 = np.linspace(0.0, plan.duration, 100)
    t2 = t1[::-1].copy()
    s = plan.sample(t1)
    com = s.com
    r = plan.sample(t2, out=s)
    assert np.array_equal(com, plan.sample(t2).com)  # the old view now shows the new samples
    assert np.array_equal(r.com, com)
    with pytest.raises(ValueError, match="expected `out` of 99 samples"):
        plan.sample(t1[:99], out=s)


def test_bad_times_raise_value_error():
    plan = walkrun.plan(SCENARIOS[0])
    with pytest.raises(ValueError, match="1-D"):
        plan.sample(np.zeros((3, 2)))
    with pytest.raises(ValueError, match="NaN at index 2"):
        plan.sample([0.0, 0.1, float("nan")])


@pytest.mark.parametrize("scenario", SCENARIOS, ids=lambda p: p.stem)
def test_phases_match_plan_json_of_the_cli(scenario):
    plan = walkrun.plan(scenario)
    doc = read_json(cli_plan(scenario) / "plan.json")
    assert len(plan.phases) == len(doc["phases"])
    assert plan.duration == doc["duration"]
    for p, d in zip(plan.phases, doc["phases"]):
        assert (p.start, p.end, p.gait, p.phase) == (d["t0"], d["t1"], d["gait"], d["phase"])
        assert p.supports.shape == (len(d["support"]), 3)
        assert np.array_equal(p.supports.reshape(-1, 3), np.array(d["support"], dtype=float).reshape(-1, 3))
        assert p.support_feet == d["support_feet"] and p.sequence == d["sequence"]
        assert (p.focus is None) == (d["focus"] is None) and (p.apex_target is None) == (d["apex_target"] is None)
    assert plan.global_system == doc["global_system"]


def test_help_is_useful():
    text = pydoc.render_doc(walkrun.plan, renderer=pydoc.plaintext)
    for words in ("Plans a scenario", "Returns", "sample(times)", "PlanningError", "Example"):
        assert words in text, words
    assert "trajectory.csv" in pydoc.render_doc(walkrun.Plan.sample, renderer=pydoc.plaintext)
    for obj in (walkrun.load_scenario, walkrun.load_plan, walkrun.verify, walkrun.simulate, walkrun.Samples,
                walkrun.Scenario.from_dict, walkrun.ScenarioError, walkrun.Verification, walkrun.Simulation):
        assert obj.__doc__ and len(obj.__doc__) > 40, obj
