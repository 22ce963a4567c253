#!/usr/bin/env bash
# How long `panoprep check` takes on the sample's drop and how that grows
# with scenes: the drop's five scenes repeated to 5, 10 and 20, checked one
# scene at a time (--jobs 1) and as many as the machine allows (--jobs 0).
# One line a case: scenes, jobs, wall seconds, peak resident MB.
# Usage: bench/check_scaling.sh PANOPREP [DETAIL] [WORK_DIR]   (DETAIL 0.02 by default; 1 is the full plaza)
set -euo pipefail
bin=$1
detail=${2:-0.02}
work=${3:-$(mktemp -d /tmp/panoprep-check-bench.XXXXXX)}
"$bin" sample "$work/s" --detail "$detail" -q >/dev/null
echo "check scaling: sample at detail $detail, $(nproc) cores"
for n in 5 10 20; do
  python3 - "$work/s/drop.json" "$work/s/drop_$n.json" "$n" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
base, n = m["scenes"], int(sys.argv[3])
m["scenes"] = [dict(base[i % len(base)], name="%s_%d" % (base[i % len(base)]["name"], i)) for i in range(n)]
json.dump(m, open(sys.argv[2], "w"), indent=1)
PY
  for jobs in 1 0; do
    /usr/bin/time -f "%e %M" -o "$work/time.txt" "$bin" check "$work/s/drop_$n.json" --report-dir "$work/r_${n}_$jobs" \
      --jobs "$jobs" -q >/dev/null || [[ $? -eq 1 ]]
    read -r secs kb < <(tail -n 1 "$work/time.txt")
    printf 'scenes %3d  jobs %s  %7.1f s  peak %6.0f MB\n' "$n" "$([[ $jobs == 0 ]] && echo auto || echo "$jobs")" "$secs" "$((kb / 1024))"
  done
done
