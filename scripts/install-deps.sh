#!/usr/bin/env bash
# Installs the Debian packages of the lists given (default: scripts/debian-packages.txt, what the build
# and the tests need) that are not installed yet. The container images' runtime stages pass their
# runtime lists (scripts/debian-runtime-packages*.txt).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
[ $# -gt 0 ] || set -- "$here/debian-packages.txt"
for list in "$@"; do
  [ -r "$list" ] || { echo "install-deps.sh: cannot read the package list $list" >&2; exit 2; }
done
mapfile -t wanted < <(cat "$@" | grep -v '^\s*#' | grep -v '^\s*$')
missing=()
for p in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing: ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
