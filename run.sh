#!/usr/bin/env bash
# Quick start, main job: set up, build, and open the explorer window; with no display,
# render the explorer headless and say where the picture went.
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
exec build/bin/sss-explorer "$@"
