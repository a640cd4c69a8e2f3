#!/usr/bin/env bash
# For every executable in the bin directory: `--version` prints NAME X.Y.Z;
# the --help columns line up; `--help` prints a usage line and
# exits 0; an unknown flag prints exactly one line on stderr that names the
# program and exits 2; so does a saved-settings file with a bad line, read
# from the default place (~/.config/mimic/PROGRAM.conf, here under a scratch
# XDG_CONFIG_HOME), and it names the file and line. Fails if the directory
# holds no program at all.
set -u
bin_dir=${1:?usage: cli_contract_test.sh BIN_DIR}
config_home=$(mktemp -d)
trap 'rm -rf "$config_home"' EXIT
mkdir -p "$config_home/mimic"
export XDG_CONFIG_HOME=$config_home
checks=3
failures=0
count=0
for exe in "$bin_dir"/*; do
  [ -f "$exe" ] && [ -x "$exe" ] || continue
  name=$(basename "$exe")
  count=$((count + 1))
  out=$(timeout 20 "$exe" --help 2>/dev/null); rc=$?
  if [ $rc -ne 0 ] || ! grep -q "^Usage: $name" <<<"$out"; then
    echo "FAIL $name --help: exit $rc, output did not start with 'Usage: $name'"
    failures=$((failures + 1))
  fi
  out=$(timeout 20 "$exe" --version 2>/dev/null); rc=$?
  if [ $rc -ne 0 ] || ! grep -Eq "^$name [0-9]+\.[0-9]+\.[0-9]+$" <<<"$out"; then
    echo "FAIL $name --version: exit $rc, printed '$out', not '$name X.Y.Z'"
    failures=$((failures + 1))
  fi
  # Help columns line up: every option's text starts in one column.
  cols=$(timeout 20 "$exe" --help 2>/dev/null | sed -n '/^Options:/,/^$/p' | grep '^  -' |
         awk '{ match($0, /^  [^ ]+(, [^ ]+)?( [A-Z][A-Z0-9:\[\]x|.]*)?  +/); if (RLENGTH > 0) print RLENGTH }' |
         sort -u | wc -l)
  if [ "$cols" -gt 1 ]; then
    echo "FAIL $name --help: option texts start in $cols different columns"
    failures=$((failures + 1))
  fi
  err=$(timeout 20 "$exe" --definitely-not-a-flag 2>&1 >/dev/null); rc=$?
  lines=$(printf '%s' "$err" | grep -c '')
  if [ $rc -ne 2 ] || [ "$lines" -ne 1 ] || ! grep -q "^$name: error: " <<<"$err"; then
    echo "FAIL $name --definitely-not-a-flag: exit $rc, $lines stderr line(s): $err"
    failures=$((failures + 1))
  fi
  conf=$config_home/mimic/$name.conf
  printf '# saved settings\nlog-level = warn\nno-such-setting = 1\n' >"$conf"
  err=$(timeout 20 "$exe" 2>&1 >/dev/null); rc=$?
  rm -f "$conf"
  lines=$(printf '%s' "$err" | grep -c '')
  if [ $rc -ne 2 ] || [ "$lines" -ne 1 ] || ! grep -q "^$name: error: $conf:3: " <<<"$err"; then
    echo "FAIL $name with a bad line 3 in $conf: exit $rc, $lines stderr line(s): $err"
    failures=$((failures + 1))
  fi
done
if [ $count -eq 0 ]; then
  echo "FAIL no programs found in $bin_dir"
  exit 1
fi
echo "$((count * checks - failures)) passed, $failures failed ($count programs)"
[ $failures -eq 0 ]
