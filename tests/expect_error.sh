#!/usr/bin/env bash
# expect_error.sh PATTERN COMMAND...: passes when COMMAND exits with a non-zero
# status that is not a crash (no signal, status < 128) and its stderr matches
# the extended regular expression PATTERN.
set -u
pattern=$1
shift
err=$("$@" 2>&1 >/dev/null)
status=$?
if [ "$status" -eq 0 ]; then
  echo "FAIL: exited 0; expected an error matching: $pattern"; echo "$err"; exit 1
fi
if [ "$status" -ge 128 ]; then
  echo "FAIL: crashed with status $status"; echo "$err"; exit 1
fi
if ! grep -Eq -- "$pattern" <<<"$err"; then
  echo "FAIL: message does not match: $pattern"; echo "$err"; exit 1
fi
echo "ok (status $status): $(head -n 1 <<<"$err")"
