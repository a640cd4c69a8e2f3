#!/usr/bin/env bash
# Runs a command with an X display: the current one if set, else a private
# Xvfb through `xvfb-run -a` (GL then goes through Mesa's llvmpipe).
set -euo pipefail
if [ -n "${DISPLAY:-}" ]; then
  exec "$@"
fi
exec xvfb-run -a -s "-screen 0 1280x1024x24" "$@"
