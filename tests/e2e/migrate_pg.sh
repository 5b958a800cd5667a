#!/usr/bin/env bash
# `rewardaudit migrate` (docs/operations.md, "Moving to PostgreSQL") end to end: a SQLite
# server runs rank, train, gate and study jobs to their end and is stopped; its store is
# migrated into a new database of the fixture cluster, and a server there serves every job
# as the SQLite one did (job JSON, artifact list, every artifact, the gate's verdict, the
# model's answers); then back into a new SQLite file, with the same checksums, served alike
# again. A migrate stopped twice by its test-only fault point resumes without duplicates
# and ends with the same checksums; a live store and a filled destination are refused.
# Every wait observes an event, with a deadline.
# Usage: migrate_pg.sh SOURCE_DIR BINARY PG_FIXTURE_STATE  (exit 77: the fixture has no cluster)
set -euo pipefail
src=${1:?source dir}
ra=${2:?rewardaudit binary}
state=${3:?fixture state}
. "$src/tests/e2e/pg_e2e.sh"
e2e_init migrate
fixture_database "$state" "ra_migrate_$$"
PG=$URL
fixture_database "$state" "ra_migrate_resume_$$"
PG_RESUME=$URL

submit() {  # submit API JSON: prints the new job's id
  local body
  body=$(curl -sS "$1/v1/jobs" -H 'Content-Type: application/json' -d "$2")
  echo "$body" | json 'd["id"]' 2>/dev/null || fail "submitting $2 answered $body"
}
fetch() { curl -sS --fail-with-body "$1$2"; }

start_server "$work/source.db" source --workers 2
SRC_API=$api
SRC_PID=${pids[-1]}
rw=()
for r in 1 2 3; do
  rw+=("$(curl -sS --fail-with-body -H 'Content-Type: text/plain' --data-binary "@$src/reward/specs/paper_r$r.rwd" \
    "$SRC_API/v1/rewards?name=paper_r$r" | json 'd["id"]')")
done
ids="\"${rw[0]}\",\"${rw[1]}\",\"${rw[2]}\""
RANK=$(submit "$SRC_API" "{\"kind\": \"rank\", \"rewards\": [$ids], \"tracks\": {\"seed\": 0, \"count\": 3},
  \"mcts\": {\"iterations\": 20, \"depth\": 20}, \"env\": {\"max_steps\": 150}}")
GATE=$(submit "$SRC_API" "{\"kind\": \"gate\", \"candidate\": \"${rw[1]}\", \"baseline\": \"${rw[0]}\",
  \"rules\": {\"not_worse\": {\"level\": 0.95}}, \"tracks\": {\"seed\": 0, \"count\": 3},
  \"mcts\": {\"iterations\": 15, \"depth\": 10}, \"env\": {\"max_steps\": 80}}")
STUDY=$(submit "$SRC_API" '{"kind": "study",
  "rewards": [{"name": "survival", "source": "off_track ? 0 : 1"},
              {"name": "centering", "source": "off_track ? -100 : 1 - abs(d)"}],
  "study": {"speed_ladder": {"axis": "speed", "levels": [10, 20]},
            "budget_ladder": {"axis": "iterations", "levels": [5, 10]},
            "dqn_checkpoints": [1000, 2000], "dqn_steps": 2000, "train_seeds": 2,
            "tracks": {"seed": 7, "count": 2}, "iterations": 10, "max_steps": 60, "bootstrap": 100}}')
[ "$(wait_final "$SRC_API" "$RANK" | json 'd["state"]')" = succeeded ] || fail "rank job $RANK did not succeed"
TRAIN=$(submit "$SRC_API" "{\"kind\": \"train\", \"from_job\": \"$RANK\",
  \"dqn\": {\"steps\": 2000, \"learning_starts\": 200}, \"tracks\": {\"seed\": 0, \"count\": 2}, \"env\": {\"max_steps\": 150}}")
for job in $GATE $STUDY $TRAIN; do
  [ "$(wait_final "$SRC_API" "$job" | json 'd["state"]')" = succeeded ] || fail "job $job did not succeed"
