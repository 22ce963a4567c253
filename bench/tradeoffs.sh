#!/usr/bin/env bash
# The sweeps behind docs/tradeoffs.md, on the sample: depth-map resolution x
# encoding, faces (culled, against the dense mesh), probe-image width,
# probes, and visibility x supersampling, each scored leave one out (probe
# images IMAGE_WIDTH wide; the image-width sweep on images 4 x as wide);
# then the wrong-visibility table of panoprep_bench_visibility. Writes each
# sweep's CSV and Pareto plot into OUT_DIR, the curves into
# OUT_DIR/curves.svg (bench/tradeoffs_plot.py), and prints the CSVs.
# Usage: bench/tradeoffs.sh BUILD_DIR [DETAIL=0.1] [IMAGE_WIDTH=512] [OUT_DIR]
set -euo pipefail
build=$1
detail=${2:-0.1}
width=${3:-512}
out=${4:-$(mktemp -d /tmp/panoprep-tradeoffs.XXXXXX)}
bin=$build/bin/panoprep
s=$out/sample
"$bin" sample "$s" --detail "$detail" --reference-width "$width" -q >/dev/null
echo "tradeoffs: sample at detail $detail, probe images $width px, $(nproc) cores, in $out"
sweep() {
  local name=$1 mesh=$2 layout=${LAYOUT:-$s/plaza.json}
  shift 2
  local t0=$SECONDS
  "$bin" sweep "$mesh" --layout "$layout" --out "$out/$name" -q "$@" >/dev/null
  echo "--- $name ($((SECONDS - t0)) s): $*"
  cat "$out/$name/sweep.csv"
}
sweep depth "$s/plaza_low.glb" --param depth-res=256,512,1024,2048,4096 --param depth-encoding=f32,f16,u16,rgba8
sweep faces "$s/plaza_dense.glb" --dense "$s/plaza_dense.glb" --param faces=250,500,1000,2000,4000,8000 \
  --param cull=on --param depth-res=2048
"$bin" sample "$s-wide" --detail "$detail" --reference-width $((4 * width)) -q >/dev/null
LAYOUT=$s-wide/plaza.json sweep image2k "$s-wide/plaza_low.glb" \
  --param image-width=$((width / 2)),$width,$((2 * width)),$((4 * width))
sweep probes "$s/plaza_low.glb" --param probes=2,3,4,5,6,7
sweep visibility "$s/plaza_low.glb" --param visibility=depth,ray --param spp=1,2
/usr/bin/python3 "$(dirname "$0")/tradeoffs_plot.py" "$out" "$out/curves.svg"
echo "--- wrong visibility (panoprep_bench_visibility $detail 512 4096)"
"$build/bin/panoprep_bench_visibility" "$detail" 512 4096 | sed 's/ (leak [0-9.]*, hidden [0-9.]*)//g'
