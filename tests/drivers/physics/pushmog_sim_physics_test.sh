#!/usr/bin/env bash
# pushmog-sim in physics mode (the default) as a process: started on free ports with a scene
# file, `ready` printed, GET /state on the control endpoint carrying the world (every object on
# the table, the world's time running), the camera answering; then SIGTERM and exit 0. Bad
# physics flags are usage errors. Every wait is bounded.
set -euo pipefail
sim="$1"
scene="$2"
# shellcheck source=../cell/sim_process.sh
source "$(dirname "$0")/../cell/sim_process.sh"

start_sim --scene "$scene" --table-pose=-0.35,0.25,0,0 --quiet
control="http://127.0.0.1:$(port_of control)"
state="$(curl -fsS --max-time 5 "$control/state")" || fail "GET /state"
grep -q '"world":{' <<<"$state" || fail "no world in the state: $state"
grep -q '"on_table":3' <<<"$state" || fail "not every object on the table: $state"
grep -q '"objects":{"a":{"fate":"on_table"' <<<"$state" || fail "no fate of object a: $state"
curl -fsS --max-time 5 -o "$dir/snapshot.png" "$(value camera)" || fail "camera snapshot"
[[ "$(head -c 4 "$dir/snapshot.png" | od -An -tx1 | tr -d ' ')" == "89504e47" ]] || fail "snapshot is not a PNG"

stop_sim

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
