#!/usr/bin/env bash
# Soak at saturation: pushmog-server with its default configuration (the log level aside) plans
# 34-object scenes under wrk for SECONDS (default 60), with twice as many connections as worker
# threads. Asserts: no socket error, every answer a 200 (the server runs without --max-inflight,
# whose default never refuses), the sampled answers equal to the single-request ones, resident
# memory flat. Prints latency, requests/s and requests per CPU-second of the server.
# Usage: soak.sh SERVER_BINARY PUSHMOG_CLI [SECONDS]
set -euo pipefail
source "$(dirname "$0")/lib.sh"
server=$1
pushmog=$2
seconds=${3:-60}
require_commands wrk curl jq

rss_kb() {  # rss_kb PID: resident set size, KiB
  awk '$1 == "VmRSS:" { print $2 }' "/proc/$1/status"
}

thread_count() {  # thread_count PID
  awk '$1 == "Threads:" { print $2 }' "/proc/$1/status"
}

cpu_ticks() {  # cpu_ticks PID: user + system CPU time, clock ticks (read after the command name, which may hold spaces)
  sed 's/^.*) //' "/proc/$1/stat" | awk '{ print $12 + $13 }'
}

cores=$(getconf _NPROCESSORS_ONLN)
# The server's default (docs/http-api.md: 4 per core, at least 16), given so that the load can
# be derived from it.
threads=$((4 * cores > 16 ? 4 * cores : 16))
# Each worker serves one connection at a time, up to --keep-alive-max-count (5) requests on it.
# With two connections per worker, one is queued behind every connection served: a worker that
# closes one finds the next one's request already waiting rather than waiting for a reconnect,
# and every worker stays busy (the ramp below shows the rate level well before this).
connections=$((2 * threads))
# warn: no access line per request, as in tests/bench/http_bench.sh, so the figures compare.
start_server "$server" --threads "$threads" --log-level warn
make_scenes "$pushmog"
single_answers "$BASE_URL"

# The rate levels off once the cores are busy, at a few connections, and stays level up to and
# past the worker count. The last step is the warm-up: every worker has planned every
# scene, so the memory measured after it is the steady state's.
hz=$(getconf CLK_TCK)
echo "ramp (3 s each):"
for c in 1 2 "$threads" "$connections"; do
  ticks=$(cpu_ticks "$SERVER_PID")
  run_wrk "ramp-$c" "$BASE_URL" "$c" 3 0
  ticks=$(($(cpu_ticks "$SERVER_PID") - ticks))
  check_all_2xx "ramp-$c"
  awk -v c="$c" -v rate="$(wrk_rate "ramp-$c")" -v ticks="$ticks" -v hz="$hz" -v us="$(wrk_value "ramp-$c" duration_us)" \
    'BEGIN { printf "  %3d connections: %7.1f requests/s, the server busy on %.2f cores\n", c, rate, ticks / hz / (us / 1e6) }'
done

every=$(sample_every "$(wrk_rate "ramp-$connections")" "$seconds")
rss_start=$(rss_kb "$SERVER_PID")
cpu_start=$(cpu_ticks "$SERVER_PID")
run_wrk soak "$BASE_URL" "$connections" "$seconds" "$every"
cpu_end=$(cpu_ticks "$SERVER_PID")
rss_end=$(rss_kb "$SERVER_PID")

echo "soak: ${seconds} s, $connections connections, the server with $threads worker threads" \
  "($(thread_count "$SERVER_PID") threads in all), $cores cores"
echo "soak: $(report_wrk soak)"
requests=$(wrk_value soak requests)
awk -v n="$requests" -v ticks=$((cpu_end - cpu_start)) -v hz="$hz" 'BEGIN {
  printf "soak: server CPU %.1f s (user + system): %.1f requests per CPU-second\n", ticks / hz, n / (ticks / hz) }'

check_all_2xx soak
check_eq "soak: 5xx counted by the server (every route)" 0 "$(route_answers "$BASE_URL" . '^5')"
check_eq "soak: answers outside 2xx counted by the server (/v1/plan)" 0 "$(plan_answers "$BASE_URL" '^[^2]')"
check_samples soak

# A leak of 1 KiB per request would add `requests` KiB; the bound is a quarter of that, so a leak
# of 256 bytes per request or more fails, and it is still far above the growth of a server
# without a leak (the allocator's arenas have reached their size in the warm-up).
growth=$((rss_end - rss_start))
bound=$((requests / 4))
echo "soak: RSS $rss_start KiB after the warm-up, $rss_end KiB at the end: ${growth} KiB more;" \
  "bound $bound KiB (1 KiB per request leaked would be $requests KiB)"
check "soak: RSS growth $growth KiB below $bound KiB" test "$growth" -lt "$bound"

check_eq "readyz after the soak" 200 "$(request GET /readyz)"
finish
