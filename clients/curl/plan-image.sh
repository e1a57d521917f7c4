#!/bin/sh
# POST /v1/plan of an overhead image with its aligned depth image and a JSON part, as
# multipart/form-data: the plan of the perceived scene, with that scene as `perceived_scene`.
set -eu
. "$(dirname -- "$0")/curl_setup.sh"
pushmog_curl -F "image=@$data/table-20.png;type=image/png" -F "depth=@$data/table-20-depth.png;type=image/png" \
  -F 'request={"policy": "push-mog", "perception": {"depth_scale": 0.001}};type=application/json' \
  "$PUSHMOG_URL/v1/plan"
