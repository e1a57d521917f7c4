#!/bin/sh
# POST /v1/render of a scene request, drawn as PNG at 500 pixels per table metre. curl refuses
# to write the image to a terminal: redirect it.
# Usage: render-png.sh [SCENE.json] > plan.png   (default: tests/data/scene-small.json)
set -eu
. "$(dirname -- "$0")/curl_setup.sh"
pushmog_curl -H 'Content-Type: application/json' --data-binary "@${1:-$data/scene-small.json}" \
  "$PUSHMOG_URL/v1/render?format=png&pixels_per_metre=500"
