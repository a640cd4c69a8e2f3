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
"$bin/mimic-blendshapes" --gltf "$out/head.full.glb"
# Each ARKit shape moves a few hundred of the head's 10 416 vertices: as
# glTF sparse accessors (zero except the listed vertices) the morph
# targets are a tenth of the file, and the page has the head sooner.
python3 - "$out/head.full.glb" "$out/head.glb" <<'PY'
import array, json, struct, sys
src, dst = sys.argv[1], sys.argv[2]
b = open(src, "rb").read()
json_len = struct.unpack_from("<I", b, 12)[0]
doc = json.loads(b[20:20 + json_len])
bin_len = struct.unpack_from("<I", b, 20 + json_len)[0]
data = b[28 + json_len:28 + json_len + bin_len]
acc, views = doc["accessors"], doc["bufferViews"]
targets = {t["POSITION"] for m in doc["meshes"] for p in m["primitives"] for t in p.get("targets", [])}
out, new_views, remap = bytearray(), [], {}

def view(blob, target=None):
    out.extend(b"\0" * (-len(out) % 4))
    v = {"buffer": 0, "byteOffset": len(out), "byteLength": len(blob)}
    if target is not None:
        v["target"] = target
    out.extend(blob)
    new_views.append(v)
    return len(new_views) - 1

for i, a in enumerate(acc):  # everything but the targets, as it was
    if i in targets:
        continue
    v = views[a["bufferView"]]
    if a["bufferView"] not in remap:
        start = v.get("byteOffset", 0)
        remap[a["bufferView"]] = view(data[start:start + v["byteLength"]], v.get("target"))
    a["bufferView"] = remap[a["bufferView"]]
for i in sorted(targets):
    a = acc[i]
    v = views[a["bufferView"]]
    assert a["componentType"] == 5126 and a["type"] == "VEC3" and "byteStride" not in v
    xyz = array.array("f")
    xyz.frombytes(data[v.get("byteOffset", 0) + a.get("byteOffset", 0):][:12 * a["count"]])
    moved = [k for k in range(a["count"]) if xyz[3 * k] or xyz[3 * k + 1] or xyz[3 * k + 2]] or [0]
    values = array.array("f", (xyz[3 * k + c] for k in moved for c in range(3)))
    index_type = 5123 if a["count"] <= 65535 else 5125
    indices = array.array("H" if index_type == 5123 else "I", moved)
    del a["bufferView"]
    a.pop("byteOffset", None)
    a["min"] = [min(0.0, min(values[c::3])) for c in range(3)]
    a["max"] = [max(0.0, max(values[c::3])) for c in range(3)]
    a["sparse"] = {"count": len(moved),
                   "indices": {"bufferView": view(indices.tobytes()), "componentType": index_type},
                   "values": {"bufferView": view(values.tobytes())}}
out.extend(b"\0" * (-len(out) % 4))
doc["bufferViews"], doc["buffers"] = new_views, [{"byteLength": len(out)}]
text = json.dumps(doc, separators=(",", ":")).encode()
text += b" " * (-len(text) % 4)
glb = struct.pack("<III", 0x46546C67, 2, 28 + len(text) + len(out))
glb += struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(out), 0x004E4942) + bytes(out)
open(dst, "wb").write(glb)
PY
rm "$out/head.full.glb"
echo "$out"
