#!/usr/bin/env bash
# Container health: GET /api/health on the server's port must answer {"status":"ok",...}.
# Bash's /dev/tcp, so that the image needs no HTTP client.
set -eu
exec 3<>"/dev/tcp/127.0.0.1/${HEM_PORT:-8080}"
printf 'GET /api/health HTTP/1.0\r\nHost: localhost\r\n\r\n' >&3
grep -q '"status":"ok"' <&3
