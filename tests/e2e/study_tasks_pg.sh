#!/usr/bin/env bash
# A `study` job as tasks on the shared PostgreSQL test cluster (CTest fixture pg): a server
# that only serves and two workers; the study's MCTS episodes and its DQN trainings are
# tasks both workers run; the worker that is not coordinating the job is SIGKILLed while
# agents train (its task is claimed again once its lease lapses); the job succeeds, both
# workers ran training tasks, and its result equals, apart from CPU times, the study run
# whole in one worker process (`serve --db x.db --task-size 0`, SQLite).
set -euo pipefail
src=${1:?source dir}
ra=${2:?rewardaudit binary}
state=${3:?pg fixture state dir}
. "$src/tests/e2e/pg_e2e.sh"
e2e_init study
fixture_database "$state" "study$$"

# Two rewards inline; two speed levels and a budget level not reused give 2 × 3 × 2 = 12
# agents of 2 000–4 000 training steps (the test runs under ASan too: kept small).
submit() {
  curl -sS --fail-with-body "$1/v1/jobs" -d '{"kind": "study",
    "rewards": [{"name": "survival", "source": "off_track ? 0 : 1"},
                {"name": "centering", "source": "off_track ? -100 : 1 - abs(d)"}],
    "study": {"speed_ladder": {"axis": "speed", "levels": [10, 20]},
              "budget_ladder": {"axis": "iterations", "levels": [5, 10]},
              "dqn_checkpoints": [2000, 4000], "dqn_steps": 4000, "train_seeds": 2,
              "tracks": {"seed": 7, "count": 3}, "iterations": 20, "max_steps": 80, "bootstrap": 100}}' |
    json 'd["id"]'
}

start_server "$URL" server --workers 0
API=$api
for w in a b; do
  "$ra" worker --db "$URL" --worker-id "study-$w" --lease 2 --heartbeat 0.25 --job-threads 1 --task-size 2 \
    >"$work/worker-$w.log" 2>&1 &
  pids+=($!)
  eval "pid_$w=$!"
done
for _ in $(seq 100); do
  [ "$(curl -sS "$API/v1/workers" | json 'd["count"]')" = 2 ] && break
  sleep 0.1
done

JOB=$(submit "$API")
echo "study job $JOB"
# The coordinator is the worker running the job; once trainings have started (the MCTS
# ladders are a few per cent of the estimated work) and the helper has run a training
# task, SIGKILL the helper.
helper=""
for _ in $(seq 600); do
  coordinator=$(curl -sS "$API/v1/workers" | json '" ".join(w["id"] for w in d["workers"] if w["running"] > 0)')
  if [ "$coordinator" = study-a ]; then helper=b; elif [ "$coordinator" = study-b ]; then helper=a; fi
  if [ -n "$helper" ] && grep -q "event=task_end job=$JOB .*type=training" "$work/worker-$helper.log"; then break; fi
  helper=""
  sleep 0.05
done
[ -n "$helper" ] || fail "the helper never ran a training task"
victim=$(eval echo "\$pid_$helper")
kill -9 "$victim"
echo "SIGKILLed helper study-$helper (pid $victim) at progress $(curl -sS "$API/v1/jobs/$JOB" | json 'd["progress"]')"

final=$(wait_final "$API" "$JOB" 40)
[ "$(echo "$final" | json 'd["state"]')" = succeeded ] || fail "job ended $(echo "$final" | json 'd["state"], d["error"]')"
[ "$(echo "$final" | json 'd["attempts"]')" = 1 ] || fail "the coordinator's job was re-run"
for w in a b; do
  n=$(grep -c "event=task_end job=$JOB .*type=training" "$work/worker-$w.log" || true)
  e=$(grep -c "event=task_end job=$JOB .*type=episodes" "$work/worker-$w.log" || true)
  echo "worker study-$w ran ${n:-0} training and ${e:-0} episode tasks"
  [ "${n:-0}" -gt 0 ] || fail "worker study-$w ran no training task"
done
# The helper died holding a training task (it claims the next as soon as one ends): once
# that task's lease lapsed the coordinator ran it again.
coord=$([ "$helper" = a ] && echo b || echo a)
grep -q "event=task_end job=$JOB .*type=training .*attempt=2 ok=true" "$work/worker-$coord.log" ||
  fail "no training task was claimed again after the helper died"
arts=$(curl -sS "$API/v1/jobs/$JOB/artifacts" | json '" ".join(sorted(a["name"] for a in d["artifacts"]))')
[ "$arts" = "budget.svg ladder_random.svg results.md" ] || fail "artifacts: $arts"
pg_result=$(echo "$final" | result_without_timings)

start_server "$work/x.db" sqlite --task-size 0
SQ=$api
sq_result=$(wait_final "$SQ" "$(submit "$SQ")" 40 | result_without_timings)
[ "$pg_result" = "$sq_result" ] || fail "results differ:
postgresql: $pg_result
sqlite:     $sq_result"
echo "results equal apart from CPU times: τ on the areas $(echo "$pg_result" |
  python3 -c 'import json,sys; print(json.load(sys.stdin)["speed_ladder"]["areas"])' | head -c 200)"
echo "PASS"
