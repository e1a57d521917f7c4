#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job with its embedded defaults: the
# planning service on 127.0.0.1:8080 (flags and PUSHMOG_* variables change that; see --help).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh"
exec "$root/build/server/pushmog-server" "$@"
