#!/usr/bin/env bash
# pushmog-sim in physics mode (the default) as a process: started on free ports with a scene
# file, `ready` printed, GET /state on the control endpoint carrying the world (every object on
# the table, the world's time running), the camera answering; then SIGTERM and exit 0. Bad
# physics flags are usage errors. Every wait is bounded.
set -euo pipefail
sim="$1"
scene="$2"
dir="$(mktemp -d)"
pid=""
cleanup() {
  if [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null; then kill -KILL "$pid" 2>/dev/null || true; fi
  rm -rf "$dir"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; echo "--- stderr:" >&2; cat "$dir/err" >&2 || true; exit 1; }

"$sim" --rtde-port 0 --dashboard-port 0 --secondary-port 0 --realtime-port 0 --gripper-tcp-port 0 \
       --camera-port 0 --control-port 0 --scene "$scene" --table-pose=-0.35,0.25,0,0 --quiet \
       >"$dir/out" 2>"$dir/err" &
pid=$!
for _ in $(seq 1 200); do
  grep -qx ready "$dir/out" && break
  kill -0 "$pid" 2>/dev/null || fail "pushmog-sim exited before ready"
  sleep 0.05
done
grep -qx ready "$dir/out" || fail "no ready line within 10 s"

value() { sed -n "s/^$1=//p" "$dir/out"; }
control="http://127.0.0.1:$(value control | sed 's/.*://')"
state="$(curl -fsS --max-time 5 "$control/state")" || fail "GET /state"
grep -q '"world":{' <<<"$state" || fail "no world in the state: $state"
grep -q '"on_table":3' <<<"$state" || fail "not every object on the table: $state"
grep -q '"objects":{"a":{"fate":"on_table"' <<<"$state" || fail "no fate of object a: $state"
curl -fsS --max-time 5 -o "$dir/snapshot.png" "$(value camera)" || fail "camera snapshot"
[[ "$(head -c 4 "$dir/snapshot.png" | od -An -tx1 | tr -d ' ')" == "89504e47" ]] || fail "snapshot is not a PNG"

kill -TERM "$pid"
status=0
for _ in $(seq 1 200); do
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.05
done
kill -0 "$pid" 2>/dev/null && fail "still running 10 s after SIGTERM"
wait "$pid" || status=$?
pid=""
[[ "$status" == 0 ]] || fail "exit status $status after SIGTERM"

set +e
"$sim" --world nothing >/dev/null 2>&1
bad_world=$?
"$sim" --table-pose 1,2,3 >/dev/null 2>&1
bad_pose=$?
"$sim" --gripper-object-mm 30 >/dev/null 2>&1
fixed_object=$?
set -e
[[ "$bad_world" == 2 ]] || fail "--world nothing exited $bad_world"
[[ "$bad_pose" == 2 ]] || fail "--table-pose with three numbers exited $bad_pose"
[[ "$fixed_object" == 2 ]] || fail "--gripper-object-mm in physics mode exited $fixed_object"
echo "PASS"
