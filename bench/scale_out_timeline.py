#!/usr/bin/env python3
"""Where a scale-out batch's wall time went, from the logs bench/scale_out.sh keeps.

   RA_BENCH_LOGS=DIR bench/scale_out.sh …; bench/scale_out_timeline.py DIR

For each batch (1 and 2 workers): the clock's start to the first worker's start-up, each
worker's time in tasks, in its coordinator's own steps (a job's start before its first
task, and its end after the job's last task: merge, first-track artifacts, analysis, the
outcome's write), between them (claims, finishes, waits), and the end: the last job's
end to the moment the benchmark's client saw it.
"""
import datetime
import glob
import os
import re
import sys

LINE = re.compile(r"ts=(\S+)Z .*?event=(\w+)")


def epoch(ts):
    return datetime.datetime.fromisoformat(ts).replace(tzinfo=datetime.timezone.utc).timestamp()


def events(path):
    out = []
    for line in open(path):
        m = LINE.match(line)
        if m:
            fields = dict(re.findall(r"(\w+)=(\S+)", line))
            out.append((epoch(m.group(1)), m.group(2), fields))
    return out


def batch(log_dir, n):
    with open(os.path.join(log_dir, f"marks{n}.log")) as f:
        start, end = next(map(float, l.split()[1::2]) for l in f if l.startswith("start"))
    workers = {p: events(p) for p in sorted(glob.glob(os.path.join(log_dir, f"worker{n}-*.log")))}
    last_task_end = {}  # job -> its last task's end, on any worker
    for evs in workers.values():
        for t, ev, f in evs:
            if ev == "task_end":
                last_task_end[f["job"]] = max(last_task_end.get(f["job"], 0), t)
    first_up = min(t for evs in workers.values() for t, ev, _ in evs if ev == "worker_start")
    last_job_end = max(t for evs in workers.values() for t, ev, _ in evs if ev == "job_end")
    print(f"{n} worker(s): wall {end - start:.2f} s; start-up {first_up - start:.2f} s;"
          f" last job's end seen {end - last_job_end:.3f} s after it")
    busy_total = 0.0
    for path, evs in workers.items():
        tasks = coord = 0.0
        job_start = {}
        first_task = {}
        for t, ev, f in evs:
            if ev == "task_end":
                s = float(f["seconds"])
                tasks += s
                first_task.setdefault(f["job"], t - s)
            elif ev == "job_start":
                job_start[f["job"]] = t
            elif ev == "job_end":
                j = f["job"]
                coord += first_task.get(j, t) - job_start[j] + t - last_task_end.get(j, t)
        up = next(t for t, ev, _ in evs if ev == "worker_start")
        busy_until = max(t for t, ev, _ in evs if ev in ("task_end", "job_end"))
        span = end - up
        print(f"  {os.path.basename(path)}: tasks {tasks:.2f} s, coordinator steps {coord:.2f} s,"
              f" between them {busy_until - up - tasks - coord:.2f} s, idle at the end {end - busy_until:.2f} s"
              f" (of {span:.2f} s)")
        busy_total += tasks + coord
    busy = busy_total / (len(workers) * (end - start))
    print(f"  busy fraction {busy:.3f}")
    return busy


def main():
    log_dir = sys.argv[1]
    busy = {n: batch(log_dir, n) for n in (1, 2) if os.path.exists(os.path.join(log_dir, f"marks{n}.log"))}
    if len(busy) == 2:
        print(f"ratio the queue allows on an idle machine: {2 * busy[2] / busy[1]:.2f}x")


if __name__ == "__main__":
    main()
