#!/usr/bin/env bash
# The main job on the shipped default scenario: installs what is missing, builds Release into
# build/, plans scenarios/thesis.yaml (walk, run, walk, run, walk) and prints where the results are.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
./build/bin/walkrun plan scenarios/thesis.yaml --out out/thesis
echo "demo: results in $(pwd)/out/thesis (trajectory.csv, plan.json)"
./build/bin/walkrun verify scenarios/thesis.yaml --out out/thesis --report
echo "report: $(pwd)/out/thesis/report.html ($(pwd)/out/thesis/report.pdf)"
