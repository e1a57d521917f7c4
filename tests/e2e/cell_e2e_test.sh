#!/usr/bin/env bash
# The whole stack end to end: pushmog-server, pushmog-sim with the MuJoCo world, and pushmog-cell
# driving the simulated UR5 over RTDE and the Robotiq gripper over Modbus RTU on a pty, with the
# camera's images perceived by the service. One scenario per run:
#
#   clear            a 10-object table cleared; OpT above 1
#   clear-gather     the same table cleared with gather, the table seen again after each trip's pushes
#                    and the grasp planned on what is seen; OpT above 1
#   rtde-drop        RTDE drops mid-push, comes back: the controller reconnects and clears
#   protective-stop  a protective stop mid-grasp; the operator unlocks it: the trip is finished
#   planner-down     the service dies after a trip and comes back within the retries
#   planner-gone     the service dies and stays dead: a safe stop, the last trip counted locally
#   camera-failure   the camera fails for a while within the retries
#   gripper-fault    a gripper fault mid-grasp: a safe stop naming the decoded fault
#   object-map       planner.input "object-map": the controller perceives, the service plans the object map
#   dry-run          --dry-run: the whole plan's moves printed, nothing moved
#   no-robot         nothing listens on the robot's ports: a start-up fault and exit 2, no crash; and a
#                    bad configuration file is exit 64 naming the bad key
#   stop-on-safety   on_safety_stop "stop": a protective stop on the way to the bin ends the run, the objects in the
#                    gripper accounted for as such
#
# Each ends in its documented state and the report's books agree with the simulated world's.
# Usage: cell_e2e_test.sh SCENARIO SERVER SIM CELL CLI CONFIG_TEMPLATE
scenario=$1
shift
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh" "$@"

objects=6
if [[ $scenario == clear || $scenario == clear-gather ]]; then
  objects=10
  # No fault to time: the arm at four times real time (a 10-object world's physics costs about
  # 0.03 s of wall time a simulated second, sim/README.md), so that each takes well under a minute.
  TIME_SCALE=${PUSHMOG_E2E_TIME_SCALE:-4}
fi
make_scene "$objects" "${PUSHMOG_E2E_SEED:-1}"
start_server
start_sim ${PUSHMOG_E2E_SIM_FLAGS:---quiet}
policy='.'
[[ $scenario == stop-on-safety ]] && policy='.safety.on_safety_stop = "stop"'
[[ $scenario == object-map ]] && policy='.planner.input = "object-map"'
[[ $scenario == clear-gather ]] && policy='.planner.policy = "gather"'
make_config ".planner.retries = 3 | .planner.retry_delay_s = 0.5 | .camera.retries = 4 | .camera.retry_delay_s = 0.5
             | .run.reconnect_delay_s = 1.0 | .run.arm_reconnects = 4 | $policy"
if [[ $scenario == no-robot ]]; then
  jq '.robot.rtde_port = 1 | .robot.script_port = 1 | .robot.connect_timeout_s = 0.2' "$WORK/cell.json" > "$WORK/cell-no-robot.json"
  mv "$WORK/cell-no-robot.json" "$WORK/cell.json"
  start_cell
  wait_cell 60
  check_eq "exit status: stopped" 2 "$CELL_STATUS"
  check "a start-up fault of the arm" report_has '.event == "fault" and .kind == "arm_connection" and .during == "start"'
  check_eq "the summary is last" '"summary"' "$(tail -n 1 "$REPORT" | jq '.event')"
  check "no crash" bash -c "! grep -q terminate '$WORK/cell.err'"
  jq '.speeds.pusj = 0.1' "$WORK/cell.json" > "$WORK/bad.json"
  "$CELL_BIN" --config "$WORK/bad.json" > /dev/null 2> "$WORK/bad.err"
  check_eq "a bad configuration: exit 64" 64 "$?"
  check "naming the key" grep -q '/speeds/pusj: unknown key' "$WORK/bad.err"
  finish
