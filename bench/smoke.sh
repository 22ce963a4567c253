#!/usr/bin/env bash
# A benchmark harness run at a tiny size, so that it cannot rot between the
# runs that measure: it must exit 0 and print a line matching each pattern
# (its rows). Nothing is timed here. Usage: smoke.sh 'RE1;RE2;...' COMMAND [ARGS...]
set -uo pipefail
patterns=$1
shift
out=$("$@" 2>&1)
rc=$?
if [[ $rc != 0 ]]; then
  tail -n 30 <<<"$out"
  echo "exit $rc from: $*" >&2
  exit 1
fi
IFS=';' read -ra res <<<"$patterns"
for re in "${res[@]}"; do
  if ! grep -Eq -- "$re" <<<"$out"; then
    tail -n 30 <<<"$out"
    echo "no line matches '$re' in the output of: $*" >&2
    exit 1
  fi
done
