#!/bin/sh
# POST /v1/render of a scene request: the service plans it and answers the drawing of the plan as
# SVG (image/svg+xml). A body with `plan` beside the scene, or a plan answer of an image, is drawn
# as it is instead.
# Usage: render-svg.sh [SCENE.json] > plan.svg   (default: tests/data/scene-small.json)
set -eu
. "$(dirname -- "$0")/curl_setup.sh"
pushmog_curl -H 'Content-Type: application/json' --data-binary "@${1:-$data/scene-small.json}" \
  "$PUSHMOG_URL/v1/render?format=svg"