fi
if [[ $scenario == dry-run ]]; then
  before=$(sim_state | jq -c '.controller.actual_tcp_pose')
  start_cell --dry-run
  wait_cell 60
  check_eq "exit status" 0 "$CELL_STATUS"
  check "a plan of every object" report_has '.event == "plan" and .objects == '"$objects"
  check "every move with its base-frame pose" jq -e -s \
    '[.[] | select(.event == "dry_run" and .action == "move")] | length > 0 and all(.[]; .tcp_pose | length == 6)' \
    "$REPORT"
  check "one grasp per cluster" jq -e -s \
    '([.[] | select(.event == "dry_run" and .action == "close")] | length) == (.[] | select(.event == "plan") | .clusters)' \
    "$REPORT"
  check "nothing outside the safety box" jq -e -s 'all(.[]; has("unsafe") | not)' "$REPORT"
  check_eq "the arm did not move" "$before" "$(sim_state | jq -c '.controller.actual_tcp_pose')"
  check_eq "every object still on the table" "$objects" "$(sim_state | jq '.world.counts.on_table')"
  # A box that leaves the bin out: the dry run marks the carries and says the run would stop.
  jq '.safety.workspace_box.max[0] = (.table.bin[0] + .table.to_robot.translation[0] - 0.05)' "$WORK/cell.json" > "$WORK/tight.json"
  "$CELL_BIN" --config "$WORK/tight.json" --dry-run > "$WORK/tight.jsonl" 2> /dev/null
  check_eq "a move outside the box: exit 2" 2 "$?"
  check "the carries are marked" jq -e -s 'any(.[]; .label == "grasp: 6 carry to the bin" and has("unsafe"))' \
    "$WORK/tight.jsonl"
  finish
fi
start_cell

# The run ends with the table clear, and the world's bin holds more objects than there were trips.
check_cleared_with_multi_object_trips() {
  wait_cell 600
  check_eq "exit status: cleared" 0 "$CELL_STATUS"
  check_eq "end" '"cleared"' "$(summary | jq '.end')"
  check_eq "nothing left on the table" 0 "$(summary | jq '.on_table')"
  check "OpT above 1" report_has '.event == "summary" and .opt > 1'
  trips=$(summary | jq '.trips')
  check "and counted by the world's bin too" jq -e --argjson trips "$trips" '.world.counts.in_bin / $trips > 1' \
    <(sim_state)
}

