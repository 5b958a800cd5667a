#!/usr/bin/env python3
"""Waits for jobs through the service's long poll, for bench/scale_out.sh.

   wait_jobs.py API READY_FILE CPU_FIELD JOB_ID...

One interpreter for the whole batch, started before the workers: the benchmark's own
polling must not spend the CPU the workers are measured on (a `python3` per poll costs
0.1-0.5 s here). Touches READY_FILE once it is set up, then prints "END_EPOCH CPU_S":
when the last job was seen finished, and the sum of CPU_FIELD (a dotted path into each
job's result) over the jobs. Exits 1 when a job failed or was cancelled.
"""
import json
import sys
import time
import urllib.request


def field(d, path):
    for key in path.split("."):
        d = d[key]
    return d


def main():
    api, ready, cpu_field, ids = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
    open(ready, "w").close()
    bodies = {}
    for job_id in ids:
        while True:
            with urllib.request.urlopen(f"{api}/v1/jobs/{job_id}?wait=30", timeout=60) as r:
                body = json.load(r)
            if body["state"] in ("failed", "cancelled"):
                print(f"job {job_id} {body['state']}: {json.dumps(body.get('error'))}", file=sys.stderr)
                return 1
            if body["state"] == "succeeded":
                break
        bodies[job_id] = body
    end = time.time()
    cpu = sum(float(field(b["result"], cpu_field)) for b in bodies.values())
    print(f"{end:.6f} {cpu:.6f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
