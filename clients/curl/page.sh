#!/bin/sh
# GET /: the service's HTML page (it needs no token itself; the calls it makes do).
set -eu
. "$(dirname -- "$0")/curl_setup.sh"
pushmog_curl "$PUSHMOG_URL/"
