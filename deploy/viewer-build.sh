#!/usr/bin/env bash
# Builds the browser viewer into OUT (default build/viewer): the page
# (receiver/viewer/), three.js from npm (three@0.187.0, `npm pack`, cached
# in ~/.cache/mimic/npm; vendored here, never committed) and the head with
# its ARKit morph targets (mimic-blendshapes --gltf). Serve OUT with any
# static server (python3 -m http.server) and open index.html?janus=URL.
#   deploy/viewer-build.sh [OUT] [BIN_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/build/viewer}
bin=${2:-$root/build/bin}
three=three-0.187.0.tgz
cache=${XDG_CACHE_HOME:-$HOME/.cache}/mimic/npm
case "${1:-}" in -h|--help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;; esac
[ -x "$bin/mimic-blendshapes" ] || { echo "viewer-build.sh: error: $bin/mimic-blendshapes not built" >&2; exit 1; }
mkdir -p "$cache" "$out"
if [ ! -f "$cache/$three" ]; then
  (cd "$cache" && npm pack --silent three@0.187.0 >/dev/null) ||
    { echo "viewer-build.sh: error: npm pack three@0.187.0 failed" >&2; exit 1; }
fi
rm -rf "$out/three"
mkdir -p "$out/three"
tar xzf "$cache/$three" -C "$out/three" --strip-components=1 package/build package/examples/jsm
cp "$root"/receiver/viewer/{index.html,viewer.js,janus.js} "$out/"
"$bin/mimic-blendshapes" --gltf "$out/head.glb"
echo "$out"
