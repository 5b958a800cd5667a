#!/usr/bin/env bash
# The README's curl session, verbatim, through Prism's validating proxy: the session talks
# to Prism (API=...), Prism forwards to the real server and checks every request and
# response against api_spec/openapi.yaml. Then the README's curl-only CI gate script the
# same way (rewards by text, gate jobs, the verdict route, the JUnit artifact). Passes only
# with zero violations.
# Usage: prism_session.sh SOURCE_DIR REWARDAUDIT_BINARY
set -euo pipefail
src=$1
bin=$2
prism="$src/tests/contract/node_modules/.bin/prism"
[ -x "$prism" ] || { echo "skip: $prism missing (run scripts/install-deps)"; exit 77; }
work=$(mktemp -d)
proxy_pid=""
server_pid=""
cleanup() {
  for p in "$server_pid" "$proxy_pid"; do
    if [ -n "$p" ]; then kill "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; fi
  done
  rm -rf "$work"
}
trap cleanup EXIT

bash "$src/tests/e2e/readme_block.sh" "$src/README.md" curl-session > "$work/session.sh"
bash "$src/tests/e2e/readme_block.sh" "$src/README.md" ci-curl > "$work/ci.sh"
source "$src/tests/e2e/free_port.sh"
up=$(free_port)
px=$(free_port)
[ "$up" != "$px" ] || px=$(free_port)

"$prism" proxy "$src/api_spec/openapi.yaml" "http://127.0.0.1:$up" --host 127.0.0.1 --port "$px" \
  > "$work/prism.log" 2>&1 &
proxy_pid=$!
for _ in $(seq 300); do
  grep -q 'Prism is listening' "$work/prism.log" && break
  kill -0 "$proxy_pid" 2>/dev/null || { cat "$work/prism.log"; echo "prism exited"; exit 1; }
  sleep 0.1
done
grep -q 'Prism is listening' "$work/prism.log" || { cat "$work/prism.log"; echo "prism did not start"; exit 1; }

cd "$src"
PORT=$up API=http://127.0.0.1:$px RA=$bin DB="$work/contract.db" TOKEN=contract-token \
  timeout 600 bash -euo pipefail "$work/session.sh" > "$work/out.txt"
test "$(grep -c '"state":"succeeded"' "$work/out.txt")" = 2 || { cat "$work/out.txt"; echo "session did not finish"; exit 1; }

# The session stopped its server; a fresh one for the CI gate script.
"$bin" serve --db "$work/gate.db" --port "$up" --token contract-token --log-level warn > /dev/null &
server_pid=$!
for _ in $(seq 100); do curl -sf "http://127.0.0.1:$up/healthz" >/dev/null && break; sleep 0.1; done
mkdir "$work/ci"
status=0
(cd "$work/ci" && API=http://127.0.0.1:$px TOKEN=contract-token CANDIDATE="$src/tests/data/gate/survival.rwd" \
   BASELINE="$src/tests/data/gate/centering.rwd" timeout 300 bash "$work/ci.sh") > "$work/ci.txt" 2>&1 || status=$?
test "$status" = 1 || { cat "$work/ci.txt"; echo "the CI gate script exited $status, expected 1 (fail)"; exit 1; }
forwarded=$(grep -c 'Forwarding' "$work/prism.log" || true)
violations=$(grep -c 'Violation' "$work/prism.log" || true)
echo "contract: $forwarded requests through prism, $violations violations"
if [ "$violations" != 0 ]; then grep -B3 'Violation' "$work/prism.log"; exit 1; fi
test "$forwarded" -gt 10 || { echo "too few requests went through the proxy"; exit 1; }
