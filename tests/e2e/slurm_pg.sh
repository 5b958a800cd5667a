#!/usr/bin/env bash
# Workers on Slurm (deploy/slurm/, docs/operations.md "Slurm workers"): a one-node Slurm
# cluster from Debian's slurm-wlm and munge started inside the test (slurm_cluster.sh),
# the shared PostgreSQL test cluster (CTest fixture pg), a server that only serves.
#  1. The time limit: one array task of deploy/slurm/rewardaudit-workers.sbatch with a
#     3-minute limit and --signal=B:TERM@90 claims a `fault` job in mode gate (it runs
#     until the test creates its gate file, docs/service.md "Testing"). Slurm's early
#     SIGTERM starts the drain while the job provably runs; the job finishes, the worker
#     exits 0 and Slurm records the task COMPLETED, not TIMEOUT.
#  2. The array: `sbatch --array=0-1` of the script, both workers listed in /v1/workers,
#     then a rank job of the five paper rewards split into tasks: it succeeds, both array
#     tasks ran tasks of it, and its result equals, apart from timings, the one
#     `serve --db x.db --task-size 0` gives (SQLite, the job whole in one process).
#  3. `scancel` of the array: both workers drain (their log says so), leave /v1/workers and
#     stop; the array leaves the queue.
#  4. `scancel --batch --signal=TERM` of one more array task: its worker drains and the
#     task ends COMPLETED.
# Every wait observes an event, with a deadline. Exit 77 (skipped) without slurm-wlm and
# munge, or without root, or without the PostgreSQL cluster.
set -euo pipefail
src=${1:?source dir}
ra=${2:?rewardaudit binary}
state=${3:?pg fixture state dir}
logs=${4:?dir for the Slurm daemons logs}
# The jobs run in another directory: absolute paths only.
ra=$(realpath "$ra")
src=$(realpath "$src")
mkdir -p "$logs"
logs=$(realpath "$logs")
. "$src/tests/e2e/pg_e2e.sh"
. "$src/tests/e2e/slurm_cluster.sh"
e2e_init slurm
if reason=$(slurm_skip_reason); then echo "skipped: $reason"; exit 77; fi
fixture_database "$state" "slurm$$"
script=$src/deploy/slurm/rewardaudit-workers.sbatch

# The reference: the same rank job on the SQLite default, whole in one process; it runs
# while the Slurm part below waits on its events. K and the fixed budget keep each one-episode
# task long enough (tens of ms) for both array workers to claim some: with the adaptive
# default one worker finished all 40 tasks before the other's first claim.
submit_rank() {  # submit_rank API: the paper rewards' rank job; prints its id
  local api=$1 ids
  ids=$(paper_rewards "$api" 5)
  curl -sS --fail-with-body "$api/v1/jobs" -H 'Content-Type: application/json' -d "{
    \"kind\": \"rank\", \"rewards\": [$ids], \"tracks\": {\"seed\": 5, \"count\": 8},
    \"mcts\": {\"iterations\": 200, \"depth\": 15, \"decision_budget\": \"fixed\"}, \"env\": {\"max_steps\": 300}}" | json 'd["id"]'
}
start_server "$work/x.db" sqlite --task-size 0
SQ=$api
SJOB=$(submit_rank "$SQ")

slurm_start "$logs"
echo "slurm: $(sinfo -h -N -o '%N %c CPUs %T')"
start_server "$URL" server --workers 0 --fault-injection
API=$api
workers() { curl -sS "$API/v1/workers" | json "$1"; }
field() { curl -sS "$API/v1/jobs/$1" | json "d[\"$2\"]"; }
slurm_state() { scontrol show job -o "$1" | tr ' ' '\n' | sed -n 's/^JobState=//p' | sort -u | tr '\n' ' ' | sed 's/ $//'; }
export RA_BIN=$ra RA_HEARTBEAT=0.25 RA_LEASE=5

# 1. Drained by Slurm's SIGTERM before the time limit.
GATE=$work/gate
FJOB=$(curl -sS --fail-with-body "$API/v1/jobs" -H 'Content-Type: application/json' \
  -d "{\"kind\": \"fault\", \"mode\": \"gate\", \"path\": \"$GATE\", \"ms\": 0}" | json 'd["id"]')
LIMITED=$(RA_EXIT_WHEN_IDLE=0 slurm_sbatch --array=0 --cpus-per-task=1 --time=3 --signal=B:TERM@90 \
  --chdir="$work" --output="$work/limited-%a.log" "$script" "$URL" -- --fault-injection)
