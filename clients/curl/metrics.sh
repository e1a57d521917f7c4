#!/bin/sh
# GET /metrics: the Prometheus text exposition (requests, latency histograms, build info).
set -eu
. "$(dirname -- "$0")/curl_setup.sh"
pushmog_curl "$PUSHMOG_URL/metrics"
