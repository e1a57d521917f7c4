#!/usr/bin/env bash
# The service's hardening from outside, with curl against the real binary: the bearer token from
# a file and from the environment, the start-up errors (bad token sources, bad flags, a port in
# use), --max-inflight's 429, and --request-timeout cutting off a client that sends its body at
# one byte a second.
# Usage: hardening_test.sh SERVER_BINARY PUSHMOG_CLI DATA_DIR
here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
server=$1
data=$3
scene=$data/scene-small.json
token='k7-Rt2_x9.Qm'

# expect_startup_error NAME STATUS PATTERN [ENV=VALUE...] -- FLAGS...: the server exits with
# STATUS before listening, saying PATTERN on stderr, and never the token.
expect_startup_error() {
  local name=$1 status=$2 pattern=$3
  shift 3
  local env_vars=()
  while [[ $1 != -- ]]; do
    env_vars+=("$1")
    shift
  done
  shift
  local got=0
  env "${env_vars[@]}" timeout 20 "$server" --host 127.0.0.1 --port 0 "$@" > /dev/null 2> "$WORK/startup.err" || got=$?
  check_eq "$name: exit status" "$status" "$got"
  check "$name: says '$pattern'" grep -q -- "$pattern" "$WORK/startup.err"
  check "$name: never listened" bash -c "! grep -q 'listening on' '$WORK/startup.err'"
  check "$name: the token is not echoed" bash -c "! grep -qF -- '$token' '$WORK/startup.err'"
}

# --- start-up errors ---------------------------------------------------------------------
expect_startup_error "missing token file" 2 "$WORK/absent.token" -- --token-file "$WORK/absent.token"
: > "$WORK/empty.token"
expect_startup_error "empty token file" 2 "$WORK/empty.token" -- --token-file "$WORK/empty.token"
printf '%s with space\n' "$token" > "$WORK/spaced.token"
expect_startup_error "token with a space" 2 "$WORK/spaced.token" -- --token-file "$WORK/spaced.token"
printf '%s\n' "$token" > "$WORK/good.token"
expect_startup_error "both token sources" 2 "PUSHMOG_TOKEN" "PUSHMOG_TOKEN=$token" -- --token-file "$WORK/good.token"
expect_startup_error "empty PUSHMOG_TOKEN" 2 "PUSHMOG_TOKEN" "PUSHMOG_TOKEN=" --
expect_startup_error "empty PUSHMOG_TOKEN_FILE" 2 "PUSHMOG_TOKEN_FILE) is set to an empty path" "PUSHMOG_TOKEN_FILE=" --
expect_startup_error "request timeout 0" 2 "request-timeout" -- --request-timeout 0
expect_startup_error "max-inflight 0" 2 "max-inflight" -- --max-inflight 0
expect_startup_error "unknown flag" 2 "no-such-flag" -- --no-such-flag

# A port already taken: exit 1, naming the address.
start_server "$server"
taken=${BASE_URL##*:}
got=0
timeout 20 "$server" --host 127.0.0.1 --port "$taken" > /dev/null 2> "$WORK/startup.err" || got=$?
check_eq "port in use: exit status" 1 "$got"
check "port in use: names the address" grep -q "cannot listen on 127.0.0.1:$taken" "$WORK/startup.err"
stop_server

# --- the token, from a file -----------------------------------------------------------------
start_server "$server" --token-file "$WORK/good.token"
check_eq "no token: 401" 401 "$(post_json /v1/plan "$scene")"
check "no token: problem type" jq -e '.type == "https://pushmog.dev/problems/unauthorized"' "$LAST_BODY"
check_eq "no token: challenge" "Bearer" "$(header WWW-Authenticate)"
check_eq "no token: a body it did not read closes the connection" "close" "$(header Connection)"
check_eq "wrong token: 401" 401 "$(post_json /v1/plan "$scene" -H "Authorization: Bearer ${token}x")"
check_eq "wrong token: challenge names it" 'Bearer error="invalid_token"' "$(header WWW-Authenticate)"
check_eq "right token: 200" 200 "$(post_json /v1/plan "$scene" -H "Authorization: Bearer $token")"
check "right token: a plan" jq -e '.metrics.trips == 2' "$LAST_BODY"
check_eq "scheme in lower case: 200" 200 "$(post_json /v1/plan "$scene" -H "Authorization: bearer $token")"
check_eq "/livez is open" 200 "$(request GET /livez)"
check_eq "/readyz is open" 200 "$(request GET /readyz)"
check_eq "/metrics needs it" 401 "$(request GET /metrics)"
check_eq "/metrics with it" 200 "$(request GET /metrics -H "Authorization: Bearer $token")"
check_eq "an unknown path needs it too" 401 "$(request GET /no/such/path)"
check "the token is not in the log" bash -c "! grep -qF -- '$token' '$SERVER_LOG'"
stop_server

# --- the token, from the environment --------------------------------------------------------
PUSHMOG_TOKEN=$token start_server "$server"
check_eq "PUSHMOG_TOKEN: no token 401" 401 "$(post_json /v1/plan "$scene")"
check_eq "PUSHMOG_TOKEN: right token 200" 200 "$(post_json /v1/plan "$scene" -H "Authorization: Bearer $token")"
stop_server

# --- a slow client ----------------------------------------------------------------------------
# Each byte comes well within the read timeout; only the limit on the whole request stops it.
start_server "$server" --request-timeout 2 --read-timeout 5
status=$(post_json /v1/plan "$scene" --limit-rate 1)
check_eq "a body at 1 byte/s: 408" 408 "$status"
check "a body at 1 byte/s: problem type" jq -e '.type == "https://pushmog.dev/problems/request-timeout"' "$LAST_BODY"
check_eq "a body at 1 byte/s: the connection is closed" "close" "$(header Connection)"
check_eq "a normal client meanwhile: 200" 200 "$(post_json /v1/plan "$scene")"
stop_server

# --- saturated: 429 -----------------------------------------------------------------------------
# One slot, held by a client whose body stalls; the next planning request is refused at once.
start_server "$server" --max-inflight 1 --threads 4
exec 3<> "/dev/tcp/127.0.0.1/${BASE_URL##*:}"
printf 'POST /v1/plan HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\nContent-Length: 100\r\n\r\n{' >&3
for ((i = 0; i < 100; i++)); do
  request GET /metrics > /dev/null
  grep -q '^pushmog_http_requests_in_flight 2$' "$LAST_BODY" && break
  sleep 0.05
done
check_eq "beyond --max-inflight: 429" 429 "$(post_json /v1/plan "$scene")"
check_eq "beyond --max-inflight: Retry-After" 1 "$(header Retry-After)"
check "beyond --max-inflight: problem type" jq -e '.type == "https://pushmog.dev/problems/overloaded"' "$LAST_BODY"
check_eq "probes are not limited" 200 "$(request GET /livez)"
exec 3>&-
status=""
for ((i = 0; i < 100; i++)); do
  status=$(post_json /v1/plan "$scene")
  [[ $status == 200 ]] && break
  sleep 0.05
done
check_eq "the slot freed once the client left: 200" 200 "$status"
stop_server
check_eq "SIGTERM: exit 0" 0 "$STOP_STATUS"

finish
