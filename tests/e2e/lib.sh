# shellcheck shell=bash
# Shared by the end-to-end tests (source it): the real pushmog-server, pushmog-sim in physics
# and pushmog-cell, all on free loopback ports, talking the real protocols. Needs bash, curl, jq.
#
#   source lib.sh "$server" "$sim" "$cell" "$cli" "$config_template"
#   make_scene OBJECTS SEED                  # $WORK/scene.json
#   start_server; start_sim [FLAGS...]       # SERVER_URL, CONTROL_URL, ...
#   make_config [JQ FILTER]                  # $WORK/cell.json from the template and the ports
#   start_cell [FLAGS...]; wait_cell         # CELL_STATUS, $WORK/report.jsonl
#   wait_for_action LABEL [TIMEOUT]          # until the report shows the controller starting it
#   check NAME COMMAND...; finish
# Every process is killed when the script exits, however it exits, and every wait is bounded.

set -uo pipefail

SERVER_BIN=$1
SIM_BIN=$2
CELL_BIN=$3
CLI_BIN=$4
CONFIG_TEMPLATE=$5
WORK=$(mktemp -d "${TMPDIR:-/tmp}/pushmog-e2e.XXXXXX")
REPORT=$WORK/report.jsonl
SERVER_PID=""
SIM_PID=""
CELL_PID=""
CELL_STATUS=""
SERVER_PORT=""
PASSED=0
FAILED=0
# The arm and the control program at this many times real time (physics keeps up on two cores).
TIME_SCALE=${PUSHMOG_E2E_TIME_SCALE:-2}
# Where the table is in front of the robot; the sim and the controller are given the same.
TABLE_POSE=${PUSHMOG_E2E_TABLE_POSE:-}

_kill() {
  local pid=$1
  if [[ -n $pid ]] && kill -0 "$pid" 2>/dev/null; then
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  fi
}

_cleanup() {
  _kill "$CELL_PID"
  _kill "$SIM_PID"
  _kill "$SERVER_PID"
  if [[ ${KEEP_WORK:-0} == 1 ]]; then echo "work directory kept: $WORK"; else rm -rf "$WORK"; fi
}
trap _cleanup EXIT

pass() { PASSED=$((PASSED + 1)); }
fail() {
  FAILED=$((FAILED + 1))
  echo "FAIL: $1${2:+: $2}"
}
check() {  # check NAME COMMAND...
  local name=$1
  shift
  if "$@" > /dev/null 2>&1; then pass; else fail "$name"; fi
}
check_eq() {  # check_eq NAME EXPECTED ACTUAL
  if [[ $2 == "$3" ]]; then pass; else fail "$1" "expected '$2', got '$3'"; fi
}
die() {
  fail "$1"
  finish
}

finish() {
  echo "$PASSED passed, $FAILED failed"
  if ((FAILED > 0)); then
    echo "--- report (last 30 lines):"
    tail -n 30 "$REPORT" 2>/dev/null
    echo "--- cell stderr (last 20 lines):"
    tail -n 20 "$WORK/cell.err" 2>/dev/null
    echo "--- sim stderr (last 20 lines):"
    tail -n 20 "$WORK/sim.err" 2>/dev/null
    echo "--- server log (last 10 lines):"
    tail -n 10 "$WORK/server.log" 2>/dev/null
    exit 1
  fi
  exit 0
}

make_scene() {  # make_scene OBJECTS SEED: the paper's protocol, the workspace sized to the objects
  "$CLI_BIN" scene generate --objects "$1" --seed "$2" -o "$WORK/scene.json" || die "pushmog scene generate"
}

