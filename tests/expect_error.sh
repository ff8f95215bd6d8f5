#!/usr/bin/env bash
# expect_error.sh [--success] PATTERN COMMAND...: passes when COMMAND exits
# with a non-zero status that is not a crash (no signal, status < 128), or
# with --success exits 0, and its stderr (its lines joined by spaces) matches
# the extended regular expression PATTERN.
set -u
success=0
if [ "$1" = "--success" ]; then success=1; shift; fi
pattern=$1
shift
err=$("$@" 2>&1 >/dev/null)
status=$?
if [ "$success" -eq 1 ]; then
  if [ "$status" -ne 0 ]; then echo "FAIL: exited $status; expected success"; echo "$err"; exit 1; fi
elif [ "$status" -eq 0 ]; then
  echo "FAIL: exited 0; expected an error matching: $pattern"; echo "$err"; exit 1
fi
if [ "$status" -ge 128 ]; then
  echo "FAIL: crashed with status $status"; echo "$err"; exit 1
fi
if ! tr '\n' ' ' <<<"$err" | grep -Eq -- "$pattern"; then
  echo "FAIL: message does not match: $pattern"; echo "$err"; exit 1
fi
echo "ok (status $status): $(head -n 1 <<<"$err")"
