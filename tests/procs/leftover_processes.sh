#!/usr/bin/env bash
# The CTest fixture `procs`' cleanup (tests/CMakeLists.txt): runs after every test that
# starts processes, and fails when one of them survived its test — a server, a worker, a
# PostgreSQL cluster (`postgres -D …/ra-pg.*/data`), a webhook receiver, a Slurm
# cluster's daemons and jobs. Those tests run with RA_TEST_TAG=<build dir> in their
# environment, which every process they start inherits (PostgreSQL too: pg_ctl and
# runuser keep it), so only what this build dir's tests started is looked at, not other
# checkouts' runs on the same machine. Whatever it finds it reports, then stops (a
# cluster's data dir is deleted), so the next run starts clean. Usage: leftover_processes.sh BUILD_DIR
set -uo pipefail
tag="RA_TEST_TAG=${1:?build dir}"
found=()
# One grep over every process's environment (this script and its children carry no tag:
# CTest does not give it one).
for f in $(grep -lzxF "$tag" /proc/[0-9]*/environ 2>/dev/null); do
  pid=${f#/proc/}
  pid=${pid%/environ}
  state=$(cut -d' ' -f3 "/proc/$pid/stat" 2>/dev/null) || continue
  [ "$state" != Z ] || continue
  found+=("$pid")
done
# Slurm's step daemon (and slurmctld's script helper) rewrite their environment, so they
# carry no tag: a Slurm daemon holding a file open under this build dir's slurm-test/
# (where tests/e2e/slurm_pg.sh keeps its cluster's logs and spool) belongs to these tests.
# (munged, slurmctld, slurmd and the jobs' processes keep the tag.)
for pid in $(pgrep '^slurm'); do
  [[ " ${found[*]} " != *" $pid "* ]] || continue
  ls -l "/proc/$pid/fd" 2>/dev/null | grep -qF " $1/slurm-test/" && found+=("$pid")
done
[ ${#found[@]} -gt 0 ] || { echo "no process left by the tests of $1"; exit 0; }

echo "FAIL: ${#found[@]} process(es) started by the tests of $1 outlived their test:"
ps -o pid=,ppid=,etime=,args= -p "$(IFS=,; echo "${found[*]}")" | cut -c1-300
for pid in "${found[@]}"; do
  args=$(tr '\0' ' ' < "/proc/$pid/cmdline" 2>/dev/null) || continue
  # A postmaster: immediate shutdown (its children follow), then its throw-away cluster goes.
  if [[ $args =~ postgres\ .*-D\ ([^ ]*/ra-pg\.[A-Za-z0-9]+)/data ]]; then
    kill -QUIT "$pid" 2>/dev/null
    for _ in $(seq 50); do [ -e "/proc/$pid" ] || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
    rm -rf "${BASH_REMATCH[1]}"
    echo "stopped cluster ${BASH_REMATCH[1]}"
  fi
done
for pid in "${found[@]}"; do kill -9 "$pid" 2>/dev/null; done
echo "(stopped them)"
exit 1
