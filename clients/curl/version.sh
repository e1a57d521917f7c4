#!/bin/sh
# GET /v1/version: {name, version, api, build}.
set -eu
. "$(dirname -- "$0")/curl_setup.sh"
pushmog_curl "$PUSHMOG_URL/v1/version"
