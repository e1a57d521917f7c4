#!/usr/bin/env bash
# Configures and builds everything (Release) into build/. Extra arguments go to cmake.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release "$@" > /dev/null
# Two jobs on two cores; the one CGAL translation unit alone needs about 2 GB.
cmake --build "$root/build" -j "${PUSHMOG_JOBS:-2}"
