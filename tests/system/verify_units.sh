#!/usr/bin/env bash
# systemd-analyze verify exits 0 on unknown keys and other mistakes it only warns about, so
# any output at all fails this test.
set -uo pipefail
dir="$1"
cd "$dir" || exit 1
units=(*.service *.target)
out="$(systemd-analyze verify "${units[@]}" 2>&1)"
rc=$?
if [[ $rc -ne 0 || -n "$out" ]]; then
  echo "systemd-analyze verify failed (exit $rc) on ${units[*]}:"
  echo "$out"
  exit 1
fi
echo "verified: ${units[*]}"
