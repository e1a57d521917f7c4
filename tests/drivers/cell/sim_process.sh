# shellcheck shell=bash
# Shared by the pushmog-sim process tests (source it after setting `sim` to the binary):
#   start_sim FLAGS...   every port free (0), waits at most 10 s for the `ready` line
#   value NAME, port_of NAME   from the printed service lines
#   stop_sim             SIGTERM, then exit status 0 within 10 s
#   fail MESSAGE         with the process's stderr
# The process is killed and the work directory removed however the script ends.
dir="$(mktemp -d)"
pid=""
cleanup() {
  if [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null; then kill -KILL "$pid" 2>/dev/null || true; fi
  rm -rf "$dir"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; echo "--- stderr:" >&2; cat "$dir/err" >&2 || true; exit 1; }

start_sim() {
  "$sim" --rtde-port 0 --dashboard-port 0 --secondary-port 0 --realtime-port 0 --gripper-tcp-port 0 \
         --camera-port 0 --control-port 0 "$@" >"$dir/out" 2>"$dir/err" &
  pid=$!
  for _ in $(seq 1 200); do
    grep -qx ready "$dir/out" && return 0
    kill -0 "$pid" 2>/dev/null || fail "pushmog-sim $* exited before ready"
    sleep 0.05
  done
  fail "pushmog-sim $*: no ready line within 10 s"
}

value() { sed -n "s/^$1=//p" "$dir/out"; }
port_of() { value "$1" | sed 's/.*://'; }

stop_sim() {
  kill -TERM "$pid"
  local status=0
  for _ in $(seq 1 200); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.05
  done
  kill -0 "$pid" 2>/dev/null && fail "still running 10 s after SIGTERM"
  wait "$pid" || status=$?
  pid=""
  [[ "$status" == 0 ]] || fail "exit status $status after SIGTERM"
}