case $scenario in
  clear)
    check_cleared_with_multi_object_trips
    check "no faults" report_has '.event == "summary" and .faults == 0'
    check "every table perceived by the service" jq -e -s \
      '[.[] | select(.event == "plan")] | length > 0 and all(.[]; .perceived_by == "service")' "$REPORT"
    summary
    ;;
  clear-gather)
    check_cleared_with_multi_object_trips
    check "planned with gather" report_has '.event == "start" and .policy == "gather" and .reobserve'
    check "no faults" report_has '.event == "summary" and .faults == 0'
    # After every trip's pushes the table is seen again by the service, and the trip's group found in it.
    check "a re-observation after every trip with pushes" jq -e -s '
      ([.[] | select(.event == "reobserved")] | length) == (.[] | select(.event == "summary") | .reobservations)
      and (.[] | select(.event == "summary") | .reobservations > 0)
      and ([.[] | select(.event == "replan")] | length) == (.[] | select(.event == "summary") | .replans)' "$REPORT"
    check "re-observations perceived by the service, found within the tolerance" jq -e -s '
      all(.[] | select(.event == "reobserved"); .perceived_by == "service" and (.found | length) > 0
          and all(.found[]; .distance <= 0.02))' "$REPORT"
    check "grasps after pushes are made as seen" jq -e -s '
      [.[] | select(.event == "grasp" and .as_seen)] | length > 0' "$REPORT"
    # Each object found again is moved toward where the plan has it, or is beyond the gate.
    check "found objects fused with the plan's prediction" jq -e -s '
      all(.[] | select(.event == "reobserved"); .fusion_kept_as_seen or (.fused + .drifted == (.found | length)))
      and ([.[] | select(.event == "reobserved") | .fused] | add > 0)' "$REPORT"
    summary
    ;;
  object-map)
    wait_cell 600
    check_eq "exit status: cleared" 0 "$CELL_STATUS"
    check "every table perceived by the controller" jq -e -s \
      '[.[] | select(.event == "plan")] | length > 0 and all(.[]; .perceived_by == "controller")' "$REPORT"
    ;;
  rtde-drop)
    wait_for_action "push: 4 push"
    fault rtde-drop
    sleep 2
    clear_fault rtde-drop
    wait_cell 600
    check_eq "exit status: cleared" 0 "$CELL_STATUS"
    check "the drop was reported" report_has '.event == "fault" and .kind == "arm_connection"'
    check "it was mid-push" report_has '.event == "fault" and (.during | startswith("push"))'
    ;;
  protective-stop)
    wait_for_action "grasp: 5 lift"
    fault protective-stop
    wait_for_event '.event == "fault" and .kind == "protective_stop"' 30
    # The controller waits for the operator: the arm stays where it stopped, nothing unlocks.
    sleep 1
    check "still stopped" bash -c "curl -fsS '$CONTROL_URL/state' | jq -e '.modes.safety_mode == \"PROTECTIVE_STOP\"'"
    clear_fault protective-stop
    wait_cell 600
    check_eq "exit status: cleared" 0 "$CELL_STATUS"
    check "resumed after the operator" report_has '.event == "resumed"'
    check "during the lift" report_has '.event == "fault" and .during == "grasp: 5 lift"'
    ;;
  stop-on-safety)
    wait_for_action "grasp: 6 carry to the bin"
    fault protective-stop
    wait_cell 120
    check_eq "exit status: stopped" 2 "$CELL_STATUS"
    check "the reason is the stop" report_has '.event == "summary" and (.reason | startswith("protective_stop"))'
    check "no waiting for the operator" bash -c "! jq -e -s 'any(.[]; .event == \"resumed\")' '$REPORT'"
    check "the gripper holds what left the table" report_has '.event == "summary" and .in_gripper > 0'
    ;;
  planner-down)
    # The next plan is asked for once the arm is home from the bin.
    wait_for_action "grasp: 6 release"
    port=$SERVER_PORT
    stop_server
    wait_for_event '.event == "fault" and .kind == "planner"' 60
    start_server "$port"
    wait_cell 600
    check_eq "exit status: cleared" 0 "$CELL_STATUS"
    check "the outage was retried" report_has '.event == "fault" and .kind == "planner" and .resolution == "retry"'
    ;;
  planner-gone)
    wait_for_action "grasp: 6 release"
    stop_server
    wait_cell 120
    check_eq "exit status: stopped" 2 "$CELL_STATUS"
    check_eq "end" '"stopped"' "$(summary | jq '.end')"
    check "the reason is the planner" report_has '.event == "summary" and (.reason | startswith("planner"))'
    ;;
  camera-failure)
    wait_for_event '.event == "trip"' 300
    fault camera-fail
    wait_for_event '.event == "fault" and .kind == "camera"' 60
    sleep 1
    clear_fault camera-fail
    wait_cell 600
    check_eq "exit status: cleared" 0 "$CELL_STATUS"
    check "the failure was retried" report_has '.event == "fault" and .kind == "camera" and .resolution == "retry"'
    ;;
  gripper-fault)
    wait_for_action "grasp: 2 open"
    fault gripper-fault '{"code": 14}'
    wait_cell 120
    check_eq "exit status: stopped" 2 "$CELL_STATUS"
    check "the decoded fault is the reason" report_has '.event == "summary" and (.reason | test("gripper"))'
    first=$(sim_state | jq -c '.controller.actual_tcp_pose')
    sleep 0.5
    check_eq "the arm is at rest" "$first" "$(sim_state | jq -c '.controller.actual_tcp_pose')"
    ;;
  *)
    die "unknown scenario $scenario"
    ;;
esac

check "every line is JSON with an event" jq -e -s 'all(.[]; has("event") and has("t"))' "$REPORT"
check_eq "the summary is last" '"summary"' "$(tail -n 1 "$REPORT" | jq '.event')"
check_books
finish
