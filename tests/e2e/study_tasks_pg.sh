#!/usr/bin/env bash
# A `study` job as tasks on the shared PostgreSQL test cluster (CTest fixture pg): a server
# that only serves and two workers; the study's MCTS episodes and its DQN trainings are
# tasks both workers run. Worker a claims the job (it coordinates); the helper b holds its
# second training task (the test-only fault point, docs/service.md "Testing") and is
# SIGKILLed holding that task's lease, the task unfinished; the coordinator claims it again
# once the lease lapses. The job succeeds in its first attempt, both workers ran training
# tasks, and its result equals, apart from CPU times, the study run whole in one worker
# process (`serve --db x.db --task-size 0`, SQLite). Each step waits for an event.
set -euo pipefail
src=${1:?source dir}
ra=${2:?rewardaudit binary}
state=${3:?pg fixture state dir}
. "$src/tests/e2e/pg_e2e.sh"
e2e_init study
fixture_database "$state" "study$$"

# Two rewards inline; two speed levels and a budget level not reused give 2 × 3 × 2 = 12
# agents of 2 000–4 000 training steps; under the sanitizers (RA_SANITIZED, docs/build.md
# "CI") 1 000–2 000, the smallest budgets a study takes: the same 12 agents and tasks, the
# trainings (most of the test's CPU, twice over: both runs train them all) half as long.
dqn='"dqn_checkpoints": [2000, 4000], "dqn_steps": 4000'
[ -z "${RA_SANITIZED:-}" ] || dqn='"dqn_checkpoints": [1000, 2000], "dqn_steps": 2000'
submit() {
  curl -sS --fail-with-body "$1/v1/jobs" -d '{"kind": "study",
    "rewards": [{"name": "survival", "source": "off_track ? 0 : 1"},
                {"name": "centering", "source": "off_track ? -100 : 1 - abs(d)"}],
    "study": {"speed_ladder": {"axis": "speed", "levels": [10, 20]},
              "budget_ladder": {"axis": "iterations", "levels": [5, 10]},
              '"$dqn"', "train_seeds": 2,
              "tracks": {"seed": 7, "count": 3}, "iterations": 20, "max_steps": 80, "bootstrap": 100}}' |
    json 'd["id"]'
}

# The study whole in one worker process on SQLite: started now, compared at the end.
start_server "$work/x.db" sqlite --task-size 0
SQ=$api
SJOB=$(submit "$SQ")

start_server "$URL" server --workers 0
API=$api
start_worker() {  # start_worker NAME EXTRA...
  local w=$1
  shift
  "$ra" worker --db "$URL" --worker-id "study-$w" --lease 2 --heartbeat 0.25 --job-threads 1 --task-size 2 "$@" \
    >"$work/worker-$w.log" 2>&1 &
  pids+=($!)
}
workers_count() { expect_eq "$1" eval 'curl -sS "$API/v1/workers" | json "d[\"count\"]"'; }

# The coordinator a alone claims the job; then the helper b starts, to hold its second
# training task (its first one done).
start_worker a
wait_until 30 "worker a is not listed" workers_count 1
JOB=$(submit "$API")
echo "study job $JOB"
wait_until 60 "worker a did not claim the job" grep -q "event=job_start job=$JOB " "$work/worker-a.log"
marker=$work/hold
# shellcheck disable=SC2046
start_worker b $(hold_flags "$marker" training 2)
wait_holder "$marker" 600 "$API" "$JOB"
[ "$(marker_field "$marker" job)" = "$JOB" ] || fail "the helper held another job's task"
grep -q "event=task_end job=$JOB .*type=training" "$work/worker-b.log" || fail "the helper ran no training task before it held"
held_task=$(marker_field "$marker" task)
kill_reap "$holder"
echo "SIGKILLed helper study-b (pid $holder) holding training task $held_task"

final=$(wait_final "$API" "$JOB" 40)
[ "$(echo "$final" | json 'd["state"]')" = succeeded ] || fail "job ended $(echo "$final" | json 'd["state"], d["error"]')"
[ "$(echo "$final" | json 'd["attempts"]')" = 1 ] || fail "the coordinator's job was re-run"
for w in a b; do
  n=$(grep -c "event=task_end job=$JOB .*type=training" "$work/worker-$w.log" || true)
  e=$(grep -c "event=task_end job=$JOB .*type=episodes" "$work/worker-$w.log" || true)
  echo "worker study-$w ran ${n:-0} training and ${e:-0} episode tasks"
  [ "${n:-0}" -gt 0 ] || fail "worker study-$w ran no training task"
done
# The helper died holding that training task: once its lease lapsed the coordinator ran it.
grep -q "event=task_end job=$JOB task=$held_task type=training worker=study-a attempt=2 ok=true" "$work/worker-a.log" ||
  fail "the held training task $held_task was not claimed again after the helper died"
arts=$(curl -sS "$API/v1/jobs/$JOB/artifacts" | json '" ".join(sorted(a["name"] for a in d["artifacts"]))')
[ "$arts" = "budget.svg ladder_random.svg results.md" ] || fail "artifacts: $arts"
pg_result=$(echo "$final" | result_without_timings)

sq_result=$(wait_final "$SQ" "$SJOB" 40 | result_without_timings)
[ "$pg_result" = "$sq_result" ] || fail "results differ:
postgresql: $pg_result
sqlite:     $sq_result"
echo "results equal apart from CPU times: τ on the areas $(echo "$pg_result" |
  python3 -c 'import json,sys; print(json.load(sys.stdin)["speed_ladder"]["areas"])' | head -c 200)"
echo "PASS"
