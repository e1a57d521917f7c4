#!/usr/bin/env bash
# Runs every example of this directory against the real pushmog-server on a free loopback port,
# checking that each exits 0 and prints what its route answers; then against a server with a
# bearer token, without PUSHMOG_TOKEN (refused) and with it (every example again).
# Usage: examples_test.sh SERVER_BINARY
here=$(cd "$(dirname "$0")" && pwd)
source "$here/../../tests/integration/lib.sh"
server=$1

# A PUSHMOG_* of the caller's would change what the server and the examples do.
for variable in $(compgen -e PUSHMOG_); do unset "$variable"; done

# Every executable script here is an example: one added without a check below fails the test.
mapfile -t examples < <(find "$here" -maxdepth 1 -name '*.sh' -perm -u+x ! -name examples_test.sh -printf '%f\n' |
  sed 's/\.sh$//' | sort)

has_keys() {  # has_keys FILE KEY...: the file is a JSON object with every KEY
  local file=$1
  shift
  jq -e '. as $answer | $ARGS.positional | all(. as $key | $answer | has($key))' "$file" --args "$@"
}

png_signature() {  # png_signature FILE: its first 8 bytes in hex
  head -c 8 "$1" | od -An -tx1 | tr -d ' \n'
}

answers_as_expected() {  # answers_as_expected EXAMPLE FILE: the file is what the example's route answers
  local out=$2
  case $1 in
    plan) has_keys "$out" policy clusters steps metrics &&
      jq -e '[.steps[].kind] == ["push", "grasp", "grasp"] and .metrics.trips == 2' "$out" ;;
    plan-image) has_keys "$out" policy clusters steps metrics perceived_scene &&
      jq -e '(.perceived_scene.objects | length) > 0 and (.steps | length) > 0
        and ([.perceived_scene.objects[].height_source] | unique) == ["depth"]' "$out" ;;
    perceive) has_keys "$out" objects calibration image perception_ms &&
      jq -e '(.objects | length) == 3 and .calibration.source == "markers"' "$out" ;;
    clusters) has_keys "$out" policy clusters metrics &&
      jq -e '[.clusters[].objects] == [["a", "b"], ["c"]] and (has("steps") | not)' "$out" ;;
    pushes) has_keys "$out" policy clusters pushes metrics && jq -e '[.pushes[].object] == ["b"]' "$out" ;;
    grasps) has_keys "$out" policy clusters steps metrics &&
      jq -e '(.steps | length) > 0 and ([.steps[].kind] | unique) == ["grasp"]' "$out" ;;
    render-svg) [[ $(head -c 4 "$out") == "<svg" ]] && grep -q 'class="pushmog-plan"' "$out" &&
      grep -q 'data-clusters="2"' "$out" ;;
    render-png) [[ $(png_signature "$out") == 89504e470d0a1a0a ]] ;;
    livez) jq -e '. == {"status": "alive"}' "$out" ;;
    readyz) jq -e '. == {"status": "ready"}' "$out" ;;
    metrics) grep -q '^pushmog_build_info{' "$out" && grep -q '^pushmog_http_requests_total{' "$out" ;;
    openapi) has_keys "$out" openapi info paths && jq -e '.paths | has("/v1/plan")' "$out" ;;
    version) has_keys "$out" name version api build && jq -e '.name == "pushmog" and .api == "v1"' "$out" ;;
    page) grep -qi '^<!doctype html' "$out" && grep -qi '</html>' "$out" ;;
    *) echo "no check for the example $1.sh"; return 1 ;;
  esac
}

run_example() {  # run_example NAME [VARIABLE=VALUE...]: runs NAME.sh; its output in $WORK/NAME.out
  local name=$1
  shift
  env "$@" PUSHMOG_URL="$BASE_URL" "$here/$name.sh" > "$WORK/$name.out" 2> "$WORK/$name.err"
}

run_every_example() {  # run_every_example LABEL [VARIABLE=VALUE...]
  local label=$1 name status
  shift
  for name in "${examples[@]}"; do
    run_example "$name" "$@"
    status=$?
    if ((status != 0)); then
      fail "$label: $name.sh exits 0" "exit $status: $(head -c 400 "$WORK/$name.err" "$WORK/$name.out")"
    elif answers_as_expected "$name" "$WORK/$name.out" > /dev/null 2>&1; then
      pass
    else
      fail "$label: $name.sh prints its route's answer" "$(head -c 400 "$WORK/$name.out")"
    fi
  done
}

check "examples found" test "${#examples[@]}" -ge 14
for name in "${examples[@]}"; do
  check_eq "$name.sh is a POSIX shell script" '#!/bin/sh' "$(head -n 1 "$here/$name.sh")"
  check "$name.sh stops at the first failure" grep -qx 'set -eu' "$here/$name.sh"
done

start_server "$server"
run_every_example "no token"
stop_server TERM

# A token with the two characters a curl config's quoted string must escape.
token='s3cret"to\ken'
printf '%s\n' "$token" > "$WORK/token"
start_server "$server" --token-file "$WORK/token"
run_example plan
check_eq "without PUSHMOG_TOKEN: plan.sh exits 22 (curl's code for an HTTP error)" 22 $?
check "without PUSHMOG_TOKEN: plan.sh prints the 401 problem" \
  jq -e '.status == 401 and (.type | endswith("/unauthorized"))' "$WORK/plan.out"
run_example plan PUSHMOG_TOKEN="another-token"
check_eq "with another token: plan.sh exits 22" 22 $?
run_example livez
check_eq "without PUSHMOG_TOKEN: livez.sh exits 0" 0 $?
run_every_example "PUSHMOG_TOKEN" PUSHMOG_TOKEN="$token"
finish