# start_server [PORT]: a free port unless given (a restart takes the old one again).
start_server() {
  local port=${1:-0}
  : > "$WORK/server.log"
  "$SERVER_BIN" --host 127.0.0.1 --port "$port" 2> "$WORK/server.log" &
  SERVER_PID=$!
  local i
  for i in $(seq 1 100); do
    SERVER_PORT=$(sed -n 's/.*listening on 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$WORK/server.log" | head -n 1)
    [[ -n $SERVER_PORT ]] && break
    sleep 0.1
  done
  [[ -n $SERVER_PORT ]] || die "pushmog-server did not say where it listens"
  for i in $(seq 1 100); do
    curl -fs --max-time 1 "http://127.0.0.1:$SERVER_PORT/readyz" > /dev/null && return 0
    sleep 0.1
  done
  die "pushmog-server not ready"
}

stop_server() {
  _kill "$SERVER_PID"
  SERVER_PID=""
}

sim_value() { sed -n "s/^$1=//p" "$WORK/sim.out"; }

start_sim() {  # start_sim [FLAGS...]
  local pose_flag=()
  [[ -n $TABLE_POSE ]] && pose_flag=(--table-pose "$TABLE_POSE")
  "$SIM_BIN" --rtde-port 0 --dashboard-port 0 --secondary-port 0 --realtime-port 0 --gripper-tcp-port 0 \
    --camera-port 0 --control-port 0 --world physics --scene "$WORK/scene.json" --time-scale "$TIME_SCALE" \
    "${pose_flag[@]}" "$@" > "$WORK/sim.out" 2> "$WORK/sim.err" &
  SIM_PID=$!
  local i
  for i in $(seq 1 300); do
    grep -qx ready "$WORK/sim.out" && break
    kill -0 "$SIM_PID" 2>/dev/null || die "pushmog-sim exited before ready"
    sleep 0.1
  done
  grep -qx ready "$WORK/sim.out" || die "pushmog-sim not ready within 30 s"
  CONTROL_URL=http://$(sim_value control)
  [[ $CONTROL_URL == http://http* ]] && CONTROL_URL=$(sim_value control)
}

sim_state() { curl -fsS --max-time 5 "$CONTROL_URL/state"; }

fault() {  # fault NAME [JSON]: inject
  curl -fsS --max-time 5 -X POST -d "${2:-{\}}" "$CONTROL_URL/faults/$1" > /dev/null || fail "inject $1"
}
clear_fault() {  # clear_fault NAME: answers 2xx once the sim lets it go (a protective stop's hold)
  local i
  for i in $(seq 1 100); do
    curl -fsS --max-time 5 -X DELETE "$CONTROL_URL/faults/$1" > /dev/null 2>&1 && return 0
    sleep 0.2
  done
  fail "clear $1"
}

# make_config [JQ FILTER]: the template with this run's ports, scene and table pose.
make_config() {
  local extra=${1:-.}
  local port_of
  port_of() { sim_value "$1" | sed 's/.*://'; }
  jq --arg planner "http://127.0.0.1:$SERVER_PORT" \
    --argjson rtde "$(port_of rtde)" --argjson dashboard "$(port_of dashboard)" \
    --argjson script "$(port_of realtime)" --arg gripper "$(sim_value gripper_rtu)" \
    --arg camera "$(sim_value camera)#connect_timeout_ms=500&read_timeout_ms=5000" \
    --slurpfile scene "$WORK/scene.json" --arg pose "$TABLE_POSE" '
      .planner.url = $planner | .robot.rtde_port = $rtde | .robot.dashboard_port = $dashboard |
      .robot.script_port = $script | .gripper.device = $gripper | .camera.source = $camera |
      .table.workspace = $scene[0].workspace | .table.bin = $scene[0].bin.position |
      (if $pose == "" then . else
        ($pose | split(",") | map(tonumber)) as $p |
        .table.to_robot = {translation: $p[0:3], rpy: [0, 0, $p[3]]} end)' \
    "$CONFIG_TEMPLATE" | jq "$extra" > "$WORK/cell.json" || die "make_config"
}

start_cell() {  # start_cell [FLAGS...]
  : > "$REPORT"
  "$CELL_BIN" --config "$WORK/cell.json" --report "$REPORT" "$@" 2> "$WORK/cell.err" &
  CELL_PID=$!
}

wait_cell() {  # wait_cell [TIMEOUT_S]: sets CELL_STATUS (124 when it had to be killed)
  local limit=${1:-400} i
  for i in $(seq 1 $((limit * 10))); do
    kill -0 "$CELL_PID" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$CELL_PID" 2>/dev/null; then
    _kill "$CELL_PID"
    CELL_STATUS=124
  else
    wait "$CELL_PID"
    CELL_STATUS=$?
  fi
  CELL_PID=""
}

# Both waits slurp the report: `jq -e 'select(...)'` on an empty file exits 0.
wait_for_action() {  # wait_for_action LABEL [TIMEOUT_S]: the controller has started this action
  local limit=${2:-300} i
  for i in $(seq 1 $((limit * 20))); do
    jq -e -s --arg l "$1" 'any(.[]; .event == "action" and .label == $l)' "$REPORT" > /dev/null 2>&1 && return 0
    kill -0 "$CELL_PID" 2>/dev/null || die "pushmog-cell ended before '$1'"
    sleep 0.05
  done
  die "no '$1' within $limit s"
}

wait_for_event() {  # wait_for_event JQ_CONDITION [TIMEOUT_S]
  local limit=${2:-300} i
  for i in $(seq 1 $((limit * 20))); do
    jq -e -s "any(.[]; $1)" "$REPORT" > /dev/null 2>&1 && return 0
    kill -0 "$CELL_PID" 2>/dev/null || die "pushmog-cell ended before $1"
    sleep 0.05
  done
  die "no event $1 within $limit s"
}

summary() { jq -c 'select(.event == "summary")' "$REPORT"; }
report_has() { jq -e -s "any(.[]; $1)" "$REPORT" > /dev/null 2>&1; }  # report_has JQ_CONDITION

# The report's books against the simulated world's. What the camera sees and the gripper holds
# must agree exactly: on the table = on the table, in the gripper = in the hand. What left the
# table must be all there: transported + lost = in the bin + dropped, and nothing unaccounted.
# The split between the bin and the floor is as good as the controller can tell without seeing
# the bin: an object that slips out over the floor on the way to the bin, while another is still
# held, counts as transported (printed when it happens).
check_books() {
  local s w
  s=$(summary)
  w=$(sim_state | jq -c '.world.counts')
  check "summary line" test -n "$s"
  check_eq "nothing unaccounted" 0 "$(jq '.unaccounted' <<< "$s")"
  check_eq "objects initial = transported + lost + on table + in gripper" "$(jq '.objects_initial' <<< "$s")" \
    "$(jq '.transported + .lost + .on_table + .in_gripper' <<< "$s")"
  check_eq "on the table" "$(jq '.on_table' <<< "$w")" "$(jq '.on_table' <<< "$s")"
  check_eq "in the gripper" "$(jq '.in_hand' <<< "$w")" "$(jq '.in_gripper' <<< "$s")"
  check_eq "off the table: transported + lost = in the bin + dropped" "$(jq '.in_bin + .dropped' <<< "$w")" \
    "$(jq '.transported + .lost' <<< "$s")"
  if [[ $(jq '.in_bin' <<< "$w") != "$(jq '.transported' <<< "$s")" ]]; then
    echo "note: the world has $(jq '.in_bin' <<< "$w") in the bin and $(jq '.dropped' <<< "$w") dropped;" \
      "the report says $(jq '.transported' <<< "$s") transported, $(jq '.lost' <<< "$s") lost"
  fi
}
