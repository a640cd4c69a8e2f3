#!/usr/bin/env bash
# The fidelity measures of fidelity.sh for the blend of the landmark
# teacher's per-frame fit into the view path (mimic-send --teacher-blend 1),
# beside the view path's own: rows fidelity.blend.*, OUT_DIR/fidelity_blend.json.
set -euo pipefail
MIMIC_FIDELITY_BLEND=1 exec bash "$(dirname "$0")/fidelity.sh" "$@"
