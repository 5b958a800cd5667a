#!/usr/bin/env bash
# Scale-out end to end (docs/scale-out.md): one throw-away PostgreSQL cluster, one server
# that only serves (--workers 0), two `rewardaudit worker` processes. A rank job of the
# five paper rewards is claimed by worker a, which splits it into tasks that both workers
# run. Worker a holds its second task (the test-only fault point, docs/service.md
# "Testing"): the job cannot finish while it lives. The database is restarted then (both
# workers ride it out), and a is SIGKILLed holding the job's lease and that task's; the
# other worker claims the job again (keeping the tasks already done) and completes it.
# Both workers ran its tasks, and its result equals, apart from timings, the one
# `serve --db x.db --task-size 0` (SQLite, the job whole in one process) gives. Nothing
# waits on time: each step waits for an event it observes, with a deadline.
# Exit 77 (skipped) only when no PostgreSQL server binaries are installed.
set -euo pipefail
src=${1:?source dir}
ra=${2:?rewardaudit binary}
. "$src/tests/e2e/pg_e2e.sh"
e2e_init scale-out
on_exit+=("bash \"$src/tests/pg/pg_cluster.sh\" stop \"$work/pg\"")

bash "$src/tests/pg/pg_cluster.sh" start "$work/pg"
if [ ! -f "$work/pg/url" ]; then echo "skipped: $(cat "$work/pg/unavailable")"; exit 77; fi
URL=$(cat "$work/pg/url")

# submit API: registers the paper rewards and submits the rank job; prints its id. Small on
# purpose (30 episodes, 6 tasks of 5): the hold, not the job's length, keeps it unfinished.
submit() {
  local api=$1 ids
  ids=$(paper_rewards "$api" 5)
  curl -sS --fail-with-body "$api/v1/jobs" -H 'Content-Type: application/json' -d "{
    \"kind\": \"rank\", \"rewards\": [$ids], \"tracks\": {\"seed\": 3, \"count\": 6},
    \"mcts\": {\"iterations\": 40, \"depth\": 15}, \"env\": {\"max_steps\": 150}}" | json 'd["id"]'
}

# The same config on the SQLite default, the job whole in one worker process: started now,
# compared at the end (it runs while the PostgreSQL part waits on its events).
start_server "$work/x.db" sqlite --task-size 0
SQ=$api
SJOB=$(submit "$SQ")

start_server "$URL" server --workers 0
API=$api
[ "$(curl -sS "$API/healthz" | json 'd["store"]["backend"]')" = postgresql ] || fail "healthz backend"
start_worker() {  # start_worker NAME EXTRA...
  local w=$1
  shift
  "$ra" worker --db "$URL" --worker-id "w-$w" --lease 5 --heartbeat 0.25 --job-threads 1 "$@" >"$work/worker-$w.log" 2>&1 &
  pids+=($!)
}
workers_count() { expect_eq "$1" eval 'curl -sS "$API/v1/workers" | json "d[\"count\"]"'; }

# Worker a alone claims the job; it holds at its second task claim (its first task done).
marker=$work/hold
# shellcheck disable=SC2046
start_worker a $(hold_flags "$marker" rank 2)
wait_until 30 "worker a is not listed" workers_count 1
JOB=$(submit "$API")
echo "rank job $JOB"
wait_until 60 "worker a did not claim the job" grep -q "event=job_start job=$JOB " "$work/worker-a.log"
start_worker b
wait_holder "$marker" 120 "$API" "$JOB"
[ "$(marker_field "$marker" job)" = "$JOB" ] || fail "the holder held another job's task"
grep -q "event=task_end job=$JOB " "$work/worker-a.log" || fail "worker a had run no task before it held"
job_is() { expect_eq "$1" eval 'curl -sS "$API/v1/jobs/$JOB" | json "d[\"state\"], d[\"attempts\"]"'; }
# a renews the job's lease, and cannot finish it: restart the database meanwhile.
job_is "('running', 1)" >/dev/null || fail "the job is $(job_is x) while a holds, not running attempt 1"
bash "$src/tests/pg/pg_cluster.sh" restart "$work/pg"
echo "database restarted while worker a held the job"
wait_until 60 "the server did not read the store after the restart" curl -sf -o /dev/null "$API/v1/jobs/$JOB"
kill_reap "$holder"
echo "SIGKILLed worker a (pid $holder), holding the job and task $(marker_field "$marker" task)"

final=$(wait_final "$API" "$JOB")
# The long poll saw the remote worker's finish within a fraction of a second (the server
# re-reads the store while it waits; no event reaches it from another process).
# (Measured at the poll's answer, not when this script got round to it on a loaded machine.)
lag=$(echo "$final" | python3 -c '
import datetime, json, sys
f = datetime.datetime.fromisoformat(json.load(sys.stdin)["finished_at"].replace("Z", "+00:00"))
print(float(sys.argv[1]) - f.timestamp())' "$(cat "$work/answered_at")")
python3 -c "import sys; sys.exit(0 if $lag < 3 else 1)" || fail "the long poll answered ${lag} s after the job finished"
[ "$(echo "$final" | json 'd["state"]')" = succeeded ] || fail "job ended $(echo "$final" | json 'd["state"], d["error"]')"
[ "$(echo "$final" | json 'd["crashes"]')" = 1 ] || fail "crashes != 1"
[ "$(echo "$final" | json 'd["attempts"]')" = 2 ] || fail "the job was not re-claimed (attempts != 2)"
grep -q "event=job_start job=$JOB kind=rank attempt=2 worker=w-b" "$work/worker-b.log" || fail "b did not run attempt 2"
wait_until 30 "the killed worker is still listed" workers_count 1
pg_ranking=$(echo "$final" | result_without_timings)
# Both workers ran tasks of this job (the victim before it died).
for w in a b; do
  n=$(grep -c "event=task_end job=$JOB " "$work/worker-$w.log" || true)
  [ "${n:-0}" -gt 0 ] || fail "worker $w ran no task of the job"
  echo "worker $w ran $n tasks"
done

sq_ranking=$(wait_final "$SQ" "$SJOB" | result_without_timings)
[ "$pg_ranking" = "$sq_ranking" ] || fail "results differ:
postgresql: $pg_ranking
sqlite:     $sq_ranking"
echo "results equal apart from timings: $(echo "$pg_ranking" | python3 -c 'import json,sys; print([r["name"] for r in json.load(sys.stdin)["ranking"]])')"

# Graceful drain: SIGTERM, the idle worker leaves the list and exits 0.
survivor=$(curl -sS "$API/v1/workers" | json 'd["workers"][0]["pid"]')
kill -TERM "$survivor"
wait_until 30 "worker did not exit on SIGTERM" gone "$survivor"
wait "$survivor" || fail "worker exited non-zero after SIGTERM"
[ "$(curl -sS "$API/v1/workers" | json 'd["count"]')" = 0 ] || fail "drained worker still listed"
echo "PASS"
