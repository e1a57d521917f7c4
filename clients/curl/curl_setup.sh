# shellcheck shell=sh
# Sourced by every example: where the service is, where the sample files are, and curl with the
# service's bearer token.

PUSHMOG_URL=${PUSHMOG_URL:-http://127.0.0.1:8080}
examples=$(CDPATH='' cd -- "$(dirname -- "$0")" && pwd)
# shellcheck disable=SC2034  # the examples that source this read it
data=$examples/../../tests/data

# pushmog_curl CURL-ARGUMENTS...: curl that exits 22 on an HTTP error status but still prints the
# answer's body (the problem), and sends $PUSHMOG_TOKEN, when set, as Authorization: Bearer. The
# token reaches curl through a config on its stdin rather than its arguments, which every user of
# the host can read; `"` and `\` are escaped for the config's quoted string.
pushmog_curl() {
  if [ -n "${PUSHMOG_TOKEN:-}" ]; then
    printf 'header = "Authorization: Bearer %s"\n' "$(printf '%s' "$PUSHMOG_TOKEN" | sed 's/[\\"]/\\&/g')" |
      curl --config - --fail-with-body -sS "$@"
  else
    curl --fail-with-body -sS "$@"
  fi
}
