#!/usr/bin/env bash
# Scale-out figures (docs/scale-out.md), on a throw-away PostgreSQL cluster:
#  1. throughput: the same batch of rank jobs (five paper rewards, distinct seeds) run by
#     1 and then by 2 `rewardaudit worker` processes (one job thread each); prints the wall
#     time, jobs/s, the CPU seconds the jobs report and the ratio 2-vs-1;
#  2. queue claim rate: bench_claims with 64 concurrent claimers (tasks/s, p99 latency).
#
#   bench/scale_out.sh [BINARY] [JOBS] [CLAIMERS] [TASKS]
#   defaults:           build/rewardaudit  4  64  20000
# Set RA_PG_FSYNC=on for a durable cluster (the default here, unlike the tests);
# RA_BENCH_TRACKS tracks per job (10); RA_BENCH_TASK_SIZE episodes per task (5; 0 = each
# job whole on one worker, the pre-task behaviour); RA_BENCH_KIND=study times study jobs
# instead (the five paper rewards, 2 speeds, 2 training seeds: 30 DQN agents of 10–20 k
# steps, each a task, beside the MCTS ladders' episode tasks).
# Only the throughput part: RA_BENCH_CLAIMS=0. RA_BENCH_LOGS=DIR keeps the server's and
# workers' logs there (bench/scale_out_timeline.py reads them).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
ra=${1:-$root/build/rewardaudit}
jobs=${2:-4}
claimers=${3:-64}
tasks=${4:-20000}
tracks=${RA_BENCH_TRACKS:-10}
task_size=${RA_BENCH_TASK_SIZE:-5}
kind=${RA_BENCH_KIND:-rank}
export RA_PG_FSYNC=${RA_PG_FSYNC:-on}
. "$root/tests/e2e/free_port.sh"
work=$(mktemp -d /tmp/ra-bench.XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  if [ -n "${RA_BENCH_LOGS:-}" ]; then mkdir -p "$RA_BENCH_LOGS" && cp "$work"/*.log "$RA_BENCH_LOGS"/ 2>/dev/null || true; fi
  bash "$root/tests/pg/pg_cluster.sh" stop "$work/pg" || true
  rm -rf "$work"
}
trap cleanup EXIT
bash "$root/tests/pg/pg_cluster.sh" start "$work/pg"
[ -f "$work/pg/url" ] || { echo "no PostgreSQL: $(cat "$work/pg/unavailable")"; exit 1; }
base=$(cat "$work/pg/url")
admin=${base%/*}/postgres
# Outside the timed part only: an interpreter start costs 0.1-0.5 s of CPU here.
json() { python3 -c "import json,sys; d=json.load(sys.stdin); print(eval(sys.argv[1]))" "$1"; }
psql_bin=$(. "$work/pg/cluster.env"; echo "$bin/psql")

# run_batch N: writes "wall_s cpu_s" of $jobs rank jobs on N workers to $work/batchN.
run_batch() {
  local n=$1 db="bench_w$1"
  "$psql_bin" -X -q "$admin" -c "CREATE DATABASE $db" >/dev/null
  local url=${base%/*}/$db port
  port=$(free_port)
  "$ra" serve --db "$url" --workers 0 --port "$port" --log-level warn >"$work/serve$n.log" 2>&1 &
  local server=$!
  pids+=($server)
  until curl -sf "http://127.0.0.1:$port/healthz" >/dev/null 2>&1; do sleep 0.1; done
  local api="http://127.0.0.1:$port" ids=""
  for r in 1 2 3 4 5; do
    ids="$ids${ids:+,}\"$(curl -sS -H 'Content-Type: text/plain' --data-binary "@$root/reward/specs/paper_r$r.rwd" \
      "$api/v1/rewards?name=paper_r$r" | json 'd["id"]')\""
  done
  local list=()
  for j in $(seq "$jobs"); do
    local body
    if [ "$kind" = study ]; then
      body="{\"kind\": \"study\", \"rewards\": [$ids], \"study\": {
        \"speed_ladder\": {\"axis\": \"speed\", \"levels\": [10, 30]},
        \"budget_ladder\": {\"axis\": \"iterations\", \"levels\": [5, 20]},
        \"dqn_checkpoints\": [10000, 20000], \"dqn_steps\": 20000, \"train_seeds\": 2,
        \"tracks\": {\"seed\": $((j * 100)), \"count\": $tracks}, \"iterations\": 20, \"max_steps\": 300,
        \"bootstrap\": 200}}"
    else
      body="{\"kind\": \"rank\", \"rewards\": [$ids], \"tracks\": {\"seed\": $((j * 100)), \"count\": $tracks},
        \"mcts\": {\"iterations\": 200, \"depth\": 25}, \"env\": {\"max_steps\": 300}, \"references\": false}"
    fi
    list+=("$(curl -sS "$api/v1/jobs" -H 'Content-Type: application/json' -d "$body" | json 'd["id"]')")
  done
  local job_cpu=candidate_cpu_s start end cpu workers=()
  [ "$kind" = study ] && job_cpu=compute.total_cpu_s
  # One waiter for the batch, set up before the clock starts (bench/wait_jobs.py).
  python3 "$here/wait_jobs.py" "$api" "$work/waiter$n.ready" "$job_cpu" "${list[@]}" >"$work/waiter$n.out" &
  local waiter=$!
  pids+=($waiter)
  until [ -f "$work/waiter$n.ready" ]; do sleep 0.05; done
  start=$(date +%s.%N)
  for w in $(seq "$n"); do
    "$ra" worker --db "$url" --worker-id "bench-$w" --job-threads 1 --task-size "$task_size" --log-level info >"$work/worker$n-$w.log" 2>&1 &
    workers+=($!)
    pids+=($!)
  done
  wait "$waiter" || { echo "a job of batch $n did not succeed" >&2; exit 1; }
  read -r end cpu < "$work/waiter$n.out"
  echo "start $start end $end" >> "$work/marks$n.log"
  # The worker processes' own CPU (user + system, clock ticks), the store's share included.
  local ticks=0
  for w in "${workers[@]}"; do ticks=$((ticks + $(awk '{print $14 + $15}' "/proc/$w/stat"))); done
  for w in "${workers[@]}"; do kill -TERM "$w"; done
  kill -TERM "$server"
  grep -h "event=job_end" "$work"/worker"$n"-*.log | sed "s/^.*event=job_end/  job_end/" >&2 || true
  python3 -c "print(f'{$end - $start:.2f} {$cpu:.2f} {$ticks / $(getconf CLK_TCK):.2f}')" > "$work/batch$n"
}

echo "kind=$kind jobs=$jobs tracks=$tracks task_size=$task_size; load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
run_batch 1
run_batch 2
read -r wall1 cpu1 proc1 < "$work/batch1"
read -r wall2 cpu2 proc2 < "$work/batch2"
python3 - "$jobs" "$wall1" "$cpu1" "$proc1" "$wall2" "$cpu2" "$proc2" <<'PY'
import sys
jobs, w1, c1, p1, w2, c2, p2 = int(sys.argv[1]), *map(float, sys.argv[2:])
print(f"throughput 1 worker : {jobs} jobs in {w1:.2f} s wall = {jobs / w1:.3f} jobs/s, {c1:.2f} CPU-s in the jobs,"
      f" {p1:.2f} CPU-s in the worker process")
print(f"throughput 2 workers: {jobs} jobs in {w2:.2f} s wall = {jobs / w2:.3f} jobs/s, {c2:.2f} CPU-s in the jobs,"
      f" {p2:.2f} CPU-s in the worker processes")
print(f"ratio 2 vs 1 workers: {w1 / w2:.2f}x")
PY
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
[ "${RA_BENCH_CLAIMS:-1}" = 0 ] && exit 0
"$psql_bin" -X -q "$admin" -c "CREATE DATABASE bench_claims" >/dev/null
"$root/build/bench/bench_claims" --db "${base%/*}/bench_claims" --claimers "$claimers" --tasks "$tasks"
"$psql_bin" -X -q "$admin" -c "CREATE DATABASE bench_claims_jobs" >/dev/null
"$root/build/bench/bench_claims" --db "${base%/*}/bench_claims_jobs" --claimers "$claimers" --tasks "$tasks" --mode jobs
