#!/usr/bin/env python3
"""Runs the examples of docs/api.md against a fresh `hem serve`, so that the page cannot lie.

Starts hem serve on a free loopback port with a new database (no demo data) and a random
HEM_API_TOKEN, then runs the page's ```sh blocks as one bash script (so that a variable set in one
block holds in the next) and then each ```python block, all in one scratch folder with HEM,
HEM_API_TOKEN and hem's folder on PATH. Fails when any example fails, or when the page has fewer
examples than it should (a broken extraction must not pass).

    run_api_examples.py --hem build/release/hem --web web --page docs/api.md
"""

import argparse
import os
import re
import secrets
import signal
import subprocess
import sys
import tempfile
import time
import urllib.request


def blocks(text, language):
    return re.findall(r"^```" + language + r"\n(.*?)^```", text, flags=re.S | re.M)


def start_server(hem, web, folder, token):
    server = subprocess.Popen(
        [hem, "serve", "--port", "0", "--no-demo", "--db", os.path.join(folder, "hem.sqlite"),
         "--web", web],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
        env={**os.environ, "HEM_API_TOKEN": token})
    line = server.stderr.readline()
    match = re.search(r"listening on (http://[^/\s]+)/", line)
    if not match:
        server.kill()
        raise SystemExit(f"hem serve did not start: {line}{server.stderr.read()}")
    url = match.group(1)
    for _ in range(100):
        try:
            with urllib.request.urlopen(url + "/api/health", timeout=5):
                return server, url
        except OSError:
            time.sleep(0.1)
    server.kill()
    raise SystemExit("GET /api/health did not answer")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--hem", required=True)
    parser.add_argument("--web", required=True)
    parser.add_argument("--page", required=True)
    args = parser.parse_args()
    with open(args.page, encoding="utf-8") as page:
        text = page.read()
    shell, python = blocks(text, "sh"), blocks(text, "python")
    if len(shell) < 5 or len(python) < 1:
        raise SystemExit(f"{args.page}: {len(shell)} sh and {len(python)} python examples found")

    token = secrets.token_hex(16)
    with tempfile.TemporaryDirectory(prefix="hem-api-docs-") as folder:
        server, url = start_server(os.path.abspath(args.hem), os.path.abspath(args.web), folder,
                                   token)
        env = {**os.environ, "HEM": url, "HEM_API_TOKEN": token,
               "PATH": os.path.dirname(os.path.abspath(args.hem)) + os.pathsep + os.environ["PATH"]}
        passed = failed = 0
        try:
            runs = [("sh examples", ["bash", "-euo", "pipefail", "-c", "\n".join(shell)])]
            runs += [(f"python example {i + 1}", [sys.executable, "-c", code])
                     for i, code in enumerate(python)]
            for name, command in runs:
                done = subprocess.run(command, cwd=folder, env=env, text=True,
                                      capture_output=True, timeout=600)
                sys.stdout.write(done.stdout[-2000:])
                if done.returncode == 0:
                    passed += 1
                    print(f"ok: {name}")
                else:
                    failed += 1
                    print(f"FAILED: {name} (exit {done.returncode})\n{done.stderr[-4000:]}")
        finally:
            server.send_signal(signal.SIGTERM)
            server.wait(timeout=30)
        print(f"{passed} passed, {failed} failed")
        return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
