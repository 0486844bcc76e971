#!/usr/bin/env bash
# Quick start, main job: set up, build, and print the exact sphere profile of Skin1's
# red channel on a 10 mm sphere beside the dipole.
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
exec build/bin/sss-explorer profile --material Skin1 --channel r --radius 10 \
  --samples 11 --max-distance 10 "$@"
