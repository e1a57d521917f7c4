#!/usr/bin/env bash
# The bad-input corpus against the real server: every file in bad/ is one request and what its
# answer must be. A case file starts with "# key: value" lines, the rest is the body sent as is:
#   # route: POST /v1/plan          method and path (default POST /v1/plan)
#   # content-type: text/plain      the Content-Type sent (default application/json; "none": no header)
#   # status: 422                   the exact status expected
#   # pointer: /objects/0/polygon   a JSON pointer the problem's errors must name (repeatable)
#   # message: not convex           text the first pointer's message (or the detail) must contain
#   # header: Allow: POST           a header the answer must carry, containing the value
#   # jq: .metrics.trips == 0       a jq assertion on a 200 answer (repeatable)
#   # send-header: Content-Encoding: gzip   a request header to send (repeatable)
#   # type: about:blank             the problem type when not the status's own (a pushmog.dev
#                                   suffix, or about:blank)
#   # instance: *                   the problem instance when not the path ("*": any)
#   # request-id: not-echoed        refused before the headers are read: the id is generated
#   # generate: NAME                the body comes from gen_case.sh NAME (huge, regular or binary bodies:
#                                   images, multipart/form-data)
#   # schema: semantic              (contract test) the OpenAPI schema cannot tell this request is bad
# Every error answer must be application/problem+json with the status, a type for the status,
# the path as instance, the echoed request id and no internals. After the corpus the server
# must still be ready and plan the example as before.
# Usage: bad_input_test.sh SERVER_BINARY PUSHMOG_CLI DATA_DIR
here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
server=$1
pushmog=$2
data=$3

start_server "$server"

declare -A type_suffix=([400]=malformed-json [404]=not-found [405]=method-not-allowed [413]=payload-too-large
  [415]=unsupported-media-type [422]=invalid-request [503]=deadline-exceeded)

check_eq "example plan before the corpus" 200 "$(post_json /v1/plan "$data/scene-small.json")"
without_timing "$LAST_BODY" > "$WORK/example-before.json"

