#!/usr/bin/env bash
# Every shipped study file (scenarios/studies/*.yaml) loads and resolves (`ersa study --check`):
# a study that names a setting, a profile or a file that does not exist fails here, not after a
# researcher has started it. A condition's settings are checked as --set is.
set -u
ersa="$1"; root="$2"; tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0 n=0
for f in "$root"/scenarios/studies/*.yaml; do
  n=$((n + 1))
  if ! "$ersa" study "$f" --check > "$tmp/out" 2> "$tmp/err"; then
    echo "FAIL: $f does not load:"; cat "$tmp/err"; fail=1; continue
  fi
  grep -q "^name: " "$tmp/out" || { echo "FAIL: $f: --check printed no resolved study"; fail=1; }
done
[ $n -ge 1 ] || { echo "FAIL: no study files in $root/scenarios/studies"; fail=1; }
[ $fail = 0 ] && echo "PASS: $n shipped study files load"
exit $fail
