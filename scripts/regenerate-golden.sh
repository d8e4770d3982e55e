#!/usr/bin/env bash
# Rewrites tests/golden/*.h5 from the current build (tests/golden/test_golden.cpp says what each
# file is). Run it only when a change alters results on purpose, and say in the commit
# message which change and why; a reorganisation or refactoring must leave them as they are.
#   scripts/regenerate-golden.sh [BUILD_DIR]     (default build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
cmake --build "$build" --target granlc test_golden -j"$(nproc)"
GRANLC_REGENERATE_GOLDEN=1 "$build"/tests/test_golden --gtest_filter='Outputs/Golden.*'
ls -l tests/golden
