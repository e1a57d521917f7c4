#!/bin/sh
# GET /v1/openapi.json: the service's OpenAPI 3.1 document.
set -eu
. "$(dirname -- "$0")/curl_setup.sh"
pushmog_curl "$PUSHMOG_URL/v1/openapi.json"