cases=0
for case_file in "$here"/bad/*.case; do
  name=$(basename "$case_file" .case)
  cases=$((cases + 1))
  route="POST /v1/plan" content_type="application/json" status="" message="" generate=""
  problem_type="" instance="" request_id=echoed
  pointers=() headers=() assertions=() send_headers=()
  while IFS= read -r line; do
    [[ $line == "# "*:* ]] || break
    key=${line#"# "}
    key=${key%%:*}
    value=${line#*: }
    case $key in
      route) route=$value ;;
      content-type) content_type=$value ;;
      status) status=$value ;;
      pointer) pointers+=("$value") ;;
      message) message=$value ;;
      header) headers+=("$value") ;;
      jq) assertions+=("$value") ;;
      generate) generate=$value ;;
      send-header) send_headers+=(-H "$value") ;;
      type) problem_type=$value ;;
      instance) instance=$value ;;
      request-id) request_id=$value ;;
      schema) ;;
      *) fail "$name: unknown key '$key' in the case file" ;;
    esac
  done < "$case_file"
  body=$WORK/$name.body
  if [[ -n $generate ]]; then
    "$here/gen_case.sh" "$generate" "$pushmog" > "$body" || fail "$name: gen_case.sh $generate"
  else
    awk 'in_body || !/^# [a-z-]+: / { in_body = 1; print }' "$case_file" > "$body"
  fi
  method=${route%% *}
  path=${route#* }
  args=(-H "X-Request-ID: case-$name" "${send_headers[@]}")
  if [[ $content_type == none ]]; then
    args+=(-H 'Content-Type:')
  else
    args+=(-H "Content-Type: $content_type")
  fi
  if [[ $method != GET || -s $body ]]; then
    args+=(--data-binary "@$body")
  fi
  got=$(request "$method" "$path" "${args[@]}")
  check_eq "$name: status" "$status" "$got"
  answer_id=$(header X-Request-ID)
  if [[ $request_id == echoed ]]; then
    check_eq "$name: request id echoed" "case-$name" "$answer_id"
  else
    check "$name: request id generated" grep -Eq '^[!-~]{1,128}$' <<< "$answer_id"
  fi
  if ((status >= 400)); then
    check_eq "$name: content type" application/problem+json "$(media_type)"
    check "$name: problem status" jq -e --argjson s "$status" '.status == $s' "$LAST_BODY"
    expected_type=https://pushmog.dev/problems/${problem_type:-${type_suffix[$status]:-}}
    [[ $problem_type == about:blank ]] && expected_type=about:blank
    check "$name: problem type $expected_type" jq -e --arg t "$expected_type" '.type == $t' "$LAST_BODY"
    check "$name: problem title" jq -e '.title | type == "string" and length > 0' "$LAST_BODY"
    if [[ $instance != "*" ]]; then
      check "$name: problem instance" jq -e --arg p "${instance:-$path}" '.instance == $p' "$LAST_BODY"
    fi
    check "$name: problem request id" jq -e --arg id "$answer_id" '.request_id == $id' "$LAST_BODY"
    check "$name: no internals in the body" bash -c "! grep -Eq 'json\\.exception|std::|\\.cpp|\\.hpp|what\\(\\)' '$LAST_BODY'"
    for pointer in "${pointers[@]}"; do
      check "$name: names $pointer" jq -e --arg p "$pointer" '[.errors[]?.pointer] | index($p) != null' "$LAST_BODY"
    done
    if [[ -n $message ]]; then
      if ((${#pointers[@]} > 0)); then
        check "$name: message has '$message'" jq -e --arg p "${pointers[0]}" --arg m "$message" \
          '[.errors[] | select(.pointer == $p) | .message | contains($m)] | any' "$LAST_BODY"
      else
        check "$name: detail has '$message'" jq -e --arg m "$message" '.detail | contains($m)' "$LAST_BODY"
      fi
    fi
    if ((status == 422)); then
      check "$name: every error has a pointer and a message" jq -e '(.errors | length > 0) and
        all(.errors[]; (.pointer | type == "string") and (.message | type == "string" and length > 0))' "$LAST_BODY"
    fi
  else
    check_eq "$name: content type" application/json "$(media_type)"
    for assertion in "${assertions[@]}"; do
      check "$name: $assertion" jq -e "$assertion" "$LAST_BODY"
    done
  fi
  for expected in "${headers[@]}"; do
    header_name=${expected%%: *}
    header_value=${expected#*: }
    check "$name: header $header_name has $header_value" grep -q -- "$header_value" <<< "$(header "$header_name")"
  done
  if ((FAILED > 0)) && [[ ${VERBOSE:-0} == 1 ]]; then head -c 600 "$LAST_BODY"; echo; fi
done
check "at least 30 cases" test "$cases" -ge 30

# A refused body must not poison the connection: the next request on the same kept-alive
# connection is answered as itself (a body left unread would be parsed as the next request).
"$here/gen_case.sh" oversized-body > "$WORK/oversized.json"
for route in "POST /v1/plan" "GET /livez" "POST /livez"; do
  statuses=$(curl -sS -H 'Expect:' -H 'Content-Type: application/json' --data-binary "@$WORK/oversized.json" \
    -X "${route%% *}" -o /dev/null -w '%{http_code} ' --max-time 60 "$BASE_URL${route#* }" \
    --next -sS -o /dev/null -w '%{http_code}' "$BASE_URL/readyz" 2>&1)
  check_eq "oversized body on $route, then /readyz on the same connection" "413 200" "$statuses"
done
printf '%s' '{"objects": [' > "$WORK/truncated.json"
statuses=$(curl -sS -H 'Content-Type: application/json' --data-binary "@$WORK/truncated.json" -o /dev/null \
  -w '%{http_code} ' "$BASE_URL/v1/plan" --next -sS -o /dev/null -w '%{http_code}' "$BASE_URL/readyz" 2>&1)
check_eq "malformed body, then /readyz on the same connection" "400 200" "$statuses"
echo "$cases cases"

# After all of them: alive, ready, and planning as before.
check "server process still running" kill -0 "$SERVER_PID"
check_eq "readyz after the corpus" 200 "$(request GET /readyz)"
check "readyz body" jq -e '.status == "ready"' "$LAST_BODY"
check_eq "example plan after the corpus" 200 "$(post_json /v1/plan "$data/scene-small.json")"
check "example plan unchanged" cmp -s "$WORK/example-before.json" <(without_timing "$LAST_BODY")
check "example clusters after the corpus" jq -e '[.clusters[].objects] == [["a","b"],["c"]]' "$LAST_BODY"

stop_server
check_eq "SIGTERM: exit status 0" 0 "$STOP_STATUS"
finish
