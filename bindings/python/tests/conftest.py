"""Shared fixtures of the walkrun pytest suite (run by CTest as `python_bindings`; see bindings/python/CMakeLists.txt).

The CLI and the shipped scenarios come from the environment CTest sets (WALKRUN_CLI, WALKRUN_SCENARIO_DIR,
WALKRUN_TEST_OUT); run by hand:
    PYTHONPATH=build-py/python WALKRUN_CLI=build-py/bin/walkrun /usr/bin/python3 -m pytest bindings/python/tests
"""
import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
SCENARIO_DIR = pathlib.Path(os.environ.get("WALKRUN_SCENARIO_DIR", ROOT / "scenarios"))
CLI = os.environ.get("WALKRUN_CLI", str(ROOT / "build" / "bin" / "walkrun"))
OUT = pathlib.Path(os.environ.get("WALKRUN_TEST_OUT", "/tmp/walkrun-python-test-out"))
SCENARIOS = sorted(SCENARIO_DIR.glob("*.yaml"))


def run_cli(*args, check=True):
    """Runs the walkrun CLI; returns the CompletedProcess (text)."""
    r = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"walkrun {' '.join(map(str, args))}: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r


_planned = {}


def cli_plan(scenario):
    """The directory where `walkrun plan SCENARIO --out DIR` wrote trajectory.csv and plan.json (once per session)."""
    scenario = pathlib.Path(scenario)
    if scenario not in _planned:
        out = OUT / "cli-plan" / scenario.stem
        run_cli("plan", scenario, "--out", out)
        _planned[scenario] = out
    return _planned[scenario]


def read_trajectory_csv(path):
    """trajectory.csv as (header, {column: list of cell strings}); the provenance comment line is skipped."""
    lines = pathlib.Path(path).read_text().splitlines()
    header = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:] if not line.startswith("#")]
    return header, {name: [r[i] for r in rows] for i, name in enumerate(header)}


def read_json(path):
    return json.loads(pathlib.Path(path).read_text())


@pytest.fixture(scope="session")
def out_dir():
    OUT.mkdir(parents=True, exist_ok=True)
    return OUT


def test_every_shipped_scenario_is_found():
    # The parametrised tests run over SCENARIOS: an empty glob would make them vacuous.
    assert len(SCENARIOS) >= 4, SCENARIO_DIR
    assert pathlib.Path(CLI).exists(), CLI
