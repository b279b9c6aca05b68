#!/usr/bin/env bash
# The main job on the shipped default scenario: installs what is missing, builds Release into
# build/, plans scenarios/walk.yaml and prints where the results are.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
./build/bin/walkrun plan scenarios/walk.yaml --out out/walk
echo "demo: results in $(pwd)/out/walk (trajectory.csv, plan.json)"
