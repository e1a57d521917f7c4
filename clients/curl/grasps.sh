#!/bin/sh
# POST /v1/grasps of a scene request with `clusters` (lists of object ids): their grasps at the
# poses the request gives, {policy, clusters, steps, metrics}.
# Usage: grasps.sh [REQUEST.json]   (default: grasps-request.json, the small scene in two clusters)
set -eu
. "$(dirname -- "$0")/curl_setup.sh"
pushmog_curl -H 'Content-Type: application/json' --data-binary "@${1:-$examples/grasps-request.json}" \
  "$PUSHMOG_URL/v1/grasps"
