#!/usr/bin/env bash
# `rewardaudit backup` of a live store and `rewardaudit restore` (docs/operations.md,
# "Backup and restore"), on the SQLite default or a PostgreSQL database of the fixture
# cluster. A server runs a rank job and a train job to their end, then a larger rank job;
# while that one runs (and writes its progress), the store is backed up. The backup is
# restored into a new store (restore first refuses the live server's store, and an
# existing one without --force); a server on the restored store serves every job as the
# live one does: the finished ones byte for byte (job JSON, artifact list and every
# artifact), the one that was running at the backup (run again there) with the same result
# and artifacts apart from timings. The running job is held at the test-only fault point
# (docs/service.md, "Testing"): the live server is restarted with its worker holding the
# job's second task claim, so the job is provably unfinished while the backup is taken,
# whatever the machine's speed; killing the holder lets the live server finish it.
# Every wait observes an event, with a deadline.
# Usage: backup_restore.sh SOURCE_DIR BINARY sqlite|postgresql [PG_FIXTURE_STATE]
# Exit 77 (skipped) for postgresql when the fixture has no cluster.
set -euo pipefail
src=${1:?source dir}
ra=${2:?rewardaudit binary}
backend=${3:?sqlite or postgresql}
. "$src/tests/e2e/pg_e2e.sh"
e2e_init "backup-$backend"

if [ "$backend" = postgresql ]; then
  fixture_database "${4:?fixture state}" ra_backup_live
  LIVE=$URL
  fixture_database "$4" ra_backup_restored
  RESTORED=$URL
  fixture_database "$4" ra_backup_other
  OTHER=$URL
else
  LIVE=$work/live.db
  RESTORED=$work/restored.db
  OTHER=$work/other.db
fi

submit() {  # submit API JSON: prints the new job's id
  curl -sS --fail-with-body "$1/v1/jobs" -H 'Content-Type: application/json' -d "$2" | json 'd["id"]'
}

start_server "$LIVE" live
LIVE_API=$api
live_pid=${pids[-1]}
ids=$(paper_rewards "$LIVE_API" 3)
RANK=$(submit "$LIVE_API" "{\"kind\": \"rank\", \"rewards\": [$ids], \"tracks\": {\"seed\": 0, \"count\": 3},
  \"mcts\": {\"iterations\": 20, \"depth\": 20}, \"env\": {\"max_steps\": 150}}")
[ "$(wait_final "$LIVE_API" "$RANK" | json 'd["state"]')" = succeeded ] || fail "rank job $RANK did not succeed"
TRAIN=$(submit "$LIVE_API" "{\"kind\": \"train\", \"from_job\": \"$RANK\",
  \"dqn\": {\"steps\": 2000, \"learning_starts\": 200}, \"tracks\": {\"seed\": 0, \"count\": 2}, \"env\": {\"max_steps\": 150}}")
[ "$(wait_final "$LIVE_API" "$TRAIN" | json 'd["state"]')" = succeeded ] || fail "train job $TRAIN did not succeed"

# The job running while the backup is taken. The live server restarts on its store with its
# worker holding at its second task claim: BUSY's first task (of two) runs, the second is
# held, so BUSY stays running (its coordinator renews the job's lease) until the holder dies.
kill -TERM "$live_pid"
wait "$live_pid" || fail "the live server did not stop cleanly"
marker=$work/hold
# shellcheck disable=SC2046
start_server "$LIVE" live --workers 1 $(hold_flags "$marker" task 2)
LIVE_API=$api
BUSY=$(submit "$LIVE_API" "{\"kind\": \"rank\", \"rewards\": [$ids], \"tracks\": {\"seed\": 5, \"count\": 3},
  \"mcts\": {\"iterations\": 20, \"depth\": 20}, \"env\": {\"max_steps\": 150}}")
wait_holder "$marker" 120 "$LIVE_API" "$BUSY"
[ "$(marker_field "$marker" job)" = "$BUSY" ] || fail "the holder held another job's task"
[ "$(curl -sS "$LIVE_API/v1/jobs/$BUSY" | json 'd["state"]')" = running ] || fail "job $BUSY is not running while held"

"$ra" backup --db "$LIVE" "$work/store.backup" > "$work/backup.log" 2>&1 || fail "backup failed: $(cat "$work/backup.log")"
echo "backup taken: $(stat -c %s "$work/store.backup") bytes"
if [ "$backend" = postgresql ]; then
  backed_up_state=$(pg_restore --data-only --table=jobs -f - "$work/store.backup" | grep -F "$BUSY" | grep -oE $'\t(queued|running|succeeded|failed|cancelled)\t' | tr -d '\t')
else
  backed_up_state=$(sqlite3 "$work/store.backup" "SELECT state FROM jobs WHERE id = '$BUSY'")
