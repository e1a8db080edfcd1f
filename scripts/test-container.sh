#!/usr/bin/env bash
# Builds the container image (docker/Dockerfile) and checks what it promises: it seeds the demo
# data, runs as a non-root numeric user, refuses to start without HEM_API_TOKEN, answers 401 to
# writes without or with a wrong token, passes its health check (and fails it on a closed port),
# stops cleanly on SIGTERM, keeps its data on the volume across a restart and a new container,
# and says clearly when a bind-mounted data folder is not writable for it.
#
#   scripts/test-container.sh            (as root, or with sudo for the packages)
#
# Docker when an engine answers; otherwise podman on a Debian 12 base image made here by
# debootstrap from this machine's own apt sources (no registry needed). Not part of .ci/run: the
# image compiles hem, which takes long on two cores; run it with `nice -n 19` beside other work.
set -euo pipefail
cd "$(dirname "$0")/.."

image=hem:container-test
work=$(mktemp -d /tmp/hem-container-test.XXXXXX)
prefix=hem-ct-$$
passed=0
failed=0
check() {
  local what=$1
  shift
  if "$@"; then
    echo "ok: $what"
    passed=$((passed + 1))
  else
    echo "FAILED: $what"
    failed=$((failed + 1))
  fi
}
as_root() { if [[ $(id -u) -eq 0 ]]; then "$@"; else sudo "$@"; fi; }

if command -v docker >/dev/null && docker info >/dev/null 2>&1; then
  engine=docker
