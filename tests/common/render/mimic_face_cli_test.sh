#!/usr/bin/env bash
# mimic-face end to end, under a display (run through deploy/with-display.sh):
# renders PNGs that decode, shows a window briefly, and without a display or
# with bad input fails with one "mimic-face: error:" line and the documented
# exit code (1 runtime, 2 usage) instead of crashing.
set -u
exe=${1:?usage: mimic_face_cli_test.sh MIMIC_FACE_BINARY}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }

# expect_error CODE PATTERN ARGS...: exit CODE, exactly one stderr line.
expect_error() {
  local code=$1 pattern=$2
  shift 2
  local err rc lines
  err=$("$@" 2>&1 >/dev/null); rc=$?
  lines=$(printf '%s' "$err" | grep -c '')
  if [ "$rc" -ne "$code" ] || [ "$lines" -ne 1 ] || ! grep -q "^mimic-face: error: .*$pattern" <<<"$err"; then
    fail "$*: exit $rc (want $code), $lines line(s): $err"
  fi
}

is_png() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }

if "$exe" --expression smile --size 160x120 --out "$tmp/smile.png"; then
  is_png "$tmp/smile.png" || fail "smile.png is not a PNG"
else
  fail "--expression smile --out exited $?"
fi
if "$exe" --activations jaw_open=1,zygomatic_major_l=0.5,head_roll=0.2 --size 120x160 \
    --out "$tmp/custom.png"; then
  is_png "$tmp/custom.png" || fail "custom.png is not a PNG"
else
  fail "--activations ... --out exited $?"
fi
# 24 muscles (jaw open) then pose tx, ty, scale, roll, yaw, pitch.
vector="1$(printf ',0%.0s' $(seq 1 23)),0,0,1,0,0,0"
"$exe" --activations "$vector" --size 64x64 --out "$tmp/vector.png" || fail "30-value vector exited $?"
"$exe" --expression surprise --window --seconds 0.3 --size 200x150 || fail "--window exited $?"

expect_error 1 "DISPLAY" env -u DISPLAY "$exe" --expression smile --out "$tmp/nodisplay.png"
[ -e "$tmp/nodisplay.png" ] && fail "a PNG was written without a display"
expect_error 2 "no expression named" "$exe" --expression grimace_nonexistent --out "$tmp/x.png"
expect_error 2 "outside its range" "$exe" --activations jaw_open=3 --out "$tmp/x.png"
expect_error 2 "no control named" "$exe" --activations jaw_opened=1 --out "$tmp/x.png"
expect_error 2 "30 numbers" "$exe" --activations 0,1,0 --out "$tmp/x.png"
expect_error 2 "WxH" "$exe" --size 640by480 --out "$tmp/x.png"
expect_error 2 "nothing to do" "$exe" --expression smile
expect_error 1 "" "$exe" --expression smile --out /nonexistent/dir/x.png

echo "$failures failure(s)"
[ "$failures" -eq 0 ]
