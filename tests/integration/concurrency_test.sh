#!/usr/bin/env bash
# Many clients at once get correct, independent plans: 16 parallel curl processes send 10 requests
# each, rotating over three different scenes (and routes), each with its own request id; every
# answer must equal the single-client answer for its request and echo its own id.
# Usage: concurrency_test.sh SERVER_BINARY PUSHMOG_CLI DATA_DIR
here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
server=$1
pushmog=$2
data=$3
clients=${CLIENTS:-16}
per_client=${REQUESTS:-10}

start_server "$server" --threads 4

# Three scenes of different sizes and policies, and three routes.
cp "$data/scene-small.json" "$WORK/scene0.json"
"$pushmog" scene generate --objects 34 --seed 21 -o "$WORK/scene1.json"
"$pushmog" scene generate --objects 150 --seed 22 | jq '.policy = "mog"' > "$WORK/scene2.json"
routes=(/v1/plan /v1/plan /v1/clusters /v1/pushes)

# The single-client answers, one at a time.
for s in 0 1 2; do
  for route in /v1/plan /v1/clusters /v1/pushes; do
    key=$s${route//\//_}
    check_eq "baseline $key" 200 "$(post_json "$route" "$WORK/scene$s.json")"
    without_timing "$LAST_BODY" > "$WORK/expected-$key.json"
  done
done

client() {  # client N: per_client requests, one curl process each; writes status and id lines
  local n=$1 k s route id
  for ((k = 0; k < per_client; k++)); do
    s=$(((n + k) % 3))
    route=${routes[$(((n * 7 + k) % ${#routes[@]}))]}
    id="c$n-r$k"
    curl -sS -H 'Expect:' -H 'Content-Type: application/json' -H "X-Request-ID: $id" \
      --data-binary "@$WORK/scene$s.json" -o "$WORK/got-$id.json" -D "$WORK/got-$id.headers" \
      -w "$id $s $route %{http_code}\n" --max-time 60 "$BASE_URL$route" || echo "$id $s $route curl-failed"
  done > "$WORK/client-$n.log"
}

start=$(date +%s.%N)
pids=()
for ((n = 0; n < clients; n++)); do
  client "$n" &
  pids+=($!)
done
for pid in "${pids[@]}"; do wait "$pid"; done
elapsed=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')

total=0 good=0
while read -r id s route code; do
  total=$((total + 1))
  key=$s${route//\//_}
  if [[ $code != 200 ]]; then
    fail "$id ($route, scene $s): status" "expected 200, got $code"
    continue
  fi
  echoed=$(tr -d '\r' < "$WORK/got-$id.headers" | awk -F': ' 'tolower($1) == "x-request-id" { print $2 }')
  if [[ $echoed != "$id" ]]; then
    fail "$id: request id" "expected '$id', got '$echoed'"
    continue
  fi
  if cmp -s "$WORK/expected-$key.json" <(without_timing "$WORK/got-$id.json"); then
    pass
    good=$((good + 1))
  else
    fail "$id ($route, scene $s): answer differs from the single-client answer"
  fi
done < <(cat "$WORK"/client-*.log)
check_eq "answers received" $((clients * per_client)) "$total"
echo "$good of $total concurrent answers identical to the single-client ones (${elapsed} s)"

check_eq "readyz after the load" 200 "$(request GET /readyz)"

# SIGTERM while a request is in flight (3,000 objects: a few tenths of a second of planning, a
# few seconds under the sanitizers, within stop_server's 15 s): the request finishes with its
# plan, then the server exits 0.
"$pushmog" scene generate --objects 3000 --seed 4 | jq -c . > "$WORK/big.json"
curl -sS -H 'Expect:' -H 'Content-Type: application/json' --data-binary "@$WORK/big.json" \
  -o "$WORK/big-answer.json" -w '%{http_code}' --max-time 60 "$BASE_URL/v1/plan" > "$WORK/big-status" 2>&1 &
big_client=$!
# Until the in-flight gauge counts it (besides the /metrics request itself).
for ((i = 0; i < 200; i++)); do
  in_flight=$(curl -s "$BASE_URL/metrics" | awk '/^[a-z_]*in_flight[a-z_]* / { print $2; exit }')
  [[ ${in_flight:-0} -ge 2 ]] && break
  sleep 0.02
done
check "the big request is in flight" test "${in_flight:-0}" -ge 2
stop_server
wait "$big_client"
check_eq "in-flight request answered after SIGTERM" 200 "$(cat "$WORK/big-status")"
check "in-flight request got its whole plan" jq -e '[.clusters[].objects[]] | length == 3000' "$WORK/big-answer.json"
check_eq "SIGTERM: exit status 0" 0 "$STOP_STATUS"
finish
