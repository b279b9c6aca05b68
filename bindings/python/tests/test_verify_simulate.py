"""walkrun.verify (plan certificates; the full suite of a scenario) against `walkrun verify`'s verify.json, and a
short walkrun.simulate against `walkrun simulate`'s sim.csv / sim.json."""
import json
import math

import numpy as np
import pytest

import walkrun
from conftest import OUT, SCENARIO_DIR, SCENARIOS, cli_plan, read_json, run_cli


@pytest.mark.parametrize("scenario", SCENARIOS, ids=lambda p: p.stem)
def test_plan_certificates_equal_the_cli_verify_json(scenario):
    out = OUT / "cli-verify" / scenario.stem
    r = run_cli("verify", scenario, "--out", out, check=False)
    assert r.returncode in (0, 1), r.stderr
    cli = read_json(out / "verify.json")
    v = walkrun.verify(walkrun.plan(scenario))
    assert v.figures() and len(v.continuity) == len(cli["continuity"])
    # The same certify() on the same plan: every figure, bound and verdict is identical (JSON keeps every bit).
    assert v.continuity == cli["continuity"]
    assert v.conditions == cli["conditions"]
    assert v.feasibility == cli["feasibility"]
    for f in v.figures():
        assert f["passed"] == (f["value"] <= f["bound"]), f
    assert v.passed and cli["passed"], (v.failures, cli["failures"])  # shipped scenarios are certified (verify_* tests)
    # The CLI's verdict adds the cross-checks; the certificates' failures are among its failures.
    assert set(v.failures) <= set(cli["failures"])


def test_verify_fails_a_broken_plan(tmp_path):
    plan = walkrun.plan(SCENARIO_DIR / "thesis.yaml")
    assert walkrun.verify(plan).passed
    doc = json.loads(plan.to_json())
    k = next(i for i, p in enumerate(doc["phases"]) if p["phase"] == "stance")
    doc["phases"][k]["segment"]["x"][0] += 1e-3  # a 1 mm jump of the CoM into this stance
    (tmp_path / "broken.json").write_text(json.dumps(doc))
    v = walkrun.verify(walkrun.load_plan(tmp_path / "broken.json"))
    assert not v.passed
    assert any(f.startswith("jump com ") for f in v.failures), v.failures
    jump = max(f["value"] for f in v.continuity if f["name"] == "com")
    assert math.isclose(jump, 1e-3, rel_tol=1e-9), jump  # the jump is the 1 mm, to rounding of ~1 m positions
    with pytest.raises(TypeError):
        bool(v)


def test_verify_scenario_runs_the_cross_checks():
    v = walkrun.verify(SCENARIO_DIR / "walk.yaml", symbolic=False, solvers=False)
    assert v.passed, v.failures
    assert "ode" in v.report and v.report["ode"]["phases"]
    assert all(p["passed"] for p in v.report["ode"]["phases"])
    assert v.report["symbolic"] == []
    with pytest.raises(TypeError):
        walkrun.verify(SCENARIO_DIR / "walk.yaml", odd=True)
    with pytest.raises(TypeError):
        walkrun.verify(walkrun.plan(SCENARIO_DIR / "walk.yaml"), ode=False)


# Not compared: wall-clock figures, which differ from run to run.
TIMING_KEYS = {"wall_s", "realtime_factor", "qp", "tick_us", "scenario", "provenance", "snapshots", "animation"}


def assert_equals_cli(sim, out):
    """Asserts that a walkrun.Simulation is the run `walkrun simulate … --out OUT` wrote; returns sim.csv's header."""
    lines = (out / "sim.csv").read_text().splitlines()
    header = lines[0].split(",")
    rows = [l.split(",") for l in lines[1:] if not l.startswith("#")]
    assert list(sim.columns) == header
    assert len(rows) == len(sim["t"])
    for i, name in enumerate(header):
        # The CLI prints the shortest round-trip form; the simulation is deterministic (same code, same inputs,
        # one thread), so every value is the same double.
        assert np.array_equal(sim[name], np.array([float(r[i]) for r in rows])), name
    cli = read_json(out / "sim.json")
    for key in cli:
        if key not in TIMING_KEYS:
            assert sim.summary[key] == cli[key], key
    return header


