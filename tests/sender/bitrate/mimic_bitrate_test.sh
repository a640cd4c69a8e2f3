#!/usr/bin/env bash
# mimic-bitrate end to end: a report with JSON and PNG from the committed
# trajectory; clear one-line errors for a corrupt recording, a missing file
# and the not-yet-available video input.
set -u
bin=${1:?usage: mimic_bitrate_test.sh BIN_DIR SOURCE_DIR}/mimic-bitrate
src=${2:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if ! eval "$2"; then echo "FAIL $1"; fail=1; fi; }

"$bin" --recording "$src/tests/data/performance_60s.mimicrec" --no-progress \
  --json "$tmp/r.json" --plot "$tmp/r.png" >"$tmp/out" 2>"$tmp/err"
check "report exits 0" "[ $? -eq 0 ]"
check "json written" "python3 -c 'import json,sys; d=json.load(open(\"$tmp/r.json\")); sys.exit(0 if d[\"bit_exact\"] and d[\"frames\"]==1800 and d[\"payload_kbps\"]>0 else 1)'"
check "png written" "[ \"\$(head -c 8 $tmp/r.png | od -An -tx1 | tr -d ' ')\" = 89504e470d0a1a0a ]"
check "report names wire rates" "grep -q 'wire IPv6' $tmp/out"

head -c 1000 "$src/tests/data/performance_60s.mimicrec" >"$tmp/cut.mimicrec"
"$bin" --recording "$tmp/cut.mimicrec" --no-progress >/dev/null 2>"$tmp/err"
rc=$?
check "truncated recording exits 1" "[ $rc -eq 1 ]"
check "one error line naming truncation" "[ \$(grep -c '' $tmp/err) -eq 1 ] && grep -q 'mimic-bitrate: error: .*truncated' $tmp/err"

"$bin" --recording "$tmp/missing.mimicrec" --no-progress >/dev/null 2>"$tmp/err"
check "missing recording fails" "[ $? -eq 1 ]"

"$bin" --video /dev/null --no-progress >/dev/null 2>"$tmp/err"
rc=$?
check "video input is a usage error" "[ $rc -eq 2 ] && grep -q 'not yet: needs the sender pipeline' $tmp/err"

"$bin" --synthetic --recording x --no-progress >/dev/null 2>"$tmp/err"
check "two inputs is a usage error" "[ $? -eq 2 ]"
[ $fail -eq 0 ] && echo "mimic_bitrate_test: all passed"
exit $fail
