#!/usr/bin/env bash
# The browser viewer (docs/viewer.md): two headless Chromium browsers watch
# one replayed stream through one Janus (tests/apps/browser_viewer_test.sh;
# the second opens the page once the first draws, both at once with
# MIMIC_VIEWER_TOGETHER=1).
# Writes $1/browser.json: browser.frames_received (% of the frames sent
# while each page watched) and browser.first_frame_ms (navigation start to
# the first face frame drawn from the stream), one row per browser, with
# the 1-minute load average at the start.
set -euo pipefail
out=${1:?usage: browser.sh OUT_DIR}
mkdir -p "$out"
root=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
load=$(cut -d' ' -f1 /proc/loadavg)
bash "$root/tests/apps/browser_viewer_test.sh" "$root/build/bin" "$tmp" --rows "$tmp/rows" >&2
python3 - "$out/browser.json" "$load" "$tmp/rows" "${MIMIC_VIEWER_TOGETHER:-0}" <<'PY'
import json, os, sys
dst, load, rows = sys.argv[1], sys.argv[2], [json.loads(l) for l in open(sys.argv[3])]
opened = "both pages opened at once" if sys.argv[4] == "1" else "the second page opened once the first drew"
for r in rows:
    r["note"] = (f"two headless Chromium through one Janus on loopback, SwiftShader WebGL, {opened}; "
                 f"load {load} at the start")
tmp = f"{dst}.tmp.{os.getpid()}"
json.dump(rows, open(tmp, "w"), indent=1)
os.replace(tmp, dst)
PY
