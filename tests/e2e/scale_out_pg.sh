#!/usr/bin/env bash
# Scale-out end to end (docs/scale-out.md): one throw-away PostgreSQL cluster, one server
# that only serves (--workers 0), two `rewardaudit worker` processes. A rank job of the
# five paper rewards is claimed by one worker, which splits it into tasks that both
# workers run; that worker is SIGKILLed mid-job; the database is restarted while the other
# worker runs the job again (keeping the tasks already done); the job completes, both
# workers ran its tasks, and its result equals, apart from timings, the one
# `serve --db x.db --task-size 0` (SQLite, the job whole in one process) gives.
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

# submit API: registers the paper rewards and submits the rank job; prints its id.
submit() {
  local api=$1 ids=""
  for r in 1 2 3 4 5; do
    local id
    id=$(curl -sS --fail-with-body -H 'Content-Type: text/plain' --data-binary "@$src/reward/specs/paper_r$r.rwd" \
      "$api/v1/rewards?name=paper_r$r" | json 'd["id"]')
    ids="$ids${ids:+,}\"$id\""
  done
  curl -sS --fail-with-body "$api/v1/jobs" -H 'Content-Type: application/json' -d "{
    \"kind\": \"rank\", \"rewards\": [$ids], \"tracks\": {\"seed\": 3, \"count\": 10},
    \"mcts\": {\"iterations\": 200, \"depth\": 25}, \"env\": {\"max_steps\": 300}}" | json 'd["id"]'
}

start_server "$URL" server --workers 0
API=$api
[ "$(curl -sS "$API/healthz" | json 'd["store"]["backend"]')" = postgresql ] || fail "healthz backend"
for w in a b; do
  "$ra" worker --db "$URL" --worker-id "w-$w" --lease 5 --heartbeat 0.25 --job-threads 1 >"$work/worker-$w.log" 2>&1 &
  pids+=($!)
done
for _ in $(seq 100); do
  [ "$(curl -sS "$API/v1/workers" | json 'd["count"]')" = 2 ] && break
  sleep 0.1
done
[ "$(curl -sS "$API/v1/workers" | json 'd["count"]')" = 2 ] || fail "/v1/workers does not list both workers"

JOB=$(submit "$API")
echo "rank job $JOB"
# Wait until a worker runs it and has made progress, then SIGKILL that worker.
victim=""
for _ in $(seq 300); do
  victim=$(curl -sS "$API/v1/workers" | json '" ".join(str(w["pid"]) for w in d["workers"] if w["running"] > 0)')
  progress=$(curl -sS "$API/v1/jobs/$JOB" | json 'd["progress"]')
  if [ -n "$victim" ] && python3 -c "import sys; sys.exit(0 if float('$progress') > 0.05 else 1)"; then break; fi
  sleep 0.1
done
[ -n "$victim" ] || fail "no worker ever ran the job"
kill -9 "$victim"
echo "SIGKILLed worker pid $victim at progress $progress"

# The survivor re-claims it once the lease lapses; restart the database while it runs.
for _ in $(seq 200); do
  [ "$(curl -sS "$API/v1/jobs/$JOB" | json 'd["attempts"]')" = 2 ] && break
  sleep 0.1
done
[ "$(curl -sS "$API/v1/jobs/$JOB" | json 'd["attempts"]')" = 2 ] || fail "the job was not re-claimed"
bash "$src/tests/pg/pg_cluster.sh" restart "$work/pg"
echo "database restarted during attempt 2"

final=$(wait_final "$API" "$JOB")
# The long poll saw the remote worker's finish within a fraction of a second (the server
# re-reads the store while it waits; no event reaches it from another process).
lag=$(echo "$final" | python3 -c '
import datetime, json, sys
f = datetime.datetime.fromisoformat(json.load(sys.stdin)["finished_at"].replace("Z", "+00:00"))
print((datetime.datetime.now(datetime.timezone.utc) - f).total_seconds())')
python3 -c "import sys; sys.exit(0 if $lag < 3 else 1)" || fail "the long poll answered ${lag} s after the job finished"
[ "$(echo "$final" | json 'd["state"]')" = succeeded ] || fail "job ended $(echo "$final" | json 'd["state"], d["error"]')"
[ "$(echo "$final" | json 'd["crashes"]')" = 1 ] || fail "crashes != 1"
[ "$(curl -sS "$API/v1/workers" | json 'd["count"]')" = 1 ] || fail "the killed worker is still listed"
pg_ranking=$(echo "$final" | result_without_timings)
# Both workers ran tasks of this job (the victim before it died).
for w in a b; do
  n=$(grep -c "event=task_end job=$JOB " "$work/worker-$w.log" || true)
  [ "${n:-0}" -gt 0 ] || fail "worker $w ran no task of the job"
  echo "worker $w ran $n tasks"
done

# The same config on the SQLite default, the job whole in one worker process.
start_server "$work/x.db" sqlite --task-size 0
SQ=$api
SJOB=$(submit "$SQ")
sq_ranking=$(wait_final "$SQ" "$SJOB" | result_without_timings)
[ "$pg_ranking" = "$sq_ranking" ] || fail "results differ:
postgresql: $pg_ranking
sqlite:     $sq_ranking"
echo "results equal apart from timings: $(echo "$pg_ranking" | python3 -c 'import json,sys; print([r["name"] for r in json.load(sys.stdin)["ranking"]])')"

# Graceful drain: SIGTERM, the idle worker leaves the list and exits 0.
survivor=$(curl -sS "$API/v1/workers" | json 'd["workers"][0]["pid"]')
kill -TERM "$survivor"
for _ in $(seq 100); do kill -0 "$survivor" 2>/dev/null || break; sleep 0.1; done
kill -0 "$survivor" 2>/dev/null && fail "worker did not exit on SIGTERM"
wait "$survivor" || fail "worker exited non-zero after SIGTERM"
[ "$(curl -sS "$API/v1/workers" | json 'd["count"]')" = 0 ] || fail "drained worker still listed"
echo "PASS"
