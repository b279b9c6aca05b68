"""Plan.save / walkrun.load_plan: a saved plan evaluates as the original without re-planning (required: within 1e-15;
achieved: bit for bit), and the CLI's plan.json loads to the CLI's trajectory.csv."""
import json

import numpy as np
import pytest

import walkrun
from conftest import SCENARIO_DIR, SCENARIOS, cli_plan, read_trajectory_csv

QUANTITIES = ("com", "com_velocity", "com_acceleration", "dcm", "dcm_velocity", "vrp", "ecmp", "leg_force",
              "left_foot", "left_foot_velocity", "left_foot_acceleration", "right_foot", "right_foot_velocity",
              "right_foot_acceleration", "left_contact", "right_contact", "gait", "phase", "phase_index")


def probe_times(plan):
    """A 1 ms grid, every phase boundary with its neighbouring doubles, and seeded random times beyond both ends."""
    t = [np.array(walkrun.sample_times(plan.duration, 0.001))]
    for p in plan.phases:
        t.append(np.array([p.start, p.end, np.nextafter(p.start, -1.0), np.nextafter(p.end, 1e9)]))
    t.append(np.random.default_rng(19).uniform(-0.5, plan.duration + 0.5, 5000))
    return np.concatenate(t)


@pytest.mark.parametrize("scenario", SCENARIOS, ids=lambda p: p.stem)
def test_saved_plan_evaluates_bit_for_bit(scenario, tmp_path):
    plan = walkrun.plan(scenario)
    path = tmp_path / "plan.json"
    plan.save(path)
    loaded = walkrun.load_plan(path)
    assert loaded.duration == plan.duration and len(loaded.phases) == len(plan.phases)
    assert loaded.constants == plan.constants
    t = probe_times(plan)
    a, b = plan.sample(t), loaded.sample(t)
    for q in QUANTITIES:
        # No tolerance (the requirement is 1e-15): plan.json holds every double in shortest round-trip form and the
        # loader rebuilds with the planner's own arithmetic, so equality is exact; a 1e-12 change is caught below.
        assert np.array_equal(getattr(a, q), getattr(b, q)), q
    # The certificates read phases, focus points, apex targets and robot bounds: the same figures for both.
    assert walkrun.verify(loaded).report == walkrun.verify(plan).report | {"scenario": str(path)}
    # Saving the loaded plan writes the same document (without the global system, which a loaded plan lacks).
    again = json.loads(loaded.to_json())
    first = json.loads(path.read_text())
    first.pop("global_system")
    assert again == first


def test_a_changed_coefficient_changes_the_samples(tmp_path):
    # The comparison above can fail: one stance coefficient moved by 1e-12 moves the samples.
    plan = walkrun.plan(SCENARIO_DIR / "thesis.yaml")
    doc = json.loads(plan.to_json())
    k = next(i for i, p in enumerate(doc["phases"]) if p["phase"] == "stance")
    doc["phases"][k]["segment"]["x"][4] += 1e-12
    (tmp_path / "changed.json").write_text(json.dumps(doc))
    changed = walkrun.load_plan(tmp_path / "changed.json")
    t = probe_times(plan)
    assert not np.array_equal(plan.sample(t).com, changed.sample(t).com)


@pytest.mark.parametrize("scenario", SCENARIOS, ids=lambda p: p.stem)
def test_cli_plan_json_loads_to_the_cli_trajectory(scenario):
    # Two programs: `walkrun plan` wrote both files; the Python loader reads plan.json alone.
    d = cli_plan(scenario)
    loaded = walkrun.load_plan(d / "plan.json")
    assert loaded.global_system is None
    header, cells = read_trajectory_csv(d / "trajectory.csv")
    s = loaded.sample(np.array([float(c) for c in cells["t"]]))
    for name in header[3:]:
        # %.17g round-trips, so the parsed CSV equals the samples exactly.
        assert np.array_equal(s.column(name), np.array([float(c) for c in cells[name]])), name
    assert list(s.column("phase")) == cells["phase"]
