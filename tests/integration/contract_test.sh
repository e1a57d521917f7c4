#!/usr/bin/env bash
# The contract test: installs the pinned validators from npm (`npm ci` from contract/package-lock.json
# into NODE_DIR, once per lock file), starts the real server and runs contract/contract.js: the
# OpenAPI document validated with @apidevtools/swagger-parser, the server's answers validated with
# ajv (JSON Schema 2020-12) against the document's schemas.
# Usage: contract_test.sh SERVER_BINARY PUSHMOG_CLI DATA_DIR NODE_DIR
here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
server=$1
pushmog=$2
data=$3
node_dir=${4:-$WORK/node}

if ! command -v node > /dev/null || ! command -v npm > /dev/null; then
  fail "node and npm installed" "the contract test needs node >= 18 and npm"
  finish
fi
node_major=$(node -p 'process.versions.node.split(".")[0]')
if ((node_major < 18)); then
  fail "node >= 18" "node $(node --version)"
  finish
fi

# npm ci only when the lock file changed since the last install.
mkdir -p "$node_dir"
stamp=$node_dir/.installed-lock
if ! cmp -s "$here/contract/package-lock.json" "$stamp" || [[ ! -d $node_dir/node_modules ]]; then
  cp "$here/contract/package.json" "$here/contract/package-lock.json" "$node_dir/"
  if (cd "$node_dir" && npm ci --no-audit --no-fund --loglevel=error); then
    cp "$here/contract/package-lock.json" "$stamp"
  else
    fail "npm ci" "could not install the validators from the npm registry"
    finish
  fi
fi

start_server "$server"
NODE_PATH=$node_dir/node_modules node "$here/contract/contract.js" \
  --spec "$here/../../api/openapi.yaml" --base "$BASE_URL" --pushmog "$pushmog" --data "$data" \
  --cases "$here/bad" --gen "$here/gen_case.sh" --work "$WORK"
status=$?
check "contract.js passed" test "$status" -eq 0
stop_server
check_eq "SIGTERM: exit status 0" 0 "$STOP_STATUS"
finish
