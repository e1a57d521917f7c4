#!/usr/bin/env bash
# Writes the body of a generated bad-input case on stdout (a case file's "# generate: NAME"):
# bodies too big, too regular or too binary to keep as files (images, multipart bodies). Shared
# by bad_input_test.sh and the contract test. Usage: gen_case.sh NAME PUSHMOG_CLI
set -euo pipefail
name=$1
pushmog=${2:-}
here=$(cd "$(dirname "$0")" && pwd)
data=$here/../data
png() { python3 "$here/make_png.py" "$@"; }

# A 16x16 grey baseline JPEG (OpenCV, quality 50): 629 bytes, its frame header at byte 158.
grey_jpeg() {
  base64 -d <<'JPEG'
/9j/4AAQSkZJRgABAQAAAQABAAD/2wBDABALDA4MChAODQ4SERATGCgaGBYWGDEjJR0oOjM9PDkzODdASFxOQERXRTc4UG1RV19i
Z2hnPk1xeXBkeFxlZ2P/2wBDARESEhgVGC8aGi9jQjhCY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2NjY2Nj
Y2NjY2NjY2P/wAARCAAQABADASIAAhEBAxEB/8QAHwAAAQUBAQEBAQEAAAAAAAAAAAECAwQFBgcICQoL/8QAtRAAAgEDAwIEAwUF
BAQAAAF9AQIDAAQRBRIhMUEGE1FhByJxFDKBkaEII0KxwRVS0fAkM2JyggkKFhcYGRolJicoKSo0NTY3ODk6Q0RFRkdISUpTVFVW
V1hZWmNkZWZnaGlqc3R1dnd4eXqDhIWGh4iJipKTlJWWl5iZmqKjpKWmp6ipqrKztLW2t7i5usLDxMXGx8jJytLT1NXW19jZ2uHi
4+Tl5ufo6erx8vP09fb3+Pn6/8QAHwEAAwEBAQEBAQEBAQAAAAAAAAECAwQFBgcICQoL/8QAtREAAgECBAQDBAcFBAQAAQJ3AAEC
AxEEBSExBhJBUQdhcRMiMoEIFEKRobHBCSMzUvAVYnLRChYkNOEl8RcYGRomJygpKjU2Nzg5OkNERUZHSElKU1RVVldYWVpjZGVm
Z2hpanN0dXZ3eHl6goOEhYaHiImKkpOUlZaXmJmaoqOkpaanqKmqsrO0tba3uLm6wsPExcbHyMnK0tPU1dbX2Nna4uPk5ebn6Onq
8vP09fb3+Pn6/9oADAMBAAIRAxEAPwAooooA/9k=
JPEG
}

# multipart/form-data bodies with the boundary the case files name in their Content-Type.
boundary=pushmog-case-boundary
part() {  # part NAME CONTENT_TYPE ("" for none): the content comes from stdin
  printf -- '--%s\r\nContent-Disposition: form-data; name="%s"; filename="%s"\r\n' "$boundary" "$1" "$1"
  if [[ -n $2 ]]; then printf 'Content-Type: %s\r\n' "$2"; fi
  printf '\r\n'
  cat
  printf '\r\n'
}
end_parts() { printf -- '--%s--\r\n' "$boundary"; }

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
  truncated-png)  # the example's image cut after 2,000 bytes: the header reads, the pixels do not
    head -c 2000 "$data/scene-small.png"
    ;;
  truncated-jpeg)  # a JPEG cut before its frame header
    grey_jpeg | head -c 120
    ;;
  zero-size-png)  # a well-formed PNG whose header declares 0 x 0 pixels
    png 4 4 --declare 0x0
    ;;
  huge-png)  # 71 bytes that declare 100,000 x 100,000 pixels: refused by the header, never decoded
    png 4 4 --declare 100000x100000
    ;;
  grey-png)  # decodable, but nothing to calibrate by: no markers
    png 320 240
    ;;
  grey-jpeg)
    grey_jpeg
    ;;
  scene-png)  # the example scene as the simulated camera sees it
    cat "$data/scene-small.png"
    ;;
  multipart-depth-wrong-size)  # a 64 x 48 depth image for a 1280 x 720 colour image
    part image image/png < "$data/scene-small.png"
    png 64 48 --grey --bits 16 --value 900 | part depth image/png
    end_parts
    ;;
  multipart-depth-8-bit)  # depth must be 16-bit
    part image image/png < "$data/scene-small.png"
    png 1280 720 --grey | part depth image/png
    end_parts
    ;;
  multipart-unknown-part)
    png 32 32 | part image image/png
    printf 'red' | part colour text/plain
    end_parts
    ;;
  multipart-without-image)
    printf '{}' | part request application/json
    end_parts
    ;;
  multipart-image-wrong-type)
    png 32 32 | part image text/plain
    end_parts
    ;;
  multipart-bad-calibration)  # the JSON part is read before the image is decoded
    png 32 32 | part image image/png
    printf '%s' '{"calibration": {"markers": {"size": -1}, "intrinsics": {"fx": 0, "fy": 900, "cx": 640, "cy": 360},
      "lens": "wide"}, "perception": {"depth_scale": 3}}' | part request application/json
    end_parts
    ;;
  multipart-objects-in-request)  # the objects come from the image
    png 32 32 | part image image/png
    printf '%s' '{"objects": []}' | part request ""
    end_parts
    ;;
  multipart-request-malformed)
    png 32 32 | part image image/png
    printf '{"calibration": ' | part request application/json
    end_parts
    ;;
  multipart-scene-with-request)  # the example scene's image, planned with mog
    part image image/png < "$data/scene-small.png"
    printf '%s' '{"policy": "mog", "options": {"seed": 2}}' | part request application/json
    end_parts
    ;;
  *)
    echo "gen_case.sh: unknown case '$name'" >&2
    exit 2
    ;;
esac
