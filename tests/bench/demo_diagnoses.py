#!/usr/bin/env python3
"""Every demo sample diagnosed as a new user does it in the dashboard.

Starts `hem serve` on a fresh SQLite file (demo data from the virtual rig), then for each
sample that is not the rubber-only mount posts POST /api/samples/{id}/diagnose with the
dashboard's default rubber part (the first rubber-only sample, demo sample 7) and polls the job.
Prints one row per sample: its name, the answer (cause, gain, unexplained sigma), the wall time
of the job as the server reports it, and the expected answer of the demo data (none for the
track and orifice samples, the decoupler for the decoupler samples). The summary line counts
samples answered as expected and the slowest diagnosis (the target: <= 10 s each on 2 cores).

    tests/bench/demo_diagnoses.py [--hem build/release/hem] [--web web] [--json out.json]

A measurement, not a test: it exits 0 whatever the answers are; it exits 1 if a job fails.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
import urllib.request


def call(base, method, path, body=None):
    data = json.dumps(body).encode() if body is not None else None
    headers = {"Content-Type": "application/json"} if body is not None else {}
    request = urllib.request.Request(base + path, data=data, method=method, headers=headers)
    with urllib.request.urlopen(request, timeout=600) as response:
        return json.load(response)


def expected_cause(sample):
    return "decoupler" if "decoupler" in sample["kind"] else "none"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--hem", default="build/release/hem")
    parser.add_argument("--web", default="web")
    parser.add_argument("--json", help="write the rows to this file as well")
    args = parser.parse_args()

    with tempfile.TemporaryDirectory() as folder:
        server = subprocess.Popen(
            [args.hem, "serve", "--port", "0", "--db", os.path.join(folder, "hem.sqlite"),
             "--web", args.web],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            base = None
            for line in server.stdout:  # the demo data are stored before it listens
                if "listening on http://" in line:
                    base = line[line.index("http://"):].split()[0].rstrip("/")
                    break
            if base is None:
                raise SystemExit("hem serve printed no address")
            samples = call(base, "GET", "/api/samples")["samples"]
            rubber = next(s for s in samples if s["kind"] == "rubber")
            rows = []
            for sample in samples:
                if sample["kind"] == "rubber":
                    continue
                started = time.monotonic()
                job = call(base, "POST", f"/api/samples/{sample['id']}/diagnose",
                           {"rubber_sample_id": rubber["id"]})["job"]
                while job["status"] in ("queued", "running"):
                    time.sleep(0.1)
                    job = call(base, "GET", f"/api/jobs/{job['id']}")
                wall = time.monotonic() - started
                report = job.get("result") or {}
                failed = job["status"] != "done"
                row = {"sample": sample["name"], "kind": sample["kind"],
                       "cause": "FAILED" if failed else report["cause"],
                       "error": (job.get("error") or {}).get("message") if failed else None,
                       "gain": report.get("gain"), "expected": expected_cause(sample),
                       "seconds": report.get("seconds", wall), "wall_s": wall}
                rows.append(row)
                print(f"{row['sample']:<40} {row['cause']:<44} gain {row['gain'] or 0:6.2f}  "
                      f"{row['seconds']:6.2f} s  (expected {row['expected']})"
                      + (f"\n    {row['error']}" if row["error"] else ""), flush=True)
        finally:
            server.terminate()
            server.wait(timeout=30)
    right = sum(r["cause"] == r["expected"] for r in rows)
    slowest = max(rows, key=lambda r: r["seconds"])
    print(f"demo diagnoses: {right} of {len(rows)} as expected; slowest {slowest['seconds']:.2f} s "
          f"({slowest['sample']}); total {sum(r['seconds'] for r in rows):.1f} s")
    if args.json:
        with open(args.json, "w") as out:
            json.dump(rows, out, indent=1)
    return 1 if any(r["cause"] == "FAILED" for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
