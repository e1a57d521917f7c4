#!/bin/sh
# GET /readyz: {"status": "ready"}; a 503 {"status": "stopping"} (exit 22) once shutdown has
# begun. Needs no token.
set -eu
. "$(dirname -- "$0")/curl_setup.sh"
pushmog_curl "$PUSHMOG_URL/readyz"
