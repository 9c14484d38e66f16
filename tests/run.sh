#!/usr/bin/env bash
# run.sh - the test command: installs what is missing, builds into
# ${BUILD_DIR:-build} and runs the whole suite.
set -euo pipefail
cd "$(dirname "$0")/.."
.ci/install-deps.sh
BUILD_DIR=${BUILD_DIR:-build}
[ -f "$BUILD_DIR/build.ninja" ] || meson setup "$BUILD_DIR" >/dev/null
meson compile -C "$BUILD_DIR"
meson test -C "$BUILD_DIR" --print-errorlogs
