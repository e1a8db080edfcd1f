#!/usr/bin/env bash
# Prints the Debian packages that hold the shared libraries a binary links, one a line: what the
# runtime stage of the image installs, derived from the build rather than kept by hand.
#
#   docker/runtime-packages.sh build/release/hem
set -euo pipefail
binary=${1:?usage: runtime-packages.sh BINARY}
ldd "$binary" | awk '$2 == "=>" && $3 ~ /^\// {print $3}' | while read -r library; do
  real=$(realpath "$library")
  # Merged /usr: dpkg may know a file under /usr/lib or /lib.
  dpkg -S "$real" 2>/dev/null || dpkg -S "${real#/usr}" 2>/dev/null || dpkg -S "$library" 2>/dev/null ||
    { echo "runtime-packages: no package holds $library" >&2; exit 1; }
done | cut -d: -f1 | sort -u
