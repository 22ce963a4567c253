#!/usr/bin/env bash
# Frame times of the WebGL2 preview in headless Chromium (SwiftShader here;
# a GPU where the browser has one): the sample's low-poly plaza with its 7
# probes, a 360 frame of 2048 x 1024 (six 1024 faces and the equirect pass)
# and one eye of a headset, 1832 x 1920 at 100 degrees (two make a frame).
# Each the mean of 3 frames after a warm-up. One line a case.
# Usage: bench/preview_bench.sh PANOPREP [DETAIL] [WORK_DIR]
set -euo pipefail
bin=$1
detail=${2:-1}
work=${3:-$(mktemp -d /tmp/panoprep-preview-bench.XXXXXX)}
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$bin" sample "$work/s" --detail "$detail" --reference-width 1024 -q >/dev/null
"$bin" preview "$work/s/plaza_low.glb" --layout "$work/s/plaza.json" -o "$work/site" -q
faces=$("$bin" info "$work/s/plaza_low.glb" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["faces"])')
cat >"$work/cases.json" <<'JSON'
[{"query": "at=4,1.6,4&capture=equirect&width=2048&frames=3"},
 {"query": "at=4,1.6,4&capture=equirect&width=2048&frames=3&mode=probe-index"},
 {"query": "at=4,1.6,4&capture=pinhole&width=1832&height=1920&fov=100&frames=3"}]
JSON
echo "preview bench: sample at detail $detail, low-poly of $faces faces, 7 probes, $(nproc) cores, SwiftShader"
node "$src/tests/tools/preview_capture.js" "$work/site" "$work/cases.json"
