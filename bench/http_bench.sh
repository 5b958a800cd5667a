#!/usr/bin/env bash
# HTTP throughput of `rewardaudit serve` on loopback (issue 7's bar: ≥ 10 000 req/s for
# GET /v1/jobs/{id} on a 2-core machine). Starts the server on 127.0.0.1 on a free port
# with a fresh store, creates a (small, finished) rank job, then drives
#   GET  /v1/jobs/{id}      and     POST /v1/validate (paper reward 3)
# with wrk for a bounded time each and prints requests/s and p99 latency.
#
#   bench/http_bench.sh [BINARY] [SECONDS] [THREADS] [CONNECTIONS]
#   defaults:            build/rewardaudit  10  2  32
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
bin=${1:-$root/build/rewardaudit}
secs=${2:-10}
threads=${3:-2}
conns=${4:-32}
command -v wrk >/dev/null || { echo "wrk is not installed (scripts/install-deps installs it)"; exit 1; }
command -v curl >/dev/null || { echo "curl is not installed"; exit 1; }

work=$(mktemp -d)
server=""
cleanup() {
  if [ -n "$server" ]; then kill "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

"$bin" serve --db "$work/bench.db" --host 127.0.0.1 --port 0 --log-level warn \
  --http-threads $((conns + 16)) > "$work/out" 2> "$work/err" &
server=$!
for _ in $(seq 100); do grep -q '^listening on' "$work/out" 2>/dev/null && break; sleep 0.1; done
port=$(sed -n 's/^listening on http:\/\/127.0.0.1:\([0-9]*\)$/\1/p' "$work/out")
test -n "$port" || { echo "server did not start"; cat "$work/err"; exit 1; }
api=http://127.0.0.1:$port

job=$(curl -sS --fail-with-body -X POST "$api/v1/jobs" -d '{"kind":"rank",
  "rewards":[{"name":"r5","source":"off_track ? -1 : 1"}],
  "tracks":{"seed":0,"count":2},"mcts":{"iterations":10},"env":{"max_steps":100}}' \
  | grep -o '"id":"job_[0-9a-f]*"' | head -1 | cut -d'"' -f4)
curl -sS "$api/v1/jobs/$job?wait=60" -o /dev/null

source_json=$(sed -e 's/\\/\\\\/g' -e 's/"/\\"/g' "$root/reward/specs/paper_r3.rwd" | awk '{printf "%s\\n", $0}')
cat > "$work/validate.lua" <<LUA
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = [==[{"source":"$source_json"}]==]
LUA

run() {  # label, wrk args…
  local label=$1; shift
  local out
  out=$(wrk -t"$threads" -c"$conns" -d"${secs}s" --latency "$@")
  local rps p99 errors
  rps=$(echo "$out" | awk '/^Requests\/sec:/ {print $2}')
  p99=$(echo "$out" | awk '$1 == "99%" {print $2}')
  errors=$(echo "$out" | awk '/Non-2xx or 3xx responses:/ {print $5}')
  printf '%-24s %12s req/s   p99 %8s   non-2xx %s\n' "$label" "$rps" "$p99" "${errors:-0}"
}

echo "rewardaudit HTTP benchmark: $threads wrk threads, $conns connections, ${secs}s each, 127.0.0.1 ($(nproc) cores)"
run "GET /v1/jobs/{id}" "$api/v1/jobs/$job"
run "POST /v1/validate" -s "$work/validate.lua" "$api/v1/validate"
