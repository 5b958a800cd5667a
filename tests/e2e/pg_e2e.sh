# Sourced by the PostgreSQL end-to-end scripts (scale_out_pg.sh, worker_drain_pg.sh,
# study_tasks_pg.sh): the scratch directory and process list cleaned up at exit, the
# database they run on, a server started on a free port, polling a job to its end, and a
# job's result without its timings. Needs $src (the source dir) and $ra (the binary).
. "$src/tests/e2e/free_port.sh"

# e2e_init NAME: $work, a fresh scratch dir; $pids, processes SIGKILLed (and reaped) at
# exit; commands appended to $on_exit run at exit too (before $work goes) — on every exit
# path: a failed check, an error under set -e, SIGTERM/SIGINT (CTest's timeout).
e2e_init() {
  work=$(mktemp -d "/tmp/ra-$1.XXXXXX")
  pids=()
  on_exit=()
  trap e2e_cleanup EXIT
  trap 'exit 143' TERM
  trap 'exit 130' INT
}
e2e_cleanup() {
  local p c
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  for c in "${on_exit[@]}"; do eval "$c" >/dev/null 2>&1 || true; done
  rm -rf "$work"
}

fail() { echo "FAIL: $*" >&2; for f in "$work"/*.log; do echo "--- $f" >&2; tail -25 "$f" >&2; done; exit 1; }
json() { python3 -c "import json,sys; d=json.load(sys.stdin); print(eval(sys.argv[1]))" "$1"; }

# wait_until SECONDS WHAT CMD...: runs CMD every 50 ms until it succeeds. Past the deadline
# it fails with WHAT and CMD's last output (what the test saw). The deadline only bounds a
# failure: nothing is decided on time, only on the event CMD observes.
# CMD exiting 2 means the event can no longer happen: it fails at once.
wait_until() {
  local secs=$1 what=$2 out="" rc
  shift 2
  local deadline=$(( ${EPOCHREALTIME/./} + secs * 1000000 ))
  while :; do
    out=$("$@" 2>&1) && return 0
    rc=$?
    [ "$rc" != 2 ] || fail "$what (saw: ${out:-nothing})"
    [ "${EPOCHREALTIME/./}" -lt "$deadline" ] || fail "$what: not within $secs s (last seen: ${out:-nothing})"
    sleep 0.05
  done
}
# expect_eq WANT CMD...: CMD prints WANT (for wait_until: prints what it saw otherwise).
expect_eq() {
  local want=$1 got
  shift
  got=$("$@") || true
  echo "$got"
  [ "$got" = "$want" ]
}
# hold_flags MARKER ON N: the worker flags of the test-only fault point (docs/service.md,
# "Testing"): at its N-th claim selected by ON the worker writes MARKER and holds the
# claim (lease never renewed, work never done) until it is killed.
hold_flags() { echo "--fault-injection --fault-hold-on $2 --fault-hold-after-claims $3 --fault-marker $1"; }
# marker_field MARKER KEY: a key=value of a hold marker (pid, worker, job, task, type, …).
marker_field() { tr ' ' '\n' < "$1" | sed -n "s/^$2=//p"; }
# wait_holder MARKER [SECONDS] [API JOB]: waits for MARKER (failing at once if JOB ends
# first); sets $holder to the pid written there.
wait_holder() {
  wait_until "${2:-120}" "no worker held a claim (marker $1)" held_or_running "$1" "${3:-}" "${4:-}"
  holder=$(marker_field "$1" pid)
  echo "holding: $(cat "$1")"
}
held_or_running() {
  [ ! -s "$1" ] || return 0
  [ -n "$2" ] || return 1
  local state
  state=$(curl -sS "$2/v1/jobs/$3" | json 'd["state"]')
  echo "job $3 is $state"
  case $state in queued|running) return 1 ;; *) return 2 ;; esac
}
# kill_reap PID: SIGKILL a child of this script and reap it.
kill_reap() {
  kill -9 "$1"
  wait "$1" 2>/dev/null || true
}
# gone PID: true once PID has exited (a zombie counts); else prints its state.
gone() {
  [ -e "/proc/$1" ] || return 0
  local stat
  stat=$(cut -d' ' -f3 "/proc/$1/stat" 2>/dev/null) || return 0
  [ "$stat" = Z ] && return 0
  echo "pid $1 still running (state $stat)"
  return 1
}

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
  wait_until 60 "server on $db did not start" curl -sf "$api/healthz"
}

# paper_rewards API N: registers reward/specs/paper_r1…rN.rwd; prints their ids as a JSON
# list's items ("id1","id2",…).
paper_rewards() {
  local ids="" r id
  for r in $(seq "$2"); do
    id=$(curl -sS --fail-with-body -H 'Content-Type: text/plain' --data-binary "@$src/reward/specs/paper_r$r.rwd" \
      "$1/v1/rewards?name=paper_r$r" | json 'd["id"]')
    ids="$ids${ids:+,}\"$id\""
  done
  echo "$ids"
}

# wait_final API ID [POLLS]: the job's JSON once final (POLLS long polls of 30 s, default 20).
# The time the last poll answered (epoch seconds) goes to $work/answered_at.
wait_final() {
  local body=""
  for _ in $(seq "${3:-20}"); do
    body=$(curl -sS "$1/v1/jobs/$2?wait=30")
    echo "$EPOCHREALTIME" > "$work/answered_at"
    case $(echo "$body" | json 'd["state"]') in succeeded|failed|cancelled) echo "$body"; return 0 ;; esac
  done
  fail "job $2 never finished (last seen: $(echo "$body" | head -c 400))"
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
