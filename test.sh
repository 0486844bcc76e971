#!/usr/bin/env bash
# Quick start, tests: set up, build, and run the whole suite through CTest.
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
