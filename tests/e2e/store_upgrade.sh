#!/usr/bin/env bash
# Upgrades (docs/operations.md, "Upgrades"): each committed fixture store of an older
# schema version (tests/fixtures/store/schema-vN.db, one per released version) opens with
# this build, migrates to the current version and serves its jobs as the fixture of the
# current version does: the job list, each job's JSON, its artifacts byte for byte, the
# gate's verdict and the model's answers. A version without its fixture fails the test.
# `migrate` refuses an older source unless told to upgrade it.
# Usage: store_upgrade.sh SOURCE_DIR BINARY
set -euo pipefail
src=${1:?source dir}
ra=${2:?rewardaudit binary}
. "$src/tests/e2e/pg_e2e.sh"
e2e_init upgrade
fixtures=$src/tests/fixtures/store
fetch() { curl -sS --fail-with-body "$1$2"; }

start_server "$work/fresh.db" fresh --workers 1
latest=$(fetch "$api" /healthz | json 'd["store"]["schema_version"]')
kill -TERM "${pids[-1]}"
wait "${pids[-1]}" || fail "the server on a fresh store did not stop cleanly"
for ((v = 1; v <= latest; v++)); do
  [ -f "$fixtures/schema-v$v.db" ] ||
    fail "no fixture for schema version $v: run tests/fixtures/store/make-fixtures.sh BUILD_DIR (tests/fixtures/store/README.md)"
done

# snapshot API DIR: what a client sees of every job, one file each.
snapshot() {
  local api=$1 dir=$2 job name kind
  mkdir -p "$dir"
  fetch "$api" "/v1/jobs?limit=100" > "$dir/list.json"
  fetch "$api" "/v1/rewards" > "$dir/rewards.json"
  for job in $(json '" ".join(j["id"] for j in d["jobs"])' < "$dir/list.json"); do
    fetch "$api" "/v1/jobs/$job" > "$dir/$job.json"
    fetch "$api" "/v1/jobs/$job/artifacts" > "$dir/$job.artifacts.json"
    for name in $(json '" ".join(a["name"] for a in d["artifacts"])' < "$dir/$job.artifacts.json"); do
      fetch "$api" "/v1/jobs/$job/artifacts/$name" > "$dir/$job.$name"
    done
    kind=$(json 'd["kind"]' < "$dir/$job.json")
    [ "$kind" != gate ] || fetch "$api" "/v1/jobs/$job/verdict" > "$dir/$job.verdict.json"
    [ "$kind" != train ] || curl -sS --fail-with-body "$api/v1/models/$job/act" -H 'Content-Type: application/json' \
      -d '{"obs": [0.1, -0.2, 0.3, 0, 1, 0.5, -0.5, 0.25, 0, 0.9]}' > "$dir/$job.act.json"
  done
}

for ((v = latest; v >= 1; v--)); do
  cp "$fixtures/schema-v$v.db" "$work/v$v.db"
  before=$(sqlite3 "$work/v$v.db" "SELECT MAX(version) FROM schema_migrations")
  [ "$before" = "$v" ] || fail "schema-v$v.db is at schema version $before"
  start_server "$work/v$v.db" "v$v" --workers 1
  [ "$(fetch "$api" /healthz | json 'd["store"]["schema_version"]')" = "$latest" ] || fail "v$v: not migrated to $latest"
  snapshot "$api" "$work/served.v$v"
  kill -TERM "${pids[-1]}"
  wait "${pids[-1]}" || fail "the server on schema-v$v.db did not stop cleanly"
  after=$(sqlite3 "$work/v$v.db" "SELECT MAX(version) FROM schema_migrations")
  [ "$after" = "$latest" ] || fail "v$v: the store file is at schema version $after after serving"
  if [ "$v" = "$latest" ]; then
    # What the fixture holds: a rank, a gate and a train job, finished, with their files.
    kinds=$(json '" ".join(sorted(j["kind"] + ":" + j["state"] for j in d["jobs"]))' < "$work/served.v$v/list.json")
    [ "$kinds" = "gate:succeeded rank:succeeded train:succeeded" ] || fail "the fixture's jobs: $kinds"
    ls "$work/served.v$v"/*.ranking.csv > /dev/null 2>&1 || fail "the fixture's rank job serves no ranking.csv"
    grep -q '"q"' "$work/served.v$v"/*.act.json || fail "the fixture's model does not answer"
  else
    diff -r "$work/served.v$latest" "$work/served.v$v" > "$work/diff.v$v.log" ||
      fail "schema-v$v.db, upgraded, serves its jobs differently from schema-v$latest.db"
  fi
  echo "schema-v$v.db: opened, migrated to $latest, $(ls "$work/served.v$v" | wc -l) responses as expected"
done

# migrate leaves an older source as it is unless told to upgrade it.
if [ "$latest" -gt 1 ]; then
  cp "$fixtures/schema-v1.db" "$work/old.db"
  rc=0
  "$ra" migrate --from "$work/old.db" --to "$work/moved.db" > "$work/outdated.log" 2>&1 || rc=$?
  [ "$rc" = 2 ] && grep -q source_outdated "$work/outdated.log" || fail "migrate from schema v1: exit $rc $(cat "$work/outdated.log")"
  "$ra" migrate --from "$work/old.db" --to "$work/moved.db" --upgrade-source > "$work/upgraded.log" 2>&1 ||
    fail "migrate --upgrade-source: $(cat "$work/upgraded.log")"
  grep -q "check: ok" "$work/upgraded.log" || fail "migrate --upgrade-source: $(cat "$work/upgraded.log")"
  echo "migrate: refused the v1 store, copied it with --upgrade-source"
fi
echo "PASS"
