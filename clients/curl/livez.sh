#!/bin/sh
# GET /livez: {"status": "alive"} while the process answers. Needs no token.
set -eu
. "$(dirname -- "$0")/curl_setup.sh"
pushmog_curl "$PUSHMOG_URL/livez"
