#!/usr/bin/env bash
# The main job of the README: installs what is missing, builds the command line (host-release) and runs
# `irbnav selfcheck`: synthetic motion through the strapdown core, its error printed. Later issues
# replace this with the replay demo on a real walk.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset host-release > /dev/null
cmake --build --preset host-release --target irbnav
build/host-release/tools/irbnav/irbnav selfcheck "$@"
