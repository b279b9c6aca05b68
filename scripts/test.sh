#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, runs CTest; non-zero exit on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh --test
./scripts/build.sh
cd build
ctest --output-on-failure -j"$(nproc)"
# The mutation score of the verifier (tests/mutation_test.cpp writes it; docs/verification.md, "Mutation testing").
cat mutation-score.txt
