#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test: the Release build's ctest (unit, property,
# integration, drivers, cell, e2e, load and deploy suites), then the sanitizer job
# (scripts/sanitize.sh: the same tests but e2e, load and deploy under ASan and UBSan, and the
# request fuzzer for PUSHMOG_FUZZ_SECONDS). Extra arguments go to both ctest runs.
# PUSHMOG_SANITIZE_JOB=0 skips the sanitizer job (a quicker local run; CI runs it).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh"
(cd "$root/build" && ctest --output-on-failure -j "${PUSHMOG_JOBS:-2}" "$@")
if [[ ${PUSHMOG_SANITIZE_JOB:-1} != 0 ]]; then
  "$root/scripts/sanitize.sh" "$@"
fi