def test_short_simulation_equals_the_cli():
    scenario = SCENARIO_DIR / "walk.yaml"
    out = OUT / "cli-simulate" / "walk"
    run_cli("simulate", scenario, "--stop", "0.3", "--no-render", "--no-replan", "--out", out)  # open loop, as here
    sim = walkrun.simulate(scenario, stop_time=0.3, replan=False)
    assert not sim.fell
    header = assert_equals_cli(sim, out)
    assert header[-1].startswith("q_") and len(sim.joint_names) == sum(h.startswith("tau_") for h in header)
    assert [h[2:] for h in header if h.startswith("q_")] == list(sim.joint_names)
    assert sim["t"][-1] == pytest.approx(0.3, abs=1e-3)  # 1 kHz ticks up to 0.3 s
    with pytest.raises(TypeError, match="unexpected option 'stop'"):
        walkrun.simulate(scenario, stop=0.3)
    # Without the joint stops, as --no-joint-stops: the same run as the CLI's, recorded as such in sim.json.
    run_cli("simulate", scenario, "--stop", "0.3", "--no-render", "--no-replan", "--no-joint-stops", "--out", out)
    free = walkrun.simulate(scenario, stop_time=0.3, replan=False, joint_stops=False)
    assert_equals_cli(free, out)
    assert sim.summary["joint_stops"]["enabled"] and not free.summary["joint_stops"]["enabled"]


def test_closed_loop_with_a_push_equals_the_cli():
    # The default closed loop (replanning, step adjustment) with a 150 N push in the first single support and a
    # 2 ms delay, against `walkrun simulate` with the same options: the same doubles in every column.
    scenario = SCENARIO_DIR / "walk.yaml"
    out = OUT / "cli-simulate" / "walk-pushed"
    run_cli("simulate", scenario, "--stop", "1.4", "--no-render", "--push", "0.9,150,0,0,0.1", "--delay", "0.002",
            "--out", out)
    sim = walkrun.simulate(scenario, stop_time=1.4, pushes=[(0.9, 150.0, 0.0, 0.0, 0.1)], delay=0.002)
    assert not sim.fell
    assert sim.summary["control"] == "replan_step_adjust"
    assert sim.summary["replans"]["count"] > 0  # the push's DCM error replanned (beyond the touchdowns')
    assert_equals_cli(sim, out)
    # The open loop under the same push is another run.
    open_loop = walkrun.simulate(scenario, stop_time=1.4, pushes=[(0.9, 150.0, 0.0, 0.0, 0.1)], delay=0.002,
                                 replan=False)
    assert open_loop.summary["control"] != sim.summary["control"]
    assert not np.array_equal(open_loop["sim_com_x"], sim["sim_com_x"])


def test_closed_loop_options_are_checked():
    scenario = SCENARIO_DIR / "walk.yaml"
    with pytest.raises(ValueError, match="replan: expected a scenario"):
        walkrun.simulate(walkrun.plan(scenario), stop_time=0.1)
    with pytest.raises(ValueError, match="step_adjust: expected the closed loop"):
        walkrun.simulate(scenario, stop_time=0.1, replan=False, step_adjust=True)
    with pytest.raises(ValueError, match="step_timing: expected the closed loop with step adjustment, got "
                                         "step_timing=False with step_adjust=False"):
        walkrun.simulate(scenario, stop_time=0.1, step_adjust=False, step_timing=False)
    assert not walkrun.simulate(scenario, stop_time=0.1, step_timing=False).fell
    with pytest.raises(ValueError, match=r"pushes: expected \(t, fx, fy, fz, duration\)"):
        walkrun.simulate(scenario, stop_time=0.1, pushes=[(0.1, 100.0, 0.0)])
    with pytest.raises(ValueError, match="floor error: expected a footstep"):
        walkrun.simulate(scenario, stop_time=0.1, floor_errors=[(99, 0.01)])
    with pytest.raises(ValueError, match="mass"):
        walkrun.simulate(scenario, stop_time=0.1, mass_error=-1.5)