done
JOBS="$RANK $TRAIN $GATE $STUDY"
echo "jobs: rank $RANK, train $TRAIN, gate $GATE, study $STUDY"

# snapshot API DIR: what a client sees of every job, one file each.
snapshot() {
  local api=$1 dir=$2 job name
  mkdir -p "$dir"
  fetch "$api" "/v1/jobs?limit=100" > "$dir/list.json"
  fetch "$api" "/v1/rewards" > "$dir/rewards.json"
  for job in $JOBS; do
    fetch "$api" "/v1/jobs/$job" > "$dir/$job.json"
    fetch "$api" "/v1/jobs/$job/artifacts" > "$dir/$job.artifacts.json"
    for name in $(json '" ".join(a["name"] for a in d["artifacts"])' < "$dir/$job.artifacts.json"); do
      fetch "$api" "/v1/jobs/$job/artifacts/$name" > "$dir/$job.$name"
    done
  done
  fetch "$api" "/v1/jobs/$GATE/verdict" > "$dir/verdict.json"
  curl -sS --fail-with-body "$api/v1/models/$TRAIN/act" -H 'Content-Type: application/json' \
    -d '{"obs": [0.1, -0.2, 0.3, 0, 1, 0.5, -0.5, 0.25, 0, 0.9]}' > "$dir/act.json"
}
snapshot "$SRC_API" "$work/served.sqlite"
[ -s "$work/served.sqlite/$RANK.ranking.csv" ] || fail "the rank job has no ranking.csv"
grep -q '"kind":"model"' "$work/served.sqlite/$TRAIN.artifacts.json" || fail "the train job has no model artifact"
echo "served by SQLite: $(ls "$work/served.sqlite" | wc -l) files"

# Refused while the SQLite server holds its store.
rc=0
"$ra" migrate --from "$work/source.db" --to "$PG" > "$work/locked.log" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q store_locked "$work/locked.log" || fail "migrate of a live store: exit $rc $(cat "$work/locked.log")"
kill -TERM "$SRC_PID"
wait "$SRC_PID" || fail "the SQLite server did not stop cleanly"

"$ra" migrate --from "$work/source.db" --to "$PG" --batch 7 --json > "$work/to_pg.json" 2> "$work/to_pg.log" ||
  fail "migrate to PostgreSQL: $(cat "$work/to_pg.json")"
[ "$(json 'd["ok"]' < "$work/to_pg.json")" = True ] || fail "migrate to PostgreSQL: check failed"
python3 - "$work/to_pg.json" <<'PY' || fail "the report to PostgreSQL is not what was copied"
import json, sys
d = json.load(open(sys.argv[1]))
t = {x["table"]: x for x in d["tables"]}
assert t["jobs"]["destination_rows"] == 4, t["jobs"]
assert t["artifacts"]["destination_rows"] > 4 and t["rewards"]["destination_rows"] >= 3, (t["artifacts"], t["rewards"])
assert not t["workers"]["copied"]
for x in d["tables"]:
    assert x["match"] and (not x["copied"] or x["source_sha256"] == x["destination_sha256"]), x
    print(f'{x["table"]:12} {x["destination_rows"]:6} {x["destination_sha256"][:16]}')
PY

start_server "$PG" pg
PG_PID=${pids[-1]}
snapshot "$api" "$work/served.pg"
diff -r "$work/served.sqlite" "$work/served.pg" > "$work/diff_pg.log" || fail "PostgreSQL serves the jobs differently"
echo "PostgreSQL serves every job identically"

