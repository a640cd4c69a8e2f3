#!/usr/bin/env bash
# An empty passphrase is refused wherever a key can come from: `--key ""`,
# `key =` in a settings file, an empty MIMIC_KEY. mimic-send, mimic-recv and
# mimic-call each exit 2 with exactly one "NAME: error: ..." line naming the
# passphrase, before opening any input, socket or window (so none of the
# cases needs a video or a display), instead of running unencrypted.
set -u
bin=${1:?usage: empty_key_test.sh BIN_DIR}
config_home=$(mktemp -d)
trap 'rm -rf "$config_home"' EXIT
mkdir -p "$config_home/mimic"
export XDG_CONFIG_HOME=$config_home
unset MIMIC_KEY
failures=0
count=0
# check NAME HOW CMD... : CMD exits 2 with one stderr line "NAME: error: ...passphrase..."
check() {
  local name=$1 how=$2; shift 2
  count=$((count + 1))
  local err rc lines
  err=$(timeout 30 "$@" 2>&1 >/dev/null </dev/null); rc=$?
  lines=$(printf '%s' "$err" | grep -c '')
  if [ $rc -ne 2 ] || [ "$lines" -ne 1 ] || ! grep -q "^$name: error: .*passphrase must not be empty" <<<"$err"; then
    echo "FAIL $name ($how): exit $rc (want 2), $lines stderr line(s): $err"
    failures=$((failures + 1))
  fi
}
declare -A args=(
  [mimic-send]="--input synthetic --peer 127.0.0.1:9 --max-frames 30"
  [mimic-recv]="--listen 127.0.0.1:0 --duration 1"
  [mimic-call]="--listen 0 --peer 127.0.0.1:9 --video none.mp4 --headless --duration 1"
)
for name in mimic-send mimic-recv mimic-call; do
  # shellcheck disable=SC2086
  check "$name" '--key ""' "$bin/$name" ${args[$name]} --key ""
  check "$name" '--key=' "$bin/$name" ${args[$name]} --key=
  printf 'key =\n' >"$config_home/mimic/$name.conf"
  check "$name" "key = in $name.conf" "$bin/$name" ${args[$name]}
  rm -f "$config_home/mimic/$name.conf"
  check "$name" 'MIMIC_KEY=""' env MIMIC_KEY= "$bin/$name" ${args[$name]}
done
echo "$((count - failures)) passed, $failures failed"
[ $failures -eq 0 ]