fi
[ "$backed_up_state" = running ] || fail "the backup holds job $BUSY as '$backed_up_state', not running"
rc=0
"$ra" backup --db "$LIVE" "$work/store.backup" > "$work/again.log" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q backup_exists "$work/again.log" || fail "backup over an existing file: exit $rc $(cat "$work/again.log")"

# Refusals: the live server's store; an existing store without --force.
rc=0
"$ra" restore "$work/store.backup" --db "$LIVE" > "$work/refused.log" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q store_locked "$work/refused.log" || fail "restore into the live store: exit $rc $(cat "$work/refused.log")"
start_server "$OTHER" other
curl -sS -o /dev/null --fail-with-body -H 'Content-Type: text/plain' --data-binary "@$src/reward/specs/paper_r1.rwd" \
  "$api/v1/rewards?name=other"
kill -TERM "${pids[-1]}"
wait "${pids[-1]}" || fail "the other server did not stop cleanly"
if [ "$backend" = postgresql ]; then
  # The server's backends end just after it closed their connections.
  sessions() { expect_eq 0 "$bin/psql" -X -A -t "$OTHER" -c "SELECT count(*) FROM pg_stat_activity WHERE datname = current_database() AND pid <> pg_backend_pid()"; }
  wait_until 30 "the stopped server's sessions did not end" sessions
fi
rc=0
"$ra" restore "$work/store.backup" --db "$OTHER" > "$work/exists.log" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q store_exists "$work/exists.log" || fail "restore over a store without --force: exit $rc $(cat "$work/exists.log")"
"$ra" restore "$work/store.backup" --db "$OTHER" --force > "$work/forced.log" 2>&1 || fail "restore --force: $(cat "$work/forced.log")"

"$ra" restore "$work/store.backup" --db "$RESTORED" > "$work/restore.log" 2>&1 || fail "restore: $(cat "$work/restore.log")"
cat "$work/restore.log"
start_server "$RESTORED" restored
RESTORED_API=$api
# The live server's supervisor restarts the killed worker, which claims BUSY again (its
# first task kept) and finishes it.
kill -9 "$holder"
wait_until 30 "the holding worker (pid $holder) did not die" gone "$holder"
wait_final "$RESTORED_API" "$BUSY" > /dev/null
wait_final "$LIVE_API" "$BUSY" > /dev/null

fetch() {  # fetch API PATH: the body, failing on an HTTP error
  curl -sS --fail-with-body "$1$2"
}
# Job ids, in both stores, and the same.
list() { fetch "$1" "/v1/jobs?limit=100" | json 'sorted(j["id"] for j in d["jobs"])'; }
[ "$(list "$LIVE_API")" = "$(list "$RESTORED_API")" ] || fail "job lists differ: $(list "$LIVE_API") vs $(list "$RESTORED_API")"
artifact_names() { fetch "$1" "/v1/jobs/$2/artifacts" | json 'sorted(a["name"] for a in d["artifacts"])'; }
for job in $RANK $TRAIN; do
  [ "$(fetch "$LIVE_API" "/v1/jobs/$job")" = "$(fetch "$RESTORED_API" "/v1/jobs/$job")" ] || fail "job $job differs"
  [ "$(fetch "$LIVE_API" "/v1/jobs/$job/artifacts")" = "$(fetch "$RESTORED_API" "/v1/jobs/$job/artifacts")" ] ||
    fail "artifact list of $job differs"
  for name in $(artifact_names "$LIVE_API" "$job" | tr -d "[]',"); do
    cmp <(fetch "$LIVE_API" "/v1/jobs/$job/artifacts/$name") <(fetch "$RESTORED_API" "/v1/jobs/$job/artifacts/$name") ||
      fail "artifact $name of $job differs"
  done
  echo "job $job: served identically ($(artifact_names "$LIVE_API" "$job"))"
done
[ "$(fetch "$LIVE_API" "/v1/jobs/$BUSY" | result_without_timings)" = \
  "$(fetch "$RESTORED_API" "/v1/jobs/$BUSY" | result_without_timings)" ] || fail "the result of $BUSY differs"
[ "$(artifact_names "$LIVE_API" "$BUSY")" = "$(artifact_names "$RESTORED_API" "$BUSY")" ] || fail "artifacts of $BUSY differ"
fetch "$LIVE_API" "/v1/jobs/$BUSY/artifacts/ranking.csv" > "$work/live.csv"
fetch "$RESTORED_API" "/v1/jobs/$BUSY/artifacts/ranking.csv" > "$work/restored.csv"
cmp "$work/live.csv" "$work/restored.csv" || fail "ranking.csv of $BUSY differs"
echo "job $BUSY (running at the backup): the same result and ranking after its run on the restored store"
echo "PASS"