else
  engine=podman
  missing=()
  for package in podman buildah debootstrap runc; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
      missing+=("$package")
  done
  if ((${#missing[@]})); then
    echo "== installing ${missing[*]}"
    as_root apt-get update -q
    DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -q --no-install-recommends \
      "${missing[@]}"
  fi
  # runc, not crun: crun fails on this machine's hybrid cgroup layout. Podman's default ulimits
  # (1048576) exceed the hard limits a sandbox allows: nofile is set to its hard limit, nproc to
  # at most 4096 (runc was refused nproc at the hard limit itself, 96352, here). podman build
  # (buildah) does not read these defaults, so it is given them as --ulimit.
  nofile=$(ulimit -Hn)
  nproc=$(ulimit -Hu)
  [[ $nproc == unlimited || $nproc -gt 4096 ]] && nproc=4096
  # No systemd: cgroupfs, events to a file, and the periodic health checks (systemd timers) are
  # run by this script with `podman healthcheck run`.
  cat >"$work/containers.conf" <<EOF
[containers]
default_ulimits = ["nofile=$nofile:$nofile", "nproc=$nproc:$nproc"]
[engine]
runtime = "runc"
cgroup_manager = "cgroupfs"
events_logger = "file"
EOF
  export CONTAINERS_CONF=$work/containers.conf
fi
echo "== engine: $engine"

cleanup() {
  local status=$?
  for name in $($engine ps -a --format '{{.Names}}' | grep "^$prefix" || true); do
    $engine rm -f "$name" >/dev/null 2>&1 || true
  done
  $engine volume rm -f "$prefix-data" >/dev/null 2>&1 || true
  rm -rf "$work"
  exit "$status"
}
trap cleanup EXIT

# The Dockerfile's bases, debian:12 and debian:12-slim, from this machine's apt sources.
if [[ $engine == podman ]] && ! podman image exists docker.io/library/debian:12; then
  mirror=$(sed -n 's/^URIs: *\([^ ]*\).*/\1/p' /etc/apt/sources.list.d/debian.sources 2>/dev/null |
    head -1)
  [[ -n $mirror ]] ||
    mirror=$(awk '$1 == "deb" && $0 ~ /debian/ {print $2; exit}' /etc/apt/sources.list)
  echo "== debootstrap bookworm from $mirror"
  as_root debootstrap --variant=minbase bookworm "$work/rootfs" "$mirror" >"$work/debootstrap.log" ||
    { tail -20 "$work/debootstrap.log"; exit 1; }
  # The image's apt uses what this machine uses (a snapshot mirror needs its date checks off).
  if [[ -f /etc/apt/sources.list.d/debian.sources ]]; then
    rm -f "$work/rootfs/etc/apt/sources.list"
    cp /etc/apt/sources.list.d/debian.sources "$work/rootfs/etc/apt/sources.list.d/"
  fi
  for conf in /etc/apt/apt.conf.d/99*; do
    [[ -f $conf ]] && cp "$conf" "$work/rootfs/etc/apt/apt.conf.d/"
  done
  rm -rf "$work/rootfs/var/lib/apt/lists/"* "$work/rootfs/var/cache/apt/archives/"*.deb
  tar -C "$work/rootfs" -c . | podman import --change 'CMD ["/bin/bash"]' - docker.io/library/debian:12
  podman tag docker.io/library/debian:12 docker.io/library/debian:12-slim
  as_root rm -rf "$work/rootfs"
fi

echo "== build $image"
start=$(date +%s)
if [[ $engine == podman ]]; then
  # --format docker: an OCI image has no HEALTHCHECK, and buildah would drop it.
  podman build --format docker --pull=never --network host --ulimit "nofile=$nofile:$nofile" \
    --ulimit "nproc=$nproc:$nproc" -f docker/Dockerfile -t "$image" .
else
  docker build -f docker/Dockerfile -t "$image" .
fi
echo "== built in $(($(date +%s) - start)) s"

# Published on a free loopback port; where the engine cannot publish ports here, the host's
# network with hem on that port instead.
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
token=$(head -c 16 /dev/urandom | od -An -tx1 | tr -d ' \n')
network=(-p "127.0.0.1:$port:8080")
serve=()
url=http://127.0.0.1:$port
start_hem() {  # name, then extra run options
  local name=$1
  shift
  $engine run -d --name "$name" "${network[@]}" -e HEM_PORT="${hem_port:-8080}" "$@" "$image" "${serve[@]}" >/dev/null
}
listening() {  # name: hem says it listens (after seeding the demo data on a first start)
  for _ in $(seq 1 300); do
    $engine logs "$1" 2>&1 | grep -q 'listening on' && return 0
    [[ $($engine inspect -f '{{.State.Running}}' "$1") == true ]] || return 1
    sleep 1
  done
  return 1
}
wait_ready() {  # name: until GET /api/health answers through the published port
  listening "$1" || return 1
  for _ in $(seq 1 20); do
    curl -fsS "$url/api/health" >/dev/null 2>&1 && return 0
    sleep 1
  done
  return 1
}
status_of() { curl -s -o /dev/null -w '%{http_code}' "$@"; }

echo "== checks"
user=$($engine image inspect -f '{{.Config.User}}' "$image")
check "the image's USER is numeric and not root ($user)" \
  bash -c "[[ '$user' =~ ^[0-9]+(:[0-9]+)?$ && '${user%%:*}' != 0 ]]"
# (Docker keeps it under Config, podman beside it: the whole document is searched.)
check "the image keeps its HEALTHCHECK" bash -c "$engine image inspect '$image' | grep -q /opt/hem/bin/healthcheck"

# Both refusals come before hem listens: no network needed.
$engine run --name "$prefix-notoken" --network none "$image" >"$work/notoken.log" 2>&1 && notoken=0 || notoken=$?
check "it refuses to start without HEM_API_TOKEN (exit $notoken)" \
  bash -c "[[ $notoken -ne 0 ]] && grep -q 'needs a token' '$work/notoken.log'"

$engine volume create "$prefix-data" >/dev/null
if ! start_hem "$prefix-a" -e HEM_API_TOKEN="$token" -v "$prefix-data:/srv/hem/data" ||
  ! wait_ready "$prefix-a"; then
  echo "   (no answer through a published port here: the host's network instead)"
  $engine logs "$prefix-a" 2>&1 | tail -3 || true
  $engine rm -f "$prefix-a" >/dev/null 2>&1 || true
  network=(--network host)
  hem_port=$port
  serve=(serve --host 0.0.0.0 --port "$port" --db /srv/hem/data/hem.sqlite)
  start_hem "$prefix-a" -e HEM_API_TOKEN="$token" -v "$prefix-data:/srv/hem/data"
fi
check "it starts with a token and answers" wait_ready "$prefix-a"
count() { curl -fsS "$url/api/samples" | python3 -c 'import json, sys; print(len(json.load(sys.stdin)["samples"]))' || echo none; }
# The server answers at once and makes the demo data in the background (health: "seeding").
for _ in $(seq 1 300); do
  curl -fsS "$url/api/health" | grep -q '"seeding"' || break
  sleep 1
done
samples=$(count)
check "it seeded the demo data ($samples samples)" test "$samples" = 18
uid=$($engine exec "$prefix-a" id -u || echo none)
check "hem runs as uid $uid, not root" test "$uid" != 0
check "the dashboard and its help are served (index, /api/docs/model, /api/effects)" bash -c \
  "curl -fsS '$url/' | grep -q '<title>hem' && curl -fsS '$url/api/docs/model' | grep -q '^# The model' && curl -fsS '$url/api/effects' | grep -q entrained_air"
body='{"name": "container check", "kind": "inertia_track"}'
check "a write without the token: 401" test "$(status_of -X POST -H 'Content-Type: application/json' -d "$body" "$url/api/samples")" = 401
check "a write with a wrong token: 401" test "$(status_of -X POST -H 'Content-Type: application/json' -H 'Authorization: Bearer wrong' -d "$body" "$url/api/samples")" = 401
check "a write with the token: 201" test "$(status_of -X POST -H 'Content-Type: application/json' -H "Authorization: Bearer $token" -d "$body" "$url/api/samples")" = 201
if [[ $engine == podman ]]; then
  check "its health check passes (podman healthcheck run)" podman healthcheck run "$prefix-a"
else
  check "its health check passes" bash -c \
    "for _ in \$(seq 1 60); do [[ \$(docker inspect -f '{{.State.Health.Status}}' '$prefix-a') == healthy ]] && exit 0; sleep 2; done; exit 1"
fi
check "its health check fails on a closed port" \
  bash -c "! $engine exec -e HEM_PORT=1 '$prefix-a' /opt/hem/bin/healthcheck 2>/dev/null"

start=$(date +%s)
$engine stop -t 30 "$prefix-a" >/dev/null || true
took=$(($(date +%s) - start))
code=$($engine inspect -f '{{.State.ExitCode}}' "$prefix-a")
check "SIGTERM stops it cleanly (exit $code in $took s)" bash -c \
  "[[ $code -eq 0 && $took -lt 20 ]] && $engine logs '$prefix-a' 2>&1 | grep -q 'hem serve: stopped'"

$engine start "$prefix-a" >/dev/null || true
wait_ready "$prefix-a" || true
check "after a restart the data are there (19 samples)" test "$(count)" = 19
$engine rm -f "$prefix-a" >/dev/null
start_hem "$prefix-b" -e HEM_API_TOKEN="$token" -v "$prefix-data:/srv/hem/data" || true
wait_ready "$prefix-b" || true
check "a new container on the volume has them, not seeded again (19 samples)" test "$(count)" = 19
$engine rm -f "$prefix-b" >/dev/null

mkdir -p "$work/root-owned"
chmod 755 "$work/root-owned"
as_root chown 0:0 "$work/root-owned"
$engine run --name "$prefix-bind" --network none -e HEM_API_TOKEN="$token" \
  -v "$work/root-owned:/srv/hem/data" "$image" >"$work/bind.log" 2>&1 && bind=0 || bind=$?
check "a root-owned bind mount gets a clear message (exit $bind)" bash -c \
  "[[ $bind -eq 2 ]] && grep -q 'belongs to uid 0 and hem runs as uid' '$work/bind.log'"
sed 's/^/   /' "$work/bind.log"

echo "container: $passed passed, $failed failed"
((failed == 0))