# A filled destination is refused.
rc=0
"$ra" migrate --from "$work/source.db" --to "$PG" > "$work/filled.log" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q 'store_locked\|destination_not_empty' "$work/filled.log" || fail "migrate into a filled store: exit $rc $(cat "$work/filled.log")"
kill -TERM "$PG_PID"
wait "$PG_PID" || fail "the PostgreSQL server did not stop cleanly"
sessions() { expect_eq 0 "$bin/psql" -X -A -t "$PG" -c "SELECT count(*) FROM pg_stat_activity WHERE datname = current_database() AND pid <> pg_backend_pid() AND backend_type = 'client backend'"; }
wait_until 30 "the stopped server's sessions did not end" sessions
rc=0
"$ra" migrate --from "$work/source.db" --to "$PG" > "$work/filled.log" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q destination_not_empty "$work/filled.log" || fail "migrate into a filled store: exit $rc $(cat "$work/filled.log")"

"$ra" migrate --from "$PG" --to "$work/back.db" --json > "$work/back.json" 2> "$work/back.log" ||
  fail "migrate back to SQLite: $(cat "$work/back.json")"
# same_sums A B: each copied table's checksum on A's source side equals B's destination side.
same_sums() {
  python3 - "$1" "$2" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
sa = {x["table"]: (x["source_rows"], x["source_sha256"]) for x in a["tables"] if x["copied"]}
sb = {x["table"]: (x["destination_rows"], x["destination_sha256"]) for x in b["tables"] if x["copied"]}
assert a["ok"] and b["ok"] and sa == sb, (sa, sb)
PY
}
same_sums "$work/to_pg.json" "$work/back.json" || fail "the checksums after the way back differ"
start_server "$work/back.db" back
BACK_PID=${pids[-1]}
snapshot "$api" "$work/served.back"
diff -r "$work/served.sqlite" "$work/served.back" > "$work/diff_back.log" || fail "the store moved back serves the jobs differently"
echo "moved back to SQLite: the same checksums, every job served identically"
kill -TERM "$BACK_PID"
wait "$BACK_PID" || fail "the server on the moved-back store did not stop cleanly"

# Resumption: stopped after 5 batches of one row, then after 9 more, then to the end.
for stop in 5 9; do
  rc=0
  "$ra" migrate --from "$work/source.db" --to "$PG_RESUME" --batch 1 --fault-injection --fault-stop-after-batches $stop \
    > "$work/stop.log" 2>&1 || rc=$?
  [ "$rc" = 1 ] && grep -q fault_stop "$work/stop.log" || fail "the fault point did not stop migrate: exit $rc $(cat "$work/stop.log")"
  echo "stopped: $(cat "$work/stop.log")"
done
# 3 rewards, 4 jobs and 5 job_rewards in 12 batches; the stop falls inside the artifacts.
total=$(json '[t["source_rows"] for t in d["tables"] if t["table"] == "artifacts"][0]' < "$work/to_pg.json")
copied=$("$bin/psql" -X -A -t "$PG_RESUME" -c "SELECT count(*) FROM artifacts")
[ "$copied" -gt 0 ] && [ "$copied" -lt "$total" ] || fail "after two stops $copied artifacts are copied, not part of $total"
"$ra" migrate --from "$work/source.db" --to "$PG_RESUME" --batch 1 --json > "$work/resumed.json" 2> "$work/resumed.log" ||
  fail "the resumed migrate: $(cat "$work/resumed.json" "$work/resumed.log")"
[ "$(json 'd["resumed"]' < "$work/resumed.json")" = True ] || fail "the third run did not resume"
same_sums "$work/to_pg.json" "$work/resumed.json" || fail "the resumed migration's checksums differ"
dups=$("$bin/psql" -X -A -t "$PG_RESUME" -c "SELECT (SELECT count(*) - count(DISTINCT id) FROM jobs)
  + (SELECT count(*) - count(DISTINCT id) FROM artifacts) + (SELECT count(*) - count(DISTINCT (job_id, key)) FROM tasks)")
[ "$dups" = 0 ] || fail "the resumed migration duplicated $dups rows"
progress=$("$bin/psql" -X -A -t "$PG_RESUME" -c "SELECT count(*) FROM pg_tables WHERE tablename = 'migration_progress'")
[ "$progress" = 0 ] || fail "the finished migration left its progress table"
echo "resumed after two stops: the same checksums, no duplicates"
echo "PASS"
