#!/usr/bin/env bash
# Service overhead: wrk on loopback against pushmog-server planning a 34-object scene, at 1, 4
# and 16 connections, beside the planner's in-process latency for the same scene. Not a test.
# Usage: tests/bench/http_bench.sh [SECONDS_PER_RUN]   (after scripts/build.sh)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build="$root/build"
seconds=${1:-10}
work=$(mktemp -d)
command -v wrk > /dev/null || { echo "wrk is not installed (Debian package wrk)" >&2; exit 1; }

"$build/clients/cli/pushmog" scene generate --objects 34 --seed 1 -o "$work/scene.json"
"$build/server/pushmog-server" --port 0 --log-level warn 2> "$work/server.log" &
server=$!
trap 'kill $server 2> /dev/null; wait $server 2> /dev/null; rm -rf "$work"' EXIT
for _ in $(seq 100); do
  port=$(sed -n 's/.*listening on [^:]*:\([0-9]*\).*/\1/p' "$work/server.log")
  [ -n "$port" ] && break
  sleep 0.05
done
url="http://127.0.0.1:$port/v1/plan"
curl -sf -H 'Content-Type: application/json' --data-binary @"$work/scene.json" "$url" > /dev/null

echo "in-process planner (Google Benchmark, push-mog, 34 objects, 1 thread):"
"$build/tests/bench/planner_bench" --benchmark_filter='plan_scene/push_mog/34$' --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true 2> /dev/null | grep -E 'median|mean'
for c in 1 4 16; do
  echo "wrk: $c connection(s), ${seconds}s, POST /v1/plan (34 objects):"
  BODY_FILE="$work/scene.json" wrk -t "$(( c < 2 ? 1 : 2 ))" -c "$c" -d "${seconds}s" --latency \
    -s "$root/tests/bench/wrk_post.lua" "$url" | grep -E 'Requests/sec|50%|90%|99%|non-200|Socket errors'
done
