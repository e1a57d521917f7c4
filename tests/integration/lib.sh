# shellcheck shell=bash
# Shared by the integration tests (source it): starts the real pushmog-server on a free loopback
# port, sends requests with curl, counts checks. Needs bash, curl and jq.
#
#   source lib.sh
#   start_server "$server_binary" [extra server flags...]   # sets BASE_URL, SERVER_PID, SERVER_LOG
#   request POST /v1/plan --data-binary @scene.json          # prints the status; see LAST_BODY...
#   check "name" jq -e '.metrics.trips == 2' "$LAST_BODY"
#   finish                                                   # "N passed, M failed", exit status
#
# The server is killed when the script exits, however it exits.

set -uo pipefail

WORK=$(mktemp -d "${TMPDIR:-/tmp}/pushmog-itest.XXXXXX")
LAST_BODY=$WORK/last.body
LAST_HEADERS=$WORK/last.headers
SERVER_PID=""
SERVER_LOG=$WORK/server.log
BASE_URL=""
PASSED=0
FAILED=0

_cleanup() {
  if [[ -n $SERVER_PID ]] && kill -0 "$SERVER_PID" 2>/dev/null; then
    kill -KILL "$SERVER_PID" 2>/dev/null
    wait "$SERVER_PID" 2>/dev/null
  fi
  if [[ ${KEEP_WORK:-0} == 1 ]]; then
    echo "work directory kept: $WORK"
  else
    rm -rf "$WORK"
  fi
}
trap _cleanup EXIT

pass() {
  PASSED=$((PASSED + 1))
}

fail() {  # fail NAME [DETAIL]
  FAILED=$((FAILED + 1))
  echo "FAIL: $1${2:+: $2}"
}

check() {  # check NAME COMMAND...: passes when the command succeeds
  local name=$1
  shift
  if "$@" > /dev/null 2>&1; then
    pass
  else
    fail "$name"
  fi
}

check_eq() {  # check_eq NAME EXPECTED ACTUAL
  if [[ $2 == "$3" ]]; then
    pass
  else
    fail "$1" "expected '$2', got '$3'"
  fi
}

finish() {  # prints the summary line; exits non-zero when a check failed
  echo "$PASSED passed, $FAILED failed"
  if ((FAILED > 0)); then
    echo "server log (last 40 lines):"
    tail -n 40 "$SERVER_LOG" 2>/dev/null
    exit 1
  fi
  exit 0
}

# start_server BINARY [FLAGS...]: --host 127.0.0.1 --port 0, reads the port from the server's
# "listening on HOST:PORT" line on stderr, then waits for GET /readyz to answer 200.
start_server() {
  local binary=$1
  shift
  : > "$SERVER_LOG"
  "$binary" --host 127.0.0.1 --port 0 "$@" 2> "$SERVER_LOG" &
  SERVER_PID=$!
  local address="" i
  for ((i = 0; i < 200; i++)); do
    address=$(sed -n 's/.*listening on \([^ ]*:[0-9][0-9]*\).*/\1/p' "$SERVER_LOG" | head -n 1)
    [[ -n $address ]] && break
    if ! kill -0 "$SERVER_PID" 2>/dev/null; then
      echo "FATAL: the server exited before listening:"
      cat "$SERVER_LOG"
      exit 1
    fi
    sleep 0.05
  done
  if [[ -z $address ]]; then
    echo "FATAL: no 'listening on HOST:PORT' line from the server within 10 s:"
    cat "$SERVER_LOG"
    exit 1
  fi
  BASE_URL="http://$address"
  for ((i = 0; i < 200; i++)); do
    if [[ $(curl -s -o /dev/null -w '%{http_code}' "$BASE_URL/readyz") == 200 ]]; then
      return 0
    fi
    sleep 0.05
  done
  echo "FATAL: $BASE_URL/readyz did not answer 200 within 10 s:"
  cat "$SERVER_LOG"
  exit 1
}

# stop_server [SIGNAL]: sends SIGTERM (or SIGNAL), waits up to 15 s and sets STOP_STATUS to the
# server's exit status ("timeout" when it had to be killed).
export STOP_STATUS=""  # read by the sourcing script
stop_server() {
  local signal=${1:-TERM} i
  [[ -z $SERVER_PID ]] && return 0
  kill -"$signal" "$SERVER_PID" 2>/dev/null
  for ((i = 0; i < 300; i++)); do
    kill -0 "$SERVER_PID" 2>/dev/null || break
    sleep 0.05
  done
  if kill -0 "$SERVER_PID" 2>/dev/null; then
    kill -KILL "$SERVER_PID" 2>/dev/null
    wait "$SERVER_PID" 2>/dev/null
    STOP_STATUS=timeout
  else
    wait "$SERVER_PID"
    STOP_STATUS=$?
  fi
  SERVER_PID=""
}

# request METHOD PATH [CURL ARGS...]: prints the status code; the body goes to $LAST_BODY and the
# headers to $LAST_HEADERS. No "Expect: 100-continue" (curl adds it to big bodies).
request() {
  local method=$1 path=$2
  shift 2
  curl -sS -X "$method" -H 'Expect:' -o "$LAST_BODY" -D "$LAST_HEADERS" -w '%{http_code}' \
    --max-time 60 "$@" "$BASE_URL$path" 2> "$WORK/curl.err" || echo " curl-error: $(cat "$WORK/curl.err")"
}

# post_json PATH FILE [CURL ARGS...]: POST the file as application/json; prints the status.
post_json() {
  local path=$1 file=$2
  shift 2
  request POST "$path" -H 'Content-Type: application/json' --data-binary "@$file" "$@"
}

# header NAME: the value of the last answer's header NAME (case-insensitive), CR removed.
header() {
  awk -v name="$(printf '%s' "$1" | tr '[:upper:]' '[:lower:]')" '
    { line = $0; sub(/\r$/, "", line) }
    tolower(substr(line, 1, length(name) + 1)) == name ":" {
      value = substr(line, length(name) + 2); sub(/^[ \t]+/, "", value); print value; exit
    }' "$LAST_HEADERS"
}

# media_type: the last answer's Content-Type without parameters.
media_type() {
  header Content-Type | sed 's/;.*//; s/[[:space:]]*$//'
}

# without_timing FILE: the JSON, keys sorted, with the only field that varies between runs
# (metrics.planning_ms) removed.
without_timing() {
  jq -S 'del(.metrics.planning_ms)' "$1"
}
