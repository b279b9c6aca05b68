"""walkrun — plan, sample, verify and simulate humanoid walking, running and the transitions between them.

A thin Python layer over walkrun's C++ library (the pybind11 module walkrun._walkrun). The planner is the thesis'
closed-form DCM/VRP walking and biologically inspired running planner, C² through every gait change.

    >>> import numpy as np, walkrun
    >>> scenario = walkrun.load_scenario("scenarios/thesis.yaml")
    >>> plan = walkrun.plan(scenario)
    >>> s = plan.sample(np.arange(0.0, plan.duration, 0.001))
    >>> s.com.shape                                # (n, 3): CoM position per sample (m)
    >>> walkrun.verify(plan).passed                # the certificates of `walkrun verify`
    >>> plan.save("plan.json"); walkrun.load_plan("plan.json")   # evaluates bit for bit as `plan`

Errors: ScenarioError (invalid input; .field, .expected, .got), PlanningError (a valid scenario the planner cannot
follow; .sequence, .where, .reason, .limit) and PlanFormatError (a bad plan.json; .path, .field) subclass ValueError;
FileError subclasses OSError. docs/python.md has a complete example; docs/formats.md the file formats.
"""

import math as _math
import json as _json
import numbers as _numbers
import os as _os

from ._errors import FileError, PlanFormatError, PlanningError, ScenarioError
from ._results import Simulation, Verification
from . import _walkrun
from ._walkrun import Phase, Plan, Samples, Scenario

__version__ = _walkrun.__version__
#: Gait names; Samples.gait holds indices into this tuple.
GAITS = ("stand", "walk", "run")
#: Phase-kind names; Samples.phase holds indices into this tuple.
PHASES = ("stand", "double_support", "single_support", "stance", "flight")

__all__ = [
    "FileError", "GAITS", "PHASES", "Phase", "Plan", "PlanFormatError", "PlanningError", "Samples", "Scenario",
    "ScenarioError", "Simulation", "Verification", "load_plan", "load_scenario", "plan", "sample_times", "simulate",
    "verify",
]


def load_scenario(path):
    """Reads and validates a scenario YAML file (docs/formats.md).

    Args:
        path: the file (str or os.PathLike).
    Returns:
        walkrun.Scenario.
    Raises:
        ScenarioError: an invalid scenario; .field names the field (e.g. ``sequences[1].footsteps[0].foot``),
            .path the file, and str(error) is ``FILE: FIELD: what is wrong (got X)`` as the CLI prints it.
        FileError: the file cannot be read.
    """
    path = _os.fspath(path)
    try:
        return _walkrun.load_scenario(path)
    except ScenarioError as e:
        e.path = path
        e.args = (f"{path}: {e}",)
        raise


def _yaml_flow(value, where):
    """`value` as YAML flow text (JSON-like; numbers in round-trip form, non-finite as .nan/.inf)."""
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_json.dumps(str(k))}: {_yaml_flow(v, f'{where}.{k}' if where else str(k))}"
                               for k, v in value.items()) + "}"
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):  # NumPy arrays and scalars
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml_flow(v, f"{where}[{i}]") for i, v in enumerate(value)) + "]"
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, _numbers.Integral):
        return str(int(value))
    if isinstance(value, _numbers.Real):
        v = float(value)
        if _math.isnan(v):
            return ".nan"
        if _math.isinf(v):
            return ".inf" if v > 0 else "-.inf"
        return repr(v)
    if isinstance(value, str):
        return _json.dumps(value)
    raise TypeError(f"Scenario.from_dict: {where or 'the scenario'}: expected a dict, list, number, string, bool or "
                    f"None, got {type(value).__name__}")


def _scenario_from_dict(d):
    """A validated scenario from a dict shaped like the YAML file (docs/formats.md).

    The dict is written as YAML flow text and parsed by the same parser as load_scenario, so the validation and
    every message are those of the YAML path (unknown, missing and mistyped keys included).

        >>> walkrun.Scenario.from_dict({"sequences": [{"gait": "walk", "footsteps": [
        ...     {"foot": "right", "position": [0.3, -0.1, 0.0]}, {"foot": "left", "position": [0.6, 0.1, 0.0]}]}]})

    Raises:
        ScenarioError: as load_scenario (without a path); TypeError for a value YAML cannot hold.
    """
    if not isinstance(d, dict):
        raise TypeError(f"Scenario.from_dict: expected a dict, got {type(d).__name__}")
    return _walkrun.parse_scenario(_yaml_flow(d, ""), "<dict>")


Scenario.from_dict = staticmethod(_scenario_from_dict)


def _as_scenario(scenario):
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, (str, _os.PathLike)):
        return load_scenario(scenario)
    if isinstance(scenario, dict):
        return Scenario.from_dict(scenario)
    raise TypeError(f"expected a walkrun.Scenario, a scenario file path or a dict, got {type(scenario).__name__}")


def plan(scenario):
    """Plans a scenario: walk, run and their transitions, from standing to standing, in one sparse solve.

    The same planner as ``walkrun plan SCENARIO --out DIR`` (thesis ch. 3-6): timeline, vertical plan, the global
    horizontal system (KLU), then the evaluable plan. The result is immutable and thread-safe.

    Args:
        scenario: a walkrun.Scenario (load_scenario, Scenario.from_dict), a scenario file path, or a dict.
    Returns:
        walkrun.Plan with
          - duration (s), phases (list of walkrun.Phase: start, end, gait, phase, supports, support_feet, sequence,
            focus, apex_target), constants (mass, gravity, vrp_height, b, foot size), global_system;
          - sample(times) -> walkrun.Samples: every trajectory.csv quantity as a named (n, 3) NumPy array (com,
            com_velocity, com_acceleration, dcm, vrp, ecmp, leg_force, left_foot, right_foot, ...), computed in C++;
          - save(path) -> plan.json that walkrun.load_plan (and walkrun::load_plan in C++) evaluates bit for bit.
    Raises:
        ScenarioError: the scenario is invalid (when given as a path or dict).
        PlanningError: the scenario is valid but not plannable; .sequence and .where name the sequence and stance,
            .limit the limit that was hit.

    Example:
        >>> plan = walkrun.plan(walkrun.load_scenario("scenarios/walk.yaml"))
        >>> s = plan.sample(np.linspace(0.0, plan.duration, 1000))
        >>> s.dcm[:, 0]          # DCM x (m)
    """
    return _walkrun.plan(_as_scenario(scenario))


