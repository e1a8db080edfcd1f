#!/usr/bin/env bash
# Installs the Debian packages hem needs (only those not installed yet) and builds the release
# preset. Idempotent: a second run installs nothing and rebuilds only what changed.
#
#   scripts/setup.sh            packages to build and run, then the release build
#   scripts/setup.sh --tests    also the packages the test suite needs
#   scripts/setup.sh --fuzz     also clang's libFuzzer (scripts/fuzz.sh; not the test suite's)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  g++ cmake ninja-build pkg-config   # toolchain (CMake presets use Ninja)
  libeigen3-dev                      # dense linear algebra (shooting Newton, fits)
  libboost-dev                       # Boost.Odeint, header-only ODE steppers
  libceres-dev                       # Ceres Solver: global fit of the identification
  nlohmann-json3-dev                 # hem-params JSON, CLI and REST bodies
  libcpp-httplib-dev                 # cpp-httplib 0.11: the HTTP server of `hem serve`
  libsqlite3-dev                     # hem_db storage (SQLite 3, WAL) for `hem serve`
  libgtest-dev libgmock-dev          # GoogleTest (built with the project's tests)
  libbenchmark-dev                   # Google Benchmark (tests/bench)
)
if [[ "${1:-}" == "--tests" ]]; then
  packages+=(clang-format)           # the suite checks formatting
  packages+=(libxml2-utils)          # xmllint: the plot tests parse every SVG as XML
  packages+=(wrk)                    # HTTP load generator of the REST benchmark
  packages+=(python3-numpy)          # the NumPy peer of the Table 3 sweep (Debian's /usr/bin/python3)
  packages+=(chromium)               # the browser of the end-to-end tests (tests/e2e)
  packages+=(poppler-utils)          # pdftotext, pdfinfo: the e2e test reads the printed report
  command -v npm >/dev/null ||       # npm (and Node) for tests/e2e, unless one is there already
    packages+=(npm)                  #   (nodesource's nodejs brings its own npm)
fi
if [[ "${1:-}" == "--fuzz" ]]; then
  packages+=(clang libclang-rt-14-dev)  # clang's libFuzzer and sanitizers (preset fuzz)
fi

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$package")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends \
    "${missing[@]}"
fi

# The end-to-end tests' npm package (playwright-core, pinned in tests/e2e/package-lock.json):
# npm ci only when node_modules is missing or the lock changed. No browser download: the tests
# drive Debian's chromium.
if [[ "${1:-}" == "--tests" ]]; then
  lock_sum=$(sha256sum tests/e2e/package-lock.json | cut -d' ' -f1)
  stamp=tests/e2e/node_modules/.hem-lock-sha256
  if [[ ! -f $stamp || "$(cat "$stamp")" != "$lock_sum" ]]; then
    echo "setup: npm ci in tests/e2e"
    (cd tests/e2e && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error)
    echo "$lock_sum" >"$stamp"
  fi
fi

cmake --preset release >/dev/null
cmake --build --preset release