echo "time-limited array $LIMITED"
wait_until 120 "the time-limited worker did not run the gated job" expect_eq running field "$FJOB" state
[ "$(workers 'd["workers"][0]["id"]')" = "slurm-$LIMITED-0" ] || fail "the worker is not listed as slurm-$LIMITED-0"
wait_until 150 "Slurm's early SIGTERM did not start a drain" grep -q "event=worker_draining running=1" "$work/limited-0.log"
[ "$(field "$FJOB" state)" = running ] || fail "the job did not run on while the worker drained"
[ "$(slurm_state "$LIMITED")" = RUNNING ] || fail "the task is $(slurm_state "$LIMITED") while draining"
touch "$GATE"
wait_until 60 "the drained worker's Slurm task did not end" expect_eq COMPLETED slurm_state "$LIMITED"
[ "$(field "$FJOB" state)" = succeeded ] || fail "the gated job is $(field "$FJOB" state) after the drain"
grep -q "event=worker_stop" "$work/limited-0.log" || fail "the worker did not stop cleanly"
! grep -q "event=worker_requeueing" "$work/limited-0.log" || fail "the time limit's own SIGTERM came first"
[ "$(workers 'd["count"]')" = 0 ] || fail "the drained worker is still listed"
# When the early SIGTERM came (Slurm checks time limits periodically: up to a minute early).
python3 - "$work/limited-0.log" <<'PY'
import datetime, re, sys
ts = {}
for line in open(sys.argv[1]):
    m = re.search(r"ts=(\S+) .*event=(worker_start|worker_draining|worker_stop)", line)
    if m: ts.setdefault(m.group(2), datetime.datetime.fromisoformat(m.group(1).replace("Z", "+00:00")))
start = ts["worker_start"]
print("time limit: SIGTERM %.0f s after the start (limit 180 s), worker stopped at %.0f s" % (
    (ts["worker_draining"] - start).total_seconds(), (ts["worker_stop"] - start).total_seconds()))
PY
echo "time limit: SIGTERM ahead of it drained the worker, its job finished, the task COMPLETED"

# 2. The array's workers share a rank job.
ARRAY=$(RA_EXIT_WHEN_IDLE=0 slurm_sbatch --array=0-1 --cpus-per-task=1 --chdir="$work" \
  --output="$work/array-%a.log" "$script" "$URL" -- --task-size 1)
echo "worker array $ARRAY"
wait_until 120 "both array tasks' workers are not listed" expect_eq 2 workers 'd["count"]'
ids=$(workers '" ".join(sorted(w["id"] for w in d["workers"]))')
[ "$ids" = "slurm-$ARRAY-0 slurm-$ARRAY-1" ] || fail "workers listed: $ids"
JOB=$(submit_rank "$API")
echo "rank job $JOB"
final=$(wait_final "$API" "$JOB")
[ "$(echo "$final" | json 'd["state"]')" = succeeded ] || fail "job ended $(echo "$final" | json 'd["state"], d["error"]')"
for a in 0 1; do
  n=$(grep -c "event=task_end job=$JOB " "$work/array-$a.log" || true)
  [ "${n:-0}" -gt 0 ] || fail "array task $a ran no task of the job"
  echo "array task $a ran $n tasks"
done
pg_result=$(echo "$final" | result_without_timings)
sq_result=$(wait_final "$SQ" "$SJOB" | result_without_timings)
[ "$pg_result" = "$sq_result" ] || fail "results differ:
slurm workers: $pg_result
one process:   $sq_result"
echo "results equal apart from timings"

# 3. scancel: one SIGTERM each, a drain.
scancel "$ARRAY"
wait_until 60 "the cancelled workers are still listed" expect_eq 0 workers 'd["count"]'
left_queue() { [ -z "$(squeue -h -j "$ARRAY" -o %i)" ] || { squeue -h -j "$ARRAY"; return 1; }; }
wait_until 60 "the cancelled array did not leave the queue" left_queue
for a in 0 1; do
  grep -q "event=worker_draining" "$work/array-$a.log" || fail "array task $a did not drain"
  grep -q "event=worker_stop" "$work/array-$a.log" || fail "array task $a did not stop cleanly"
  ! grep -q "event=worker_requeueing" "$work/array-$a.log" || fail "array task $a got SIGTERM twice"
done
echo "scancel: both workers drained and exited"

# 4. `scancel --batch --signal=TERM`: the worker (the batch shell) alone gets one SIGTERM,
# drains, and the task ends COMPLETED on its own.
ONE=$(RA_EXIT_WHEN_IDLE=0 slurm_sbatch --array=0 --cpus-per-task=1 --chdir="$work" \
  --output="$work/one-%a.log" "$script" "$URL")
wait_until 120 "the single worker is not listed" expect_eq "slurm-$ONE-0" workers '" ".join(w["id"] for w in d["workers"])'
scancel --batch --signal=TERM "$ONE"
wait_until 60 "the signalled task did not end COMPLETED" expect_eq COMPLETED slurm_state "$ONE"
grep -q "event=worker_draining" "$work/one-0.log" || fail "the signalled worker did not drain"
[ "$(workers 'd["count"]')" = 0 ] || fail "the drained worker is still listed"
echo "scancel --batch --signal=TERM: the worker drained, the task COMPLETED"
echo "PASS"
