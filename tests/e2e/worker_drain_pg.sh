#!/usr/bin/env bash
# `rewardaudit worker` on the shared PostgreSQL test cluster (CTest fixture pg): one
# worker with --concurrency 2 runs two jobs at once (/v1/workers shows 2/2 running);
# SIGTERM drains it (state draining, both jobs finish, exit 0, its row is gone); a second
# worker given SIGTERM twice puts its running job back in the queue (not a crash) and exits;
# a third with --exit-when-idle runs that job and exits 0 once the queue stays empty.
set -euo pipefail
src=${1:?source dir}
ra=${2:?rewardaudit binary}
state=${3:?pg fixture state dir}
. "$src/tests/e2e/pg_e2e.sh"
e2e_init drain
fixture_database "$state" "drain$$"

port=$(free_port)
"$ra" serve --db "$URL" --workers 0 --port "$port" --log-level warn >"$work/serve.log" 2>&1 &
pids+=($!)
API="http://127.0.0.1:$port"
for _ in $(seq 150); do curl -sf "$API/healthz" >/dev/null 2>&1 && break; sleep 0.1; done
rid=$(curl -sS --fail-with-body -H 'Content-Type: text/plain' --data-binary "@$src/reward/specs/paper_r3.rwd" \
  "$API/v1/rewards?name=paper_r3" | json 'd["id"]')
submit() {  # submit SEED: a rank job of a few seconds on one thread
  curl -sS --fail-with-body "$API/v1/jobs" -H 'Content-Type: application/json' -d "{\"kind\": \"rank\",
    \"rewards\": [\"$rid\"], \"tracks\": {\"seed\": $1, \"count\": 40}, \"mcts\": {\"iterations\": 200, \"depth\": 25},
    \"env\": {\"max_steps\": 300}}" | json 'd["id"]'
}
field() { curl -sS "$API/v1/jobs/$1" | json "d[\"$2\"]"; }
workers() { curl -sS "$API/v1/workers" | json "$1"; }

J1=$(submit 1)
J2=$(submit 2)
# --task-size 0: each slot runs a job whole. (Split into tasks, the second slot would help
# with the first job's tasks before it claims the second job, and the drain would leave
# the second job queued — right for a drain, but not what this case checks.)
"$ra" worker --db "$URL" --worker-id drain-a --concurrency 2 --job-threads 1 --task-size 0 --heartbeat 0.2 >"$work/a.log" 2>&1 &
A=$!
pids+=($A)
for _ in $(seq 100); do [ "$(workers 'd["running"]')" = 2 ] && break; sleep 0.1; done
[ "$(workers 'd["running"]')" = 2 ] || fail "one worker with --concurrency 2 does not run 2 jobs"
[ "$(workers 'd["workers"][0]["concurrency"]')" = 2 ] || fail "concurrency not reported"
kill -TERM "$A"
for _ in $(seq 30); do [ "$(workers 'd["workers"][0]["state"] if d["workers"] else ""')" = draining ] && break; sleep 0.1; done
[ "$(workers 'd["workers"][0]["state"] if d["workers"] else ""')" = draining ] || fail "not shown draining"
wait "$A" || fail "drained worker exited non-zero"
[ "$(field "$J1" state)" = succeeded ] && [ "$(field "$J2" state)" = succeeded ] || fail "drain did not finish both jobs"
[ "$(workers 'd["count"]')" = 0 ] || fail "drained worker still listed"
echo "drain: both jobs finished, worker exited 0"

J3=$(submit 3)
"$ra" worker --db "$URL" --worker-id drain-b --job-threads 1 --heartbeat 0.2 >"$work/b.log" 2>&1 &
B=$!
pids+=($B)
for _ in $(seq 100); do [ "$(field "$J3" state)" = running ] && break; sleep 0.1; done
[ "$(field "$J3" state)" = running ] || fail "job 3 never ran"
kill -TERM "$B"
sleep 0.3
kill -TERM "$B"
for _ in $(seq 50); do kill -0 "$B" 2>/dev/null || break; sleep 0.1; done
kill -0 "$B" 2>/dev/null && fail "a second SIGTERM did not end the worker"
wait "$B" || fail "worker exited non-zero after the second SIGTERM"
[ "$(field "$J3" state)" = queued ] || fail "job 3 is $(field "$J3" state), not back in the queue"
[ "$(field "$J3" crashes)" = 0 ] || fail "a requeue counted as a crash"
echo "second SIGTERM: job re-queued, worker exited 0"

# A batch-system worker: takes the re-queued job, then exits 0 once the queue stays empty.
"$ra" worker --db "$URL" --worker-id drain-c --job-threads 1 --exit-when-idle 1 >"$work/c.log" 2>&1 &
C=$!
pids+=($C)
for _ in $(seq 600); do kill -0 "$C" 2>/dev/null || break; sleep 0.1; done
kill -0 "$C" 2>/dev/null && fail "--exit-when-idle worker did not exit"
wait "$C" || fail "--exit-when-idle worker exited non-zero"
[ "$(field "$J3" state)" = succeeded ] || fail "job 3 is $(field "$J3" state) after the idle-exit worker"
echo "PASS"
