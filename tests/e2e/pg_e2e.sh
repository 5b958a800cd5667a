# Sourced by the PostgreSQL end-to-end scripts (scale_out_pg.sh, worker_drain_pg.sh,
# study_tasks_pg.sh): the scratch directory and process list cleaned up at exit, the
# database they run on, a server started on a free port, polling a job to its end, and a
# job's result without its timings. Needs $src (the source dir) and $ra (the binary).
. "$src/tests/e2e/free_port.sh"

# e2e_init NAME: $work, a fresh scratch dir; $pids, processes SIGKILLed at exit; commands
# appended to $on_exit run at exit too (before $work goes).
e2e_init() {
  work=$(mktemp -d "/tmp/ra-$1.XXXXXX")
  pids=()
  on_exit=()
  trap e2e_cleanup EXIT
}
e2e_cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  for c in "${on_exit[@]}"; do eval "$c" >/dev/null 2>&1 || true; done
  rm -rf "$work"
}

fail() { echo "FAIL: $*" >&2; for f in "$work"/*.log; do echo "--- $f" >&2; tail -15 "$f" >&2; done; exit 1; }
json() { python3 -c "import json,sys; d=json.load(sys.stdin); print(eval(sys.argv[1]))" "$1"; }

# fixture_database STATE NAME: a new database NAME on the shared cluster of the CTest
# fixture `pg` (state dir STATE), dropped at exit; sets $URL and $bin (the server's
# binaries). Exits 77 (skipped) when the fixture has no cluster.
fixture_database() {
  local state=$1 name=$2
  if [ ! -f "$state/url" ]; then echo "skipped: $(cat "$state/unavailable" 2>/dev/null || echo no cluster)"; exit 77; fi
  local cluster
  cluster=$(cat "$state/url")
  . "$state/cluster.env"
  "$bin/psql" -X -q "${cluster%/*}/postgres" -c "CREATE DATABASE $name" >/dev/null
  on_exit+=("\"$bin/psql\" -X -q \"${cluster%/*}/postgres\" -c \"DROP DATABASE IF EXISTS $name WITH (FORCE)\"")
  URL=${cluster%/*}/$name
}

# start_server DB LOGNAME EXTRA... : starts a server (short lease and heartbeat), sets $api
# once it answers. (Not in a $(…) subshell: its pid must reach $pids.)
start_server() {
  local db=$1 log=$2 port
  shift 2
  port=$(free_port)
  "$ra" serve --db "$db" --port "$port" --lease 2 --heartbeat 0.25 --log-level info "$@" >"$work/$log.log" 2>&1 &
  pids+=($!)
  api="http://127.0.0.1:$port"
  for _ in $(seq 150); do
    curl -sf "$api/healthz" >/dev/null 2>&1 && return 0
    sleep 0.1
  done
  fail "server on $db did not start"
}

# wait_final API ID [POLLS]: the job's JSON once final (POLLS long polls of 30 s, default 20).
wait_final() {
  for _ in $(seq "${3:-20}"); do
    local body
    body=$(curl -sS "$1/v1/jobs/$2?wait=30")
    case $(echo "$body" | json 'd["state"]') in succeeded|failed|cancelled) echo "$body"; return 0 ;; esac
  done
  fail "job $2 never finished"
}

# The job JSON on stdin → its whole result without timings (wall and CPU seconds,
# rates), anywhere in it, as sorted JSON text.
result_without_timings() {
  python3 -c '
import json, sys
drop = ("wall_s", "cpu_s", "seconds", "episodes_per_s", "steps_per_s")
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if not any(k.endswith(s) for s in drop)}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v
print(json.dumps(strip(json.load(sys.stdin)["result"]), sort_keys=True))'
}
