#!/usr/bin/env bash
# The loopback demo: README command one. Installs what it needs, builds,
# and runs the end-to-end path that exists so far, writing into out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
case "${1:-}" in
  -h|--help) sed -n '2,3p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
esac
deploy/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
mkdir -p out/demo
build/bin/mimic-motor | tee out/demo/motor-set.txt
echo "demo: wrote out/demo/motor-set.txt"
