#!/bin/bash
# rewardaudit workers as a Slurm job array: each array task is one `rewardaudit worker`
# on the node Slurm gave it, claiming jobs and tasks from the shared PostgreSQL store
# (docs/scale-out.md, docs/operations.md "Slurm workers", deploy/slurm/README.md).
#
#   sbatch --array=0-31 rewardaudit-workers.sbatch postgresql://ra@db.example:5432/rewardaudit
#   RA_DB=postgresql://… sbatch --array=0-31 rewardaudit-workers.sbatch
#
# Arguments: [STORE_URL] [-- EXTRA WORKER FLAGS…]; the URL may come from RA_DB instead.
# Environment (sbatch exports the submitting shell's by default):
#   RA_DB              the store, postgresql://USER@HOST:PORT/DB (when no argument)
#   RA_BIN             the binary (default: `rewardaudit` on PATH)
#   RA_CONCURRENCY     jobs the worker runs at once (default 1)
#   RA_JOB_THREADS     threads per job (default: the task's CPUs, SLURM_CPUS_PER_TASK)
#   RA_HEARTBEAT       lease renewal interval, s (default 5)
#   RA_LEASE           claim lease, s (default 30: a dead node's work is re-queued that late)
#   RA_EXIT_WHEN_IDLE  give the allocation back after this many idle seconds (default 300;
#                      0 = run until Slurm signals the task)
#   PGPASSFILE / PGPASSWORD  the database password, read by libpq
#
# Stopping. The worker drains on its first SIGTERM (no new claims, running jobs finish,
# its row in /v1/workers removed, exit 0) and re-queues its running jobs and exits on a
# second one (docs/service.md, "drain"). --signal=B:TERM@600 asks Slurm for that first
# SIGTERM 10 minutes before the time limit (give it the length of your longest job); the
# SIGTERM Slurm sends everyone at the limit itself is then the second one, which re-queues
# whatever is still running before KillWait's SIGKILL. `scancel` sends one SIGTERM: a drain.
#
# The worker replaces this shell (exec) instead of running beneath a trap that forwards
# the signal: at the time limit and on `scancel` Slurm signals every process of the batch
# step, the shell's children too, so a forwarding shell would hand the worker its
# SIGTERM twice and turn a drain into a re-queue. As the batch shell itself, the worker
# gets each of Slurm's signals exactly once, and Slurm waits for it to exit.
#SBATCH --job-name=rewardaudit-workers
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --signal=B:TERM@600
#SBATCH --output=rewardaudit-workers-%A_%a.out
set -euo pipefail

db=${RA_DB:-}
if [ $# -gt 0 ] && [ "$1" != -- ]; then
  db=$1
  shift
fi
[ "${1:-}" != -- ] || shift
if [ -z "$db" ]; then
  echo "rewardaudit-workers: no store: give postgresql://… as the first argument or in RA_DB" >&2
  exit 2
fi
case $db in
  postgresql://* | postgres://*) ;;
  *) echo "rewardaudit-workers: the store must be a shared PostgreSQL database, not '$db'" >&2; exit 2 ;;
esac
# One worker per array task, started in the batch step, which runs on the first node of
# the allocation only: more nodes would sit idle. Ask for more array tasks instead.
if [ "${SLURM_JOB_NUM_NODES:-1}" -gt 1 ]; then
  echo "rewardaudit-workers: $SLURM_JOB_NUM_NODES nodes in one array task; use --nodes=1 and more --array tasks" >&2
  exit 2
fi

bin=${RA_BIN:-rewardaudit}
# Stable across a requeue of the same array task (sbatch --requeue): its restarted worker
# then re-queues its previous incarnation's jobs at once instead of after their lease.
worker_id="slurm-${SLURM_ARRAY_JOB_ID:-${SLURM_JOB_ID:-local}}-${SLURM_ARRAY_TASK_ID:-0}"
echo "rewardaudit-workers: worker $worker_id on $(hostname) (Slurm job ${SLURM_JOB_ID:-none})" >&2
exec "$bin" worker --db "$db" --worker-id "$worker_id" \
  --concurrency "${RA_CONCURRENCY:-1}" \
  --job-threads "${RA_JOB_THREADS:-${SLURM_CPUS_PER_TASK:-1}}" \
  --heartbeat "${RA_HEARTBEAT:-5}" --lease "${RA_LEASE:-30}" \
  --exit-when-idle "${RA_EXIT_WHEN_IDLE:-300}" "$@"
