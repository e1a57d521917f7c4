#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (ctest: unit and property suites).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh"
cd "$root/build"
ctest --output-on-failure -j "${PUSHMOG_JOBS:-2}" "$@"
