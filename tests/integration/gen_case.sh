#!/usr/bin/env bash
# Writes the body of a generated bad-input case on stdout (a case file's "# generate: NAME"):
# bodies too big or too regular to keep as files. Shared by bad_input_test.sh and the contract
# test. Usage: gen_case.sh NAME PUSHMOG_CLI
set -euo pipefail
name=$1
pushmog=${2:-}

# One valid 1 cm triangle per object, 2 cm apart on a grid: validity beyond the count is moot.
objects() {  # objects N
  jq -cn --argjson n "$1" '[range($n) | {id: "o\(.)",
    polygon: [[(. % 100) * 0.02, ((. / 100) | floor) * 0.02], [(. % 100) * 0.02 + 0.01, ((. / 100) | floor) * 0.02],
              [(. % 100) * 0.02, ((. / 100) | floor) * 0.02 + 0.01]], height: 0.01}]'
}

case $name in
  deep-nesting)  # 10,000 nested arrays, well-formed: only the depth is wrong
    printf '{"objects": '
    printf '[%.0s' $(seq 10000)
    printf ']%.0s' $(seq 10000)
    printf '}'
    ;;
  many-objects)  # one object over the default limit of 20,000
    printf '{"objects": %s}' "$(objects 20001)"
    ;;
  many-vertices)  # a convex 65-gon: one vertex over the default limit of 64
    jq -cn '{objects: [{id: "round", height: 0.02, polygon: [range(65) | (. * 2 * 3.141592653589793 / 65) as $a
      | [0.3 + 0.05 * ($a | cos), 0.2 + 0.05 * ($a | sin)]]}]}'
    ;;
  oversized-body)  # 8 MiB + 1 KiB of well-formed JSON: over the default body limit of 8 MiB
    printf '{"objects": [], "padding": "'
    head -c $((8 * 1024 * 1024 + 1024)) /dev/zero | tr '\0' 'x'
    printf '"}'
    ;;
  long-id)  # a 257-byte id: one over the limit of 256
    jq -cn '{objects: [{id: ([range(257) | "i"] | add), polygon: [[0.1, 0.1], [0.14, 0.1], [0.14, 0.13]],
      height: 0.03}]}'
    ;;
  predicted-scenes-big)  # predicted_scenes asks for O(objects^2) output: refused beyond 500 objects
    "$pushmog" scene generate --objects 501 --seed 11 | jq -c '.options.predicted_scenes = true'
    ;;
  deadline-exceeded)  # 3,000 objects take about 150 ms to plan; the deadline is 1 ms
    "$pushmog" scene generate --objects 3000 --seed 12 | jq -c '.deadline_ms = 1'
    ;;
  gzip-small)  # a valid scene, gzip-compressed (sent with Content-Encoding: gzip)
    printf '%s' '{"objects":[{"id":"a","polygon":[[0.1,0.1],[0.14,0.1],[0.14,0.13],[0.1,0.13]],"height":0.03}]}' | gzip -c
    ;;
  gzip-oversized)  # 8 KiB of gzip that decodes to more than the 8 MiB limit
    "$0" oversized-body | gzip -9 -c
    ;;
  gzip-corrupt)  # says gzip, is not
    printf 'this is not gzip'
    ;;
  *)
    echo "gen_case.sh: unknown case '$name'" >&2
    exit 2
    ;;
esac
