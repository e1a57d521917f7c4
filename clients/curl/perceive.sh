#!/bin/sh
# POST /v1/perceive of an overhead image sent as the body itself (no JSON part: the ArUco markers
# are where the default layout has them): the perceived scene, in the form of a scene request.
# Usage: perceive.sh [IMAGE.png]   (default: tests/data/scene-small.png)
set -eu
. "$(dirname -- "$0")/curl_setup.sh"
pushmog_curl -H 'Content-Type: image/png' --data-binary "@${1:-$data/scene-small.png}" \
  "$PUSHMOG_URL/v1/perceive"