def load_plan(path):
    """Reads a plan saved by Plan.save or ``walkrun plan`` (plan.json, schema_version 1) without re-planning.

    The loaded plan evaluates bit for bit as the one that was saved (every coefficient is stored in round-trip form).

    Raises:
        PlanFormatError: not a loadable plan.json; .field names the JSON path (e.g. ``phases[3].segment.x[2]``),
            .expected and .got say what is wrong.
        FileError: the file cannot be read.
    """
    return _walkrun.load_plan(_os.fspath(path))


def sample_times(duration, dt):
    """The sample times of trajectory.csv: k·dt for k·dt <= duration, plus the final time when off the grid (s)."""
    return _walkrun.sample_times(duration, dt)


_VERIFY_OPTIONS = {"ode": True, "solvers": True, "quadrature": True, "symbolic": True, "symbolic_samples": 100}


def verify(target, **options):
    """Verifies a plan or a scenario; returns a walkrun.Verification (.passed, .failures and every figure).

    verify(plan): the certificates of the plan alone (walkrun::certify) — continuity at every phase boundary, the
    transition conditions (1)-(8), apex per flight, focus per stance, rest at both ends, and the feasibility figures,
    each with its bound; no options.

    verify(scenario, ode=True, solvers=True, quadrature=True, symbolic=True, symbolic_samples=100): plans the scenario
    and runs the whole suite of ``walkrun verify`` (certificates, CVODE, every solver route, adaptive quadrature,
    GiNaC re-derivations); Verification.report is then verify.json in full.

    Raises:
        ScenarioError, PlanningError: as walkrun.plan (for a scenario); TypeError for an unknown option.
    """
    if isinstance(target, Plan):
        if options:
            raise TypeError(f"verify(plan) takes no options (got {', '.join(sorted(options))}); "
                            "pass a scenario for the cross-checks")
        return Verification(_walkrun.certify(target))
    unknown = set(options) - set(_VERIFY_OPTIONS)
    if unknown:
        raise TypeError(f"verify() got unexpected options {sorted(unknown)} (options: {', '.join(_VERIFY_OPTIONS)})")
    o = dict(_VERIFY_OPTIONS, **options)
    return Verification(_walkrun.verify_scenario(_as_scenario(target), bool(o["ode"]), bool(o["solvers"]),
                                                 bool(o["quadrature"]), bool(o["symbolic"]),
                                                 int(o["symbolic_samples"])))


def simulate(scenario, robot=None, **options):
    """Simulates the robot following the plan of a scenario (Simbody, whole-body QP controller; thesis ch. 7-8).

    As ``walkrun simulate SCENARIO --no-render``: stands `settle` s in the start state, follows the plan in the
    closed loop of issue 18 (replanning from the measured state at every touchdown and past 1 cm of DCM error, with
    step adjustment; docs/replanning.md), or open loop as the thesis with ``replan=False`` (``--no-replan``), stands
    `hold` s more (or stops at `stop_time`). A fall ends the run and is reported (Simulation.fell), never raised.
    The closed loop replans from the scenario: a walkrun.Plan (e.g. loaded from plan.json) carries none, so it needs
    ``replan=False``.

    Args:
        scenario: a walkrun.Scenario, a scenario file path, a dict, or a walkrun.Plan.
        robot: a URDF file (default: the shipped Toro-like sim/models/toro.urdf).
        **options: replan (bool, default True; False: --no-replan), step_adjust (bool, default True in the closed
            loop; False: --no-step-adjust), step_timing (bool, default True with step adjustment; False:
            --no-step-timing), pushes (a list of (t, fx, fy, fz, duration): --push, N and s, world
            frame, on the torso's mass centre), mass_error (F: --mass-error), floor_errors (a list of (K, dz):
            --floor-error, m), delay (s: --delay), stop_time (plan time to stop at, s), settle (s, default 0.5),
            hold (s, 0.5), control_period
            (s, 1e-3), integrator_accuracy (1e-2), contact_fade (s, 0.01), frame_period (s, 0.02),
            max_wall_seconds (1800), torque_limits (bool: enforce the URDF torque limits, as --torque-limits),
            joint_stops (bool, default True: stops at the URDF position ranges; False: --no-joint-stops).
    Returns:
        walkrun.Simulation: .summary (sim.json's figures: rms_mm, max_mm, peak_torque, fell, realtime_factor, ...),
        .columns (sim.csv's columns as (n,) arrays: t, ref_com_x, ..., tau_<joint>, q_<joint>), .joint_names, .fell.
    Raises:
        ScenarioError, PlanningError: as walkrun.plan; ValueError for inconsistent options or an unusable robot;
        TypeError for an unknown option.
    """
    if isinstance(scenario, Plan):
        s, p, name = None, scenario, "<plan>"
    else:
        s = _as_scenario(scenario)
        p, name = plan(s), s.source
    summary, columns, joints = _walkrun.simulate(p, "" if robot is None else _os.fspath(robot), name, dict(options), s)
    return Simulation(summary, columns, joints)
