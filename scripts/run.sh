#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job with its embedded defaults: for now,
# plan a generated 34-object scene and print the plan as JSON.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh" >&2  # progress on stderr, the plan alone on stdout
exec "$root/build/clients/cli/pushmog" demo "$@"
