#!/usr/bin/env bash
# pushmog-sim as a process: started on free ports (every port 0), the printed service lines
# parsed, each service answering (Dashboard greeting, RTDE and script ports accepting, the
# gripper's pty, the camera and the control endpoint over HTTP), a fault through the control
# endpoint, then SIGTERM and exit 0. Every wait is bounded.
set -euo pipefail
sim="$1"
# shellcheck source=sim_process.sh
source "$(dirname "$0")/sim_process.sh"

start_sim --world kinematic --objects 5 --seed 3
cat "$dir/out"
for name in rtde dashboard secondary realtime gripper_tcp control; do
  p="$(port_of "$name")"
  [[ "$p" =~ ^[0-9]+$ && "$p" -gt 0 ]] || fail "$name: no port in '$(value "$name")'"
done

# The Dashboard's greeting, and a command.
exec 3<>"/dev/tcp/127.0.0.1/$(port_of dashboard)"
read -r -t 5 greeting <&3 || fail "no Dashboard greeting"
[[ "$greeting" == "Connected: Universal Robots Dashboard Server"* ]] || fail "greeting: $greeting"
printf 'robotmode\n' >&3
read -r -t 5 mode <&3 || fail "no robotmode reply"
[[ "$mode" == "Robotmode: RUNNING"* ]] || fail "robotmode: $mode"
exec 3>&-

# The TCP servers accept.
for name in rtde secondary realtime gripper_tcp; do
  (exec 4<>"/dev/tcp/127.0.0.1/$(port_of "$name")") || fail "$name does not accept"
done
[[ -e "$(value gripper_rtu)" ]] || fail "no pty at $(value gripper_rtu)"

control="http://127.0.0.1:$(port_of control)"
curl -fsS --max-time 5 "$control/state" | grep -q '"robot_mode":"RUNNING"' || fail "GET /state"
curl -fsS --max-time 5 -o "$dir/snapshot.png" "$(value camera)" || fail "camera snapshot"
[[ "$(head -c 4 "$dir/snapshot.png" | od -An -tx1 | tr -d ' ')" == "89504e47" ]] || fail "snapshot is not a PNG"

# A fault and its clearing, and the states they end in.
curl -fsS --max-time 5 -X POST -d "{}" "$control/faults/protective-stop" >/dev/null || fail "POST protective-stop"
curl -fsS --max-time 5 "$control/state" | grep -q '"safety_mode":"PROTECTIVE_STOP"' || fail "no protective stop"
code="$(curl -s --max-time 5 -o /dev/null -w '%{http_code}' -X DELETE "$control/faults/protective-stop")"
[[ "$code" == 409 ]] || fail "unlock within the hold answered $code"
curl -fsS --max-time 5 -X POST -d '{"ms": 50}' "$control/faults/camera-slow" >/dev/null || fail "POST camera-slow"
curl -fsS --max-time 5 "$control/faults" | grep -q '"camera-slow":{"ms":50}' || fail "GET /faults"
code="$(curl -s --max-time 5 -o /dev/null -w "%{http_code}" -X POST -d "{}" "$control/faults/no-such-fault")"
[[ "$code" == 404 ]] || fail "unknown fault answered $code"

stop_sim

# Faults by flag: at the start, and one scheduled.
start_sim --world kinematic --objects 3 --quiet --fieldbus --rtde-delay-ms 10 --gripper-silent \
          --fault protective-stop@0.2s
control="http://127.0.0.1:$(port_of control)"
faults="$(curl -fsS --max-time 5 "$control/faults")"
for name in rtde-fieldbus rtde-slow gripper-silent; do
  grep -q "\"$name\"" <<<"${faults%%\"known\"*}" || fail "$name not active from the flags: $faults"
done
stopped=""
for _ in $(seq 1 100); do
  if curl -fsS --max-time 5 "$control/state" | grep -q '"safety_mode":"PROTECTIVE_STOP"'; then stopped=yes; break; fi
  sleep 0.05
done
[[ -n "$stopped" ]] || fail "the scheduled protective stop did not come"
stop_sim

# A bad flag is a usage error, not a crash.
set +e
"$sim" --fault no-such-fault >/dev/null 2>&1
bad=$?
set -e
[[ "$bad" == 2 ]] || fail "a bad --fault exited $bad"
echo "PASS"
