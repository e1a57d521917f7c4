#!/bin/sh
# POST /v1/pushes of a scene request: the fork pushes of its clusters, {policy, clusters, pushes,
# metrics}.
# Usage: pushes.sh [SCENE.json]   (default: tests/data/scene-small.json)
set -eu
. "$(dirname -- "$0")/curl_setup.sh"
pushmog_curl -H 'Content-Type: application/json' --data-binary "@${1:-$data/scene-small.json}" \
  "$PUSHMOG_URL/v1/pushes"
