#!/usr/bin/env bash
# End-to-end tests of the panoprep program: exit codes, outputs, and error
# messages against golden files (tests/cli/golden; $DIR stands for the
# scratch folder). Usage: cli_test.sh PANOPREP SOURCE_DIR CASE
set -u
bin=$1
src=$2
case_name=$3
golden="$src/tests/cli/golden"
# shellcheck source=tests/cli/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
# Progress shows from the start here: the cases assert its lines on small inputs.
export PANOPREP_PROGRESS_AFTER=0
# same_as GOLDEN FILE: FILE (with $DIR written as \$DIR) equals the golden one.
same_as() {
  local normalised
  normalised=$(sed "s#$DIR#\$DIR#g" "$2")
  [[ "$normalised" == "$(cat "$golden/$1")" ]] || fail "$2 differs from golden/$1:
--- got
$normalised
--- expected
$(cat "$golden/$1")"
}
# scene_count REPORT: the scenes in a check or merge report.
scene_count() { python3 -c 'import json, sys; print(len(json.load(open(sys.argv[1]))["scenes"]))' "$1"; }
cube_obj() {
  cat >"$1" <<'OBJ'
v 0 0 0
v 1 0 0
v 0 1 0
v 1 1 0
v 0 0 1
v 1 0 1
v 0 1 1
v 1 1 1
f 1 3 4 2
f 5 6 8 7
f 1 2 6 5
f 3 7 8 4
f 1 5 7 3
f 2 4 8 6
OBJ
}

case "$case_name" in
  info_json)
    cube_obj "$DIR/cube.obj"
    run 0 info --json "$DIR/cube.obj"
    same_as info_cube.json "$DIR/stdout"
    ;;
  info_text)
    cube_obj "$DIR/cube.obj"
    run 0 info "$DIR/cube.obj"
    same_as info_cube.txt "$DIR/stdout"
    ;;
  info_missing_file)
    run 3 info "$DIR/missing.glb"
    same_as info_missing_file.txt "$DIR/stderr"
    ;;
  info_malformed)
    printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 5\n' >"$DIR/bad.obj"
    run 3 info "$DIR/bad.obj"
    same_as info_malformed.txt "$DIR/stderr"
    printf 'glTF\x02\x00\x00\x00\xff\xff\x00\x00' >"$DIR/bad.glb"
    run 3 info --json "$DIR/bad.glb"
    same_as info_truncated_glb.txt "$DIR/stderr"
    [[ ! -s "$DIR/stdout" ]] || fail "an input error printed a result"
    ;;
  info_unknown_extension)
    echo x >"$DIR/m.fbx"
    run 3 info "$DIR/m.fbx"
    same_as info_unknown_extension.txt "$DIR/stderr"
    ;;
  usage_errors)
    run 2 frobnicate
    run 2 info
    run 2 info --no-such-flag x.obj
    run 2
    run 2 demo "$DIR/d" --detail 99
    ;;
  help)
    run 0 --help
    grep -q "info" "$DIR/stdout" || fail "--help does not list info"
    for c in info convert bake-depth bake-reference render silhouette score author-fallback clean decimate demo sample check merge sweep; do run 0 "$c" --help; done
    ;;
  quiet)
    cube_obj "$DIR/cube.obj"
    echo "l 1 2" >>"$DIR/cube.obj"
    run 0 info "$DIR/cube.obj"
    grep -q "warning: .*skipped 1 line" "$DIR/stderr" || fail "no warning for the skipped line: $(cat "$DIR/stderr")"
    run 0 info -q "$DIR/cube.obj"
    [[ ! -s "$DIR/stderr" ]] || fail "-q still printed: $(cat "$DIR/stderr")"
    ;;
  convert)
    cube_obj "$DIR/cube.obj"
    for ext in glb gltf ply off stl obj; do
      run 0 convert "$DIR/cube.obj" "$DIR/c.$ext"
      run 0 info --json "$DIR/c.$ext"
      grep -q '"faces": 12' "$DIR/stdout" || fail "$ext lost faces"
    done
    run 3 convert "$DIR/missing.obj" "$DIR/out.glb"
    [[ ! -e "$DIR/out.glb" ]] || fail "a failed convert left an output"
    run 3 convert "$DIR/cube.obj" "$DIR/no/such/dir/out.glb"
    grep -q "out.glb: cannot write" "$DIR/stderr" || fail "unwritable output not named: $(cat "$DIR/stderr")"
    ;;
  bake_and_render)
    run 0 sample "$DIR/s" --detail 0.02 --reference-width 0 -q  # its own references below; plaza.json has none
    run 0 bake-reference "$DIR/s/plaza_dense.glb" --layout "$DIR/s/plaza.json" --out-dir "$DIR/ref" --width 64 --spp 1 --ao-rays 1 -q
    [[ -s "$DIR/ref/p0.exr" && -s "$DIR/ref/views/view_0.exr" && -s "$DIR/ref/layout.json" ]] || fail "bake-reference outputs missing"
    for enc in f32 f16 u16 rgba8; do
      run 0 bake-depth "$DIR/s/plaza_low.glb" --layout "$DIR/ref/layout.json" --out-dir "$DIR/depth_$enc" --res 64 --encoding $enc -q
    done
    [[ -s "$DIR/depth_u16/p0.png" && -s "$DIR/depth_f16/p0.exr" ]] || fail "bake-depth outputs missing"
    run 0 bake-depth "$DIR/s/plaza_low.glb" --layout "$DIR/ref/layout.json" --out-dir "$DIR/cube" --kind cubemap --res 16 -q
    # The dense scene's depth as the images' scene depth: "scene_depth" beside the low-poly "depth", and render uses both.
    run 0 bake-depth "$DIR/s/plaza_dense.glb" --layout "$DIR/depth_f32/layout.json" --out-dir "$DIR/scene" --res 64 \
      --scene-depth -q
    grep -q '"scene_depth": "p0.exr"' "$DIR/scene/layout.json" || fail "bake-depth --scene-depth: $(cat "$DIR/scene/layout.json")"
    grep -q '"depth": "../depth_f32/p0.exr"' "$DIR/scene/layout.json" || fail "bake-depth --scene-depth lost depth"
    run 0 render "$DIR/s/plaza_low.glb" --layout "$DIR/scene/layout.json" --at -6,1.6,7.4 -o "$DIR/scene.exr" \
      --width 64 --blend 3 --reproject 0.1 -q
    run 2 render "$DIR/s/plaza_low.glb" --layout "$DIR/scene/layout.json" --at -6,1.6,7.4 -o "$DIR/x.exr" --reproject 1.5
    # A mountain face 70 km away: f16 cannot hold it (exit 2, the probe and
    # the distance named, nothing written); u16 can.
    printf 'v 70000 -70000 -70000\nv 70000 70000 -70000\nv 70000 70000 70000\nv 70000 -70000 70000\nf 1 2 3\nf 1 3 4\n' \
      >"$DIR/far.obj"
    echo '{"version": 1, "probes": [{"name": "mast", "position": [0, 30, 0]}]}' >"$DIR/far.json"
    run 2 bake-depth "$DIR/far.obj" --layout "$DIR/far.json" --out-dir "$DIR/far_f16" --res 64 --encoding f16
    grep -Eq "probe mast: a surface [0-9.e+]+ m away is beyond f16's largest value \(65504 m\): use f32 or u16" \
      "$DIR/stderr" || fail "f16 overflow: $(cat "$DIR/stderr")"
    [[ ! -e "$DIR/far_f16" ]] || fail "a refused bake left files"
    run 0 bake-depth "$DIR/far.obj" --layout "$DIR/far.json" --out-dir "$DIR/far_u16" --res 64 --encoding u16 -q
    for mode in shaded probe-index visible-count incidence uv fallback; do
      run 0 render "$DIR/s/plaza_low.glb" --layout "$DIR/depth_u16/layout.json" --at -6,1.6,7.4 -o "$DIR/r_$mode.exr" \
        --width 64 --mode $mode --report "$DIR/r_$mode.json"
      grep -q '"seconds_render"' "$DIR/r_$mode.json" || fail "render report lacks seconds_render"
    done
    run 0 render "$DIR/s/plaza_low.glb" --layout "$DIR/cube/layout.json" --probe p1 -o "$DIR/cube.png" --width 64 -q
    run 0 render "$DIR/s/plaza_low.glb" --layout "$DIR/ref/layout.json" --probe p1 -o "$DIR/pin.png" --camera pinhole \
      --width 48 --visibility ray --ipd 0.064 --exclude p1,p2 -q
    run 0 info "$DIR/s/plaza_low.glb" -q
    # Usage and input errors.
    run 2 render "$DIR/s/plaza_low.glb" --layout "$DIR/ref/layout.json" -o "$DIR/x.exr"
    run 2 render "$DIR/s/plaza_low.glb" --layout "$DIR/ref/layout.json" --probe nope -o "$DIR/x.exr"
    run 2 render "$DIR/s/plaza_low.glb" --layout "$DIR/ref/layout.json" --at 1,2 -o "$DIR/x.exr"
    run 2 bake-depth "$DIR/s/plaza_low.glb" --layout "$DIR/ref/layout.json" --out-dir "$DIR/d" --encoding f8
    echo '{"version":1,"probes":[{"name":"a","position":[0,1,0],"colour":"x.exr"}]}' >"$DIR/bad.json"
    run 3 bake-depth "$DIR/s/plaza_low.glb" --layout "$DIR/bad.json" --out-dir "$DIR/d"
    same_as bake_bad_layout.txt "$DIR/stderr"
    echo '{"version":1,"probes":[{"name":"a","position":[0,1,0],"color":"missing.exr"}]}' >"$DIR/missing.json"
    run 3 render "$DIR/s/plaza_low.glb" --layout "$DIR/missing.json" --probe a -o "$DIR/x.exr"
    same_as render_missing_image.txt "$DIR/stderr"
    [[ ! -e "$DIR/x.exr" ]] || fail "a failed render left an output"
    run 0 author-fallback "$DIR/s/plaza_low.glb" --dense "$DIR/s/plaza_dense.glb" --layout "$DIR/s/plaza.json" -o "$DIR/fb.glb" -q
    run 0 info --json "$DIR/fb.glb"
    grep -q '"colors": true' "$DIR/stdout" || fail "author-fallback wrote no colours"
    run 2 author-fallback "$DIR/s/plaza_low.glb" --dense "$DIR/s/plaza_dense.glb" --layout "$DIR/s/plaza.json" -o "$DIR/fb.stl"
    # Scores: the low mesh against the dense one, and against the probes.
    run 0 silhouette "$DIR/s/plaza_dense.glb" "$DIR/s/plaza_low.glb" --layout "$DIR/s/plaza.json" --report "$DIR/sil.json" \
      --width 64 --images "$DIR/sil" -q
    grep -q '"contour_chamfer_deg"' "$DIR/sil.json" || fail "silhouette report lacks contour_chamfer_deg"
    [[ -s "$DIR/sil/view0_diff.png" && -s "$DIR/sil/view0_contours.png" ]] || fail "silhouette images missing"
    # Charged to pieces: the report lists the largest shares (at most 3).
    run 0 silhouette "$DIR/s/plaza_dense.glb" "$DIR/s/plaza_low.glb" --layout "$DIR/s/plaza.json" --report "$DIR/pieces.json" \
      --width 64 --pieces 3
    grep -q '^progress: 100% (silhouette)$' "$DIR/stderr" || fail "silhouette showed no progress: $(cat "$DIR/stderr")"
    grep -q '"unattributed"' "$DIR/pieces.json" || fail "silhouette --pieces report lacks unattributed"
    [[ $(grep -c '"piece":' "$DIR/pieces.json") -ge 1 && $(grep -c '"piece":' "$DIR/pieces.json") -le 3 ]] ||
      fail "silhouette --pieces 3 listed $(grep -c '"piece":' "$DIR/pieces.json") pieces"
    grep -q '^  piece [0-9]* ([0-9]* faces, centre' "$DIR/stdout" || fail "silhouette --pieces printed no piece"
    run 2 silhouette "$DIR/s/plaza_dense.glb" "$DIR/s/plaza_low.glb" --layout "$DIR/s/plaza.json" --report "$DIR/p0.json" \
      --pieces 0
    run 0 silhouette "$DIR/s/plaza_dense.glb" "$DIR/s/plaza_dense.glb" --layout "$DIR/s/plaza.json" --report "$DIR/self.json" \
      --width 64 --max-wrong-surface 0 --max-coverage-error 0 --max-contour-chamfer-deg 0 -q
    run 1 silhouette "$DIR/s/plaza_dense.glb" "$DIR/s/plaza_low.glb" --layout "$DIR/s/plaza.json" --report "$DIR/sil2.json" \
      --width 64 --max-wrong-surface 0 -q
    run 0 score "$DIR/s/plaza_low.glb" --layout "$DIR/depth_u16/layout.json" --report "$DIR/score.json" --images "$DIR/sc" -q
    grep -q '"ws_psnr_db"' "$DIR/score.json" || fail "score report lacks ws_psnr_db"
    [[ -s "$DIR/sc/p0.exr" && -s "$DIR/sc/p0_error.png" ]] || fail "score images missing"
    run 1 score "$DIR/s/plaza_low.glb" --layout "$DIR/depth_u16/layout.json" --report "$DIR/score2.json" --leave-one-out \
      --min-ws-psnr 99 -q
    run 3 score "$DIR/s/plaza_low.glb" --layout "$DIR/s/plaza.json" --report "$DIR/score3.json"
    grep -q "plaza.json: no probe has a colour image" "$DIR/stderr" || fail "score without images: $(cat "$DIR/stderr")"
    # A sweep: 2 x 2 settings, a row each, the last parameter varying fastest.
    run 0 sweep "$DIR/s/plaza_low.glb" --layout "$DIR/ref/layout.json" --dense "$DIR/s/plaza_dense.glb" \
      --param probes=2,3 --param depth-res=32,64 --out "$DIR/sw"
    grep -q '^progress: 100% (sweep)$' "$DIR/stderr" || fail "sweep showed no progress: $(cat "$DIR/stderr")"
    ! grep -q '(score)$' "$DIR/stderr" || fail "sweep showed its scores' own progress: $(cat "$DIR/stderr")"
    [[ "$(head -1 "$DIR/sw/sweep.csv")" == "probes,depth-res,seconds,peak_mb,faces,ws_psnr_db,wrong_surface,contour_chamfer_deg,fallback_fraction" ]] ||
      fail "sweep.csv header: $(head -1 "$DIR/sw/sweep.csv")"
    [[ "$(cut -d, -f1,2 "$DIR/sw/sweep.csv" | tail -4 | tr '\n' ' ')" == "2,32 2,64 3,32 3,64 " ]] || fail "sweep rows: $(cat "$DIR/sw/sweep.csv")"
    [[ $(grep -c '<circle' "$DIR/sw/sweep.svg") -eq 4 ]] || fail "sweep.svg: not 4 settings"
    # Culling alone drops faces no probe or view sees: fewer faces, the same
    # image, and from the silhouette's own walk samples, which culling did
    # not look from, next to no error (no ring: docs/decimation.md).
    run 0 sweep "$DIR/s/plaza_dense.glb" --layout "$DIR/ref/layout.json" --dense "$DIR/s/plaza_dense.glb" \
      --param cull=off,on --param probes=2 --param depth-res=32 --out "$DIR/swc" -q
    mapfile -t cull_rows < <(tail -n 2 "$DIR/swc/sweep.csv")
    [[ "$(cut -d, -f1-3,7-9 <<<"${cull_rows[0]}")" == off,2,32,*,0,0 && "$(cut -d, -f1-3 <<<"${cull_rows[1]}")" == on,2,32 ]] ||
      fail "sweep cull rows: $(cat "$DIR/swc/sweep.csv")"
    [[ "$(cut -d, -f7 <<<"${cull_rows[0]}")" == "$(cut -d, -f7 <<<"${cull_rows[1]}")" ]] ||
      fail "sweep cull=on changed the image: $(cat "$DIR/swc/sweep.csv")"
    python3 -c 'import sys; w, c = map(float, sys.argv[1].split(",")[7:9]); assert w < 1e-5 and c < 1e-3, (w, c)' "${cull_rows[1]}" ||
      fail "sweep cull=on: silhouette error: $(cat "$DIR/swc/sweep.csv")"
    [[ $(cut -d, -f6 <<<"${cull_rows[1]}") -lt $(cut -d, -f6 <<<"${cull_rows[0]}") ]] ||
      fail "sweep cull=on dropped no face: $(cat "$DIR/swc/sweep.csv")"
    # ... the faces decimate --cull drops with nothing to collapse (both weld first).
    run 0 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/swc/culled.glb" --faces 1000000 --layout "$DIR/ref/layout.json" \
      --cull --report "$DIR/swc/culled.json" -q
    [[ "$(cut -d, -f6 <<<"${cull_rows[1]}")" == "$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["output_faces"])' "$DIR/swc/culled.json")" ]] ||
      fail "sweep cull=on kept other faces than decimate --cull: $(cat "$DIR/swc/sweep.csv") $(cat "$DIR/swc/culled.json")"
    run 2 sweep "$DIR/s/plaza_low.glb" --layout "$DIR/ref/layout.json" --param cull=yes --out "$DIR/sw2"
    grep -q "cull: 'yes' (off | on)" "$DIR/stderr" || fail "sweep: bad cull value not named"
    run 2 sweep "$DIR/s/plaza_low.glb" --layout "$DIR/ref/layout.json" --param probe=2 --out "$DIR/sw2"
    grep -q "unknown parameter 'probe'" "$DIR/stderr" || fail "sweep: unknown parameter not named"
    run 2 sweep "$DIR/s/plaza_low.glb" --layout "$DIR/ref/layout.json" --param probes=1 --out "$DIR/sw2"
    [[ ! -e "$DIR/sw2" ]] || fail "a refused sweep left output"
    run 3 sweep "$DIR/s/plaza_low.glb" --layout "$DIR/s/plaza.json" --param spp=1 --out "$DIR/sw3"
    ! find "$DIR" -name '*.tmp*' | grep -q . || fail "temporary files left behind"
    ;;
  clean_and_decimate)
    run 0 sample "$DIR/s" --detail 0.05 -q
    run 0 clean "$DIR/s/plaza_dense.glb" -o "$DIR/clean.glb" --report "$DIR/clean.json" -q
    grep -q '"welded_vertices"' "$DIR/clean.json" || fail "clean report"
    python3 - "$DIR/clean.json" <<'PY' || fail "clean report lacks the topology left"
import json, sys
t = json.load(open(sys.argv[1]))["topology"]
assert all(k in t for k in ("components", "border_edges", "non_manifold_edges", "non_manifold_vertices")), t
assert t["components"] > 1, t
PY
    run 0 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/d.glb" --faces 500 --layout "$DIR/s/plaza.json" --report "$DIR/d.json" -q
    for k in input_faces output_faces max_error_deg seconds; do grep -q "\"$k\"" "$DIR/d.json" || fail "decimate report lacks $k"; done
    run 0 info --json "$DIR/d.glb"
    faces=$(grep -o '"faces": [0-9]*' "$DIR/stdout" | grep -o '[0-9]*')
    [[ $faces -le 500 ]] || fail "decimate --faces 500 gave $faces faces"
    for k in passes non_manifold_vertices_split stage_seconds peak_memory_mb; do grep -q "\"$k\"" "$DIR/d.json" || fail "decimate report lacks $k"; done
    run 0 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/p.glb" --faces 500 --provenance "$DIR/p.json" -q
    python3 - "$DIR/p.json" "$DIR/d.json" <<'PY' || fail "provenance does not list every input face once"
import json, sys
p = json.load(open(sys.argv[1])); d = json.load(open(sys.argv[2]))
ids = [s for lst in p["sources"] for s in lst]
assert len(p["sources"]) == p["output_faces"] <= 500, (len(p["sources"]), p["output_faces"])
assert all(lst for lst in p["sources"]), "an output face with no source"
assert len(ids) == len(set(ids)), "a source listed twice"
assert len(ids) <= d["input_faces"] and max(ids) < d["input_faces"], (len(ids), d["input_faces"])
PY
    run 0 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/r.glb" --ratio 0.02 -q
    [[ ! -s "$DIR/stderr" ]] || fail "decimate -q still printed: $(cat "$DIR/stderr")"
    # Long work shows progress: plain lines in a log, the last at 100 %.
    run 0 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/r.glb" --ratio 0.02
    grep -q '^progress: 100% (decimation)$' "$DIR/stderr" || fail "decimate showed no progress: $(cat "$DIR/stderr")"
    # Work shorter than the delay (a minute here) shows none.
    PANOPREP_PROGRESS_AFTER=60 run 0 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/r.glb" --ratio 0.02
    ! grep -q 'progress' "$DIR/stderr" || fail "short work showed progress: $(cat "$DIR/stderr")"
    # -v shows what each stage was given and achieved.
    run 0 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/v.glb" --faces 500 --layout "$DIR/s/plaza.json" --cull -v
    for k in 'CleanReport\[' 'CullOptions\[' 'CullReport\[[0-9]+ of ' 'DecimateOptions\[faces <= 500, ' \
      'viewing ViewingRegion\[[0-9]+ points' 'DecimateResult\[[0-9]+ -> [0-9]+ faces'; do
      grep -Eq "$k" "$DIR/stderr" || fail "decimate -v does not show $k: $(cat "$DIR/stderr")"
    done
    run 0 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/c.glb" --ratio 0.02 --layout "$DIR/s/plaza.json" --cull \
      --cull-samples 4 --report "$DIR/c.json" -q
    grep -q '"hidden_faces"' "$DIR/c.json" && grep -q '"hidden_dropped"' "$DIR/c.json" && grep -q '"group_rays"' "$DIR/c.json" ||
      fail "decimate --cull report lacks the cull block"
    run 0 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/c.glb" --ratio 0.02 --layout "$DIR/s/plaza.json" --cull --cull-samples 4
    grep -q '^progress: 100% (culling)$' "$DIR/stderr" || fail "culling showed no progress: $(cat "$DIR/stderr")"
    run 2 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/x.glb" --ratio 0.02 --cull
    # Culling is the default with a layout, off with --no-cull and without one.
    run 0 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/d.glb" --ratio 0.02 --layout "$DIR/s/plaza.json" \
      --cull-samples 4 --report "$DIR/d.json"
    grep -q '"hidden_faces"' "$DIR/d.json" || fail "decimate with a layout did not cull"
    grep -Eq '; culled [0-9]+ hidden faces in [0-9.]+ s$' "$DIR/stdout" || fail "no cull summary: $(cat "$DIR/stdout")"
    cmp -s "$DIR/d.glb" "$DIR/c.glb" || fail "the default with a layout differs from --cull"
    run 0 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/n.glb" --ratio 0.02 --layout "$DIR/s/plaza.json" --no-cull \
      --report "$DIR/n.json"
    ! grep -q '"hidden_faces"' "$DIR/n.json" || fail "--no-cull culled"
    ! grep -q 'culled' "$DIR/stdout" || fail "--no-cull said it culled"
    run 0 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/n2.glb" --ratio 0.02 --report "$DIR/n2.json"
    ! grep -q '"hidden_faces"' "$DIR/n2.json" || fail "decimate without a layout culled"
    run 2 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/x.glb" --ratio 0.02 --layout "$DIR/s/plaza.json" --cull --no-cull
    run 0 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/e.glb" --max-error-deg 0.05 -q
    run 2 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/x.glb"
    run 2 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/x.glb" --faces 10 --ratio 0.5
    run 3 decimate "$DIR/missing.glb" -o "$DIR/x.glb" --faces 10
    [[ ! -e "$DIR/x.glb" ]] || fail "a failed decimate left an output"
    # --ratio 0 is named as the problem; --max-error-deg 0 is a lossless
    # reduction (the cube's quads are already its 12 triangles; a
    # tessellated face is flattened, its bump kept).
    run 2 decimate "$DIR/s/plaza_dense.glb" -o "$DIR/x.glb" --ratio 0
    same_as decimate_ratio_zero.txt "$DIR/stderr"
    cube_obj "$DIR/cube.obj"
    run 0 decimate "$DIR/cube.obj" -o "$DIR/cube0.obj" --max-error-deg 0 --report "$DIR/cube0.json" -q
    python3 - "$DIR/cube0.json" <<'PY' || fail "decimate --max-error-deg 0 of a cube: $(cat "$DIR/cube0.json")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["output_faces"] == 12 and r["max_error_deg"] == 0, r
PY
    # --shells union: two cubes overlapping (one through the other's side)
    # are one closed piece; every output face stands for some of the 12
    # quads, and each quad is listed.
    python3 - "$DIR/cube.obj" "$DIR/ell.obj" <<'PY'
import sys
lines = open(sys.argv[1]).read().split("\n")
v = [[float(x) for x in l.split()[1:]] for l in lines if l.startswith("v ")]
f = [l for l in lines if l.startswith("f ")]
out = ["v %g %g %g" % tuple(p) for p in v] + ["v %g %g %g" % (p[0] + 0.5, p[1] + 0.25, p[2] + 0.25) for p in v]
out += f + ["f " + " ".join(str(int(i) + 8) for i in l.split()[1:]) for l in f]
open(sys.argv[2], "w").write("\n".join(out) + "\n")
PY
    run 0 decimate "$DIR/ell.obj" -o "$DIR/ell0.obj" --max-error-deg 0 --report "$DIR/ell0.json" -q
    run 0 decimate "$DIR/ell.obj" -o "$DIR/ell1.obj" --max-error-deg 0 --shells union --report "$DIR/ell1.json" \
      --provenance "$DIR/ell1_prov.json"
    grep -q '; shells: 1 unions, 0 wraps (' "$DIR/stdout" || fail "no shells summary: $(cat "$DIR/stdout")"
    python3 - "$DIR/ell0.json" "$DIR/ell1.json" "$DIR/ell1_prov.json" <<'PY' || fail "decimate --shells union: $(cat "$DIR/ell1.json")"
import json, sys
plain, shelled, prov = (json.load(open(p)) for p in sys.argv[1:])
assert plain["output_faces"] == 24 and "shells" not in plain, plain
sh = shelled["shells"]
assert sh["unions"] == 1 and sh["pieces_united"] == 2 and sh["faces_replaced"] == 24, shelled
assert sh["shells_not_better"] == 0, shelled  # no face target: every shell made is kept
assert len(prov["sources"]) == shelled["output_faces"] and all(prov["sources"]), prov
assert sorted(set(s for l in prov["sources"] for s in l)) == list(range(12)), prov
PY
    run 2 decimate "$DIR/ell.obj" -o "$DIR/x.obj" --max-error-deg 0 --shells all
    # A row of 20 small cubes before the plaza's probes, at 24 faces: edge
    # collapse cannot join them, so most go whole, and decimate says that
    # --shells wrap exists; with it, the wrap's angle and offset follow the
    # budget (sqrt(41,253 deg^2 / 24) and a tenth of it).
    python3 - "$DIR/cube.obj" "$DIR/row.obj" <<'PY'
import sys
lines = open(sys.argv[1]).read().split("\n")
v = [[float(x) for x in l.split()[1:]] for l in lines if l.startswith("v ")]
f = [[int(i) for i in l.split()[1:]] for l in lines if l.startswith("f ")]
out, faces = [], []
for k in range(20):
    out += ["v %g %g %g" % (0.1 * p[0] + 0.3 * k - 3, 0.1 * p[1] + 1, 0.1 * p[2] - 3) for p in v]
    faces += ["f " + " ".join(str(i + k * len(v)) for i in t) for t in f]
open(sys.argv[2], "w").write("\n".join(out + faces) + "\n")
PY
    run 0 decimate "$DIR/row.obj" -o "$DIR/row0.obj" --faces 24 --layout "$DIR/s/plaza.json" --report "$DIR/row0.json"
    grep -q 'pieces were removed whole at this budget; --shells wrap' "$DIR/stderr" ||
      fail "decimate did not name --shells wrap: $(cat "$DIR/stderr")"
    run 0 decimate "$DIR/row.obj" -o "$DIR/row1.obj" --faces 24 --layout "$DIR/s/plaza.json" --shells wrap \
      --report "$DIR/row1.json"
    ! grep -q 'pieces were removed whole' "$DIR/stderr" || fail "decimate --shells wrap still named it: $(cat "$DIR/stderr")"
    python3 - "$DIR/row0.json" "$DIR/row1.json" <<'PY' || fail "decimate --shells wrap of a row: $(cat "$DIR/row1.json")"
import json, math, sys
plain, shelled = (json.load(open(p)) for p in sys.argv[1:])
assert plain["pieces_removed"] >= 10 and "shells" not in plain, plain
sh = shelled["shells"]
assert abs(sh["wrap_angle_deg"] - math.sqrt(4 * math.pi * (180 / math.pi) ** 2 / 24)) < 1e-9, sh
assert abs(sh["offset_angle_deg"] - sh["wrap_angle_deg"] / 10) < 1e-12, sh
assert sh["wraps"] + sh["wraps_not_smaller"] >= 1 and shelled["output_faces"] <= 24, shelled
PY
    python3 - "$DIR/grid.obj" <<'PY'
import sys
n = 6  # a 6 x 6 grid of quads, its centre vertex raised
v = ["v %d %g %d" % (i, 0.5 if (i, j) == (3, 3) else 0, j) for j in range(n + 1) for i in range(n + 1)]
f = []
for j in range(n):
    for i in range(n):
        a = j * (n + 1) + i + 1
        f += ["f %d %d %d" % (a, a + n + 1, a + 1), "f %d %d %d" % (a + 1, a + n + 1, a + n + 2)]
open(sys.argv[1], "w").write("\n".join(v + f) + "\n")
PY
    run 0 decimate "$DIR/grid.obj" -o "$DIR/grid0.obj" --max-error-deg 0 --report "$DIR/grid0.json" -q
    python3 - "$DIR/grid0.json" "$DIR/grid0.obj" <<'PY' || fail "decimate --max-error-deg 0 of a bumped grid: $(cat "$DIR/grid0.json")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["max_error_deg"] == 0 and 8 <= r["output_faces"] < 72, r
assert any(l.startswith("v ") and float(l.split()[2]) == 0.5 for l in open(sys.argv[2])), "the bump went"
PY
    # Nothing left to decimate once cleaned: an input error, no output.
    printf 'v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n' >"$DIR/line.obj"
    run 3 decimate "$DIR/line.obj" -o "$DIR/x.glb" --faces 10
    same_as decimate_no_faces.txt "$DIR/stderr"
    [[ ! -e "$DIR/x.glb" ]] || fail "a failed decimate left an output"
    ;;
  sample_and_demo)
    run 0 sample "$DIR/s" --detail 0.02
    run 0 info --json "$DIR/s/plaza_dense.glb"
    grep -q '"faces"' "$DIR/stdout" || fail "no faces in info"
    # The sample's own drop: one scene passes, four fail one way each.
    run 1 check "$DIR/s/drop.json" --report-dir "$DIR/chk0" --junit "$DIR/chk0/junit.xml"
    grep -q '^plaza: pass$' "$DIR/stdout" || fail "the sample's plaza did not pass: $(cat "$DIR/stdout")"
    grep -q '^plaza_probe_in_wall: fail; probe_placement fail: probe p7 at (11, 1.7, 23) is inside a closed object' \
      "$DIR/stdout" || fail "the probe in the wall was not named: $(cat "$DIR/stdout")"
    python3 - "$DIR/chk0/report.json" <<'PY' || fail "the sample drop's verdicts: $(cat "$DIR/chk0/report.json")"
import json, sys
r = json.load(open(sys.argv[1]))
got = {s["name"]: (s["status"], sorted(c["code"] for c in s["checks"] if c["status"] != "pass")) for s in r["scenes"]}
want = {"plaza": ("pass", []), "plaza_mobile": ("fail", ["faces"]), "plaza_truncated": ("fail", ["input"]),
        "plaza_probe_in_wall": ("fail", ["probe_placement"]), "hall_corridor": ("fail", ["coverage"])}
assert got == want, got
assert r["status"] == "fail" and r["counts"]["fail"] == 4 and r["counts"]["warn"] == 0, r["counts"]
assert "ws_psnr_db" in [c["code"] for c in r["scenes"][0]["checks"]], "the plaza was not scored"
PY
    grep -q '<testsuites name="panoprep check" tests="29" failures="4">' "$DIR/chk0/junit.xml" ||
      fail "the sample drop's junit: $(head -3 "$DIR/chk0/junit.xml")"
    for scene in plaza_mobile plaza_truncated plaza_probe_in_wall hall_corridor; do
      grep -q "<testsuite name=\"$scene\" tests=\"[0-9]*\" failures=\"1\"" "$DIR/chk0/junit.xml" ||
        fail "junit: $scene has not one failure"
    done
    # Shards 1/2 and 2/2, merged: the unsharded verdicts.
    run 1 check "$DIR/s/drop.json" --report-dir "$DIR/chk0a" --shard 1/2
    run 1 check "$DIR/s/drop.json" --report-dir "$DIR/chk0b" --shard 2/2
    run 1 merge "$DIR/chk0a/report.json" "$DIR/chk0b/report.json" -o "$DIR/merged0.json"
    python3 - "$DIR/chk0/report.json" "$DIR/merged0.json" <<'PY' || fail "merged shards differ from the whole"
import json, sys
def verdicts(path):
    return sorted((s["name"], s["status"], [(c["code"], c["status"]) for c in s["checks"]])
                  for s in json.load(open(path))["scenes"])
assert verdicts(sys.argv[1]) == verdicts(sys.argv[2])
PY
    # An art drop: one scene within its budgets, one over its face budget,
    # one with a missing file; the others are checked all the same.
    cat >"$DIR/s/drop3.json" <<'JSON'
{"version": 1, "budgets": {"max_wrong_surface": 0.05, "max_contour_chamfer_deg": 1.0},
 "scenes": [
  {"name": "good", "dense": "plaza_dense.glb", "simple": "plaza_low.glb", "layout": "plaza.json",
   "budgets": {"max_faces": 100000}},
  {"name": "heavy", "dense": "plaza_dense.glb", "simple": "plaza_low.glb", "layout": "plaza.json",
   "budgets": {"max_faces": 10}},
  {"name": "lost", "dense": "plaza_dense.glb", "simple": "nope.glb", "layout": "plaza.json"}]}
JSON
    run 1 check "$DIR/s/drop3.json" --report-dir "$DIR/chk" --junit "$DIR/chk/junit.xml"
    # Progress counts the scenes; the scores inside report through it.
    grep -q '^progress: 100% (check)$' "$DIR/stderr" || fail "check showed no progress: $(cat "$DIR/stderr")"
    ! grep -q '(score)$' "$DIR/stderr" || fail "check showed its scores' own progress: $(cat "$DIR/stderr")"
    grep -q '^good: pass$' "$DIR/stdout" || fail "check: the good scene did not pass: $(cat "$DIR/stdout")"
    grep -q '^heavy: fail; faces fail: faces is above the budget: decimate further' "$DIR/stdout" ||
      fail "check: heavy did not fail on faces"
    grep -q '^lost: fail; input fail: .*nope.glb' "$DIR/stdout" || fail "check: the missing file was not named"
    [[ -s "$DIR/chk/report.json" && -s "$DIR/chk/report.html" ]] || fail "check wrote no report"
    # Two scenes fail, one check each, and the drop.
    [[ $(grep -c '"status": "fail"' "$DIR/chk/report.json") -eq 5 ]] || fail "check: report.json statuses"
    grep -q '<testsuites name="panoprep check" tests="13" failures="2">' "$DIR/chk/junit.xml" || fail "check: junit"
    run 0 check "$DIR/s/drop3.json" --report-dir "$DIR/chk1" --shard 1/3
    grep -q '"shard": "1/3"' "$DIR/chk1/report.json" || fail "check: shard not reported"
    [[ $(scene_count "$DIR/chk1/report.json") -eq 1 ]] || fail "check --shard 1/3 checked other scenes"
    run 2 check "$DIR/s/drop3.json" --shard 4/3
    # The other shards, merged with the first: the whole drop again.
    run 1 check "$DIR/s/drop3.json" --report-dir "$DIR/chk2of3" --shard 2/3
    run 1 check "$DIR/s/drop3.json" --report-dir "$DIR/chk3of3" --shard 3/3
    run 1 merge "$DIR/chk1/report.json" "$DIR/chk2of3/report.json" "$DIR/chk3of3/report.json" -o "$DIR/merged.json"
    [[ $(scene_count "$DIR/merged.json") -eq 3 ]] || fail "merge: not three scenes"
    grep -q '^  "status": "fail"' "$DIR/merged.json" || fail "merge: the drop's status"
    run 3 merge "$DIR/chk1/report.json" "$DIR/chk1/report.json" -o "$DIR/merged2.json"
    grep -q "scene 'good' is in two reports" "$DIR/stderr" || fail "merge: a scene twice was not refused"
    [[ ! -e "$DIR/merged2.json" ]] || fail "a refused merge left a report"
    echo '{"version": 1, "scenes": [], "extra": 1}' >"$DIR/s/bad_drop.json"
    run 3 check "$DIR/s/bad_drop.json" --report-dir "$DIR/chk2"
    same_as check_bad_manifest.txt "$DIR/stderr"
    [[ ! -e "$DIR/chk2" ]] || fail "a malformed manifest left a report"
    run 0 demo "$DIR/demo" --detail 0.03 --preview-width 64
    grep -q "report: $DIR/demo/report.html" "$DIR/stdout" || fail "demo did not say where the report is"
    [[ -s "$DIR/demo/report.html" ]] || fail "no report.html"
    grep -q "check of the sample's drop: $DIR/demo/check/report.html" "$DIR/stdout" || fail "demo: no check report"
    grep -q 'href="check/report.html"' "$DIR/demo/report.html" || fail "the demo's report does not link the check"
    grep -q "^preview: $DIR/demo/preview/index.html$" "$DIR/stdout" || fail "demo: no preview"
    grep -q 'href="preview/index.html"' "$DIR/demo/report.html" || fail "the demo's report does not link the preview"
    [[ -s "$DIR/demo/preview/shaders/multiprobe.frag.glsl" && -s "$DIR/demo/preview/site.json" ]] || fail "no preview site"
    grep -q '<td>hall_corridor</td><td>fail</td>' "$DIR/demo/report.html" || fail "the demo's report lacks the verdicts"
    grep -q "images/overview.png" "$DIR/demo/report.html" || fail "the report shows no overview"
    [[ -s "$DIR/demo/images/overview.png" ]] || fail "no overview image"
    # panoprep's mesh at the stand-in's budget, scored and shown beside it.
    grep -q "panoprep decimate to the stand-in" "$DIR/demo/report.html" || fail "the report lacks the equal-budget row"
    [[ -s "$DIR/demo/plaza_matched.glb" && -s "$DIR/demo/images/view0_matched_shaded.png" ]] ||
      fail "no equal-budget mesh or render"
    ! find "$DIR" -name '*.tmp*' | grep -q . || fail "temporary files left behind"
    ;;
  check_report_page)
    # The check's page in a real browser (headless Chromium): offline, no
    # console errors, every scene, image and plot shown.
    run 0 sample "$DIR/s" --detail 0.02 --reference-width 256
    run 1 check "$DIR/s/drop.json" --report-dir "$DIR/r"
    node "$src/tests/tools/check_report_page.js" "$DIR/r" >"$DIR/page.txt" 2>&1 ||
      fail "the report page: $(cat "$DIR/page.txt")"
    grep -q '^report page: ok (5 scenes, 16 images, 6 plots)$' "$DIR/page.txt" || fail "page: $(cat "$DIR/page.txt")"
    # The same page with one picture broken: the browser check says so.
    mkdir "$DIR/bad"
    cp "$DIR/r/report.json" "$DIR/bad/"
    sed '0,/base64,iVBORw0KGgo/s//base64,AAAAAAAAAA/' "$DIR/r/report.html" >"$DIR/bad/report.html"
    node "$src/tests/tools/check_report_page.js" "$DIR/bad" >"$DIR/page.txt" 2>&1
    [[ $? -eq 1 ]] || fail "a broken picture passed: $(cat "$DIR/page.txt")"
    grep -q '^FAIL image not loaded: coverage from the worst viewpoint' "$DIR/page.txt" ||
      fail "the broken picture was not named: $(cat "$DIR/page.txt")"
    ;;
  preview_in_browser)
    # The WebGL2 preview in headless Chromium (SwiftShader) against the CPU
    # renderer at the sample's walk views, in every view mode.
    run 0 sample "$DIR/s" --detail 0.02 --reference-width 512
    run 0 preview "$DIR/s/plaza_low.glb" --layout "$DIR/s/plaza.json" -o "$DIR/site" --dense "$DIR/s/plaza_dense.glb" \
      --depth-res 1024
    grep -q "^preview: $DIR/site/index.html (7 probes; textures: colour 4.7 MB, depth 14.0 MB)$" "$DIR/stdout" ||
      fail "preview: $(cat "$DIR/stdout")"
    mkdir -p "$DIR/ref"
    python3 - "$bin" "$DIR" <<'PY' || fail "the CPU references"
import json, subprocess, sys
bin, d = sys.argv[1], sys.argv[2]
views = json.load(open(d + "/s/plaza.json"))["views"]
cases = []
for vi, v in enumerate(views):
    at = ",".join(str(x) for x in v)
    for m in ["shaded", "probe-index", "visible-count", "incidence", "uv", "fallback"]:
        ref = "v%d_%s.png" % (vi, m)
        subprocess.run([bin, "render", d + "/s/plaza_low.glb", "--layout", d + "/s/plaza.json", "--at", at, "--mode", m,
                        "--width", "512", "--depth-res", "1024", "-o", d + "/ref/" + ref, "-q"], check=True)
        c = {"query": "at=%s&mode=%s&capture=equirect&width=512" % (at, m), "reference": ref, "min_ws_psnr_db": 25}
        if m == "shaded": c["min_ws_psnr_db"] = 30
        if m == "probe-index": c["min_agree"] = 0.99
        cases.append(c)
subprocess.run([bin, "render", d + "/s/plaza_low.glb", "--layout", d + "/s/plaza.json", "--at", "4,1.6,4", "--camera",
                "pinhole", "--yaw", "30", "--pitch", "-10", "--fov", "70", "--width", "640", "--height", "360",
                "--depth-res", "1024", "-o", d + "/ref/pinhole.png", "-q"], check=True)
cases.append({"query": "at=4,1.6,4&capture=pinhole&yaw=30&pitch=-10&fov=70&width=640&height=360",
              "reference": "pinhole.png", "min_ws_psnr_db": 30})
# A soft blend of the best 2, as render --blend 2.
subprocess.run([bin, "render", d + "/s/plaza_low.glb", "--layout", d + "/s/plaza.json", "--at", "4,1.6,4", "--blend", "2",
                "--width", "512", "--depth-res", "1024", "-o", d + "/ref/blend2.png", "-q"], check=True)
cases.append({"query": "at=4,1.6,4&capture=equirect&width=512&blend=2", "reference": "blend2.png", "min_ws_psnr_db": 30})
cases.append({"query": "at=4,1.6,4&capture=equirect&width=256&mesh=dense"})  # the dense mesh: it draws, no errors
cases.append({"query": "at=4,1.6,4&capture=equirect&width=256&mode=probe-coverage&probe=p3"})
json.dump(cases, open(d + "/ref/cases.json", "w"))
PY
    node "$src/tests/tools/preview_capture.js" "$DIR/site" "$DIR/ref/cases.json" >"$DIR/capture.txt" 2>&1 ||
      fail "the preview against the CPU renderer:
$(cat "$DIR/capture.txt")"
    cat "$DIR/capture.txt"
    [[ $(grep -c '^ok ' "$DIR/capture.txt") -eq 22 ]] || fail "not every capture ran: $(cat "$DIR/capture.txt")"
    # Cube-map depth maps in u16 and rgba8, as bake-depth writes them: the same probes chosen.
    for enc in u16 rgba8; do
      run 0 bake-depth "$DIR/s/plaza_low.glb" --layout "$DIR/s/plaza.json" --out-dir "$DIR/cube_$enc" --kind cubemap \
        --res 256 --encoding "$enc"
      run 0 preview "$DIR/s/plaza_low.glb" --layout "$DIR/cube_$enc/layout.json" -o "$DIR/site_$enc"
      run 0 render "$DIR/s/plaza_low.glb" --layout "$DIR/cube_$enc/layout.json" --at 4,1.6,4 --mode probe-index \
        --width 512 -o "$DIR/ref/cube_$enc.png"
      echo "[{\"query\": \"at=4,1.6,4&mode=probe-index&capture=equirect&width=512\", \"reference\": \"cube_$enc.png\",
              \"min_agree\": 0.99}]" >"$DIR/ref/cube.json"
      node "$src/tests/tools/preview_capture.js" "$DIR/site_$enc" "$DIR/ref/cube.json" >"$DIR/capture.txt" 2>&1 ||
        fail "cube-map $enc depth maps: $(cat "$DIR/capture.txt")"
      cat "$DIR/capture.txt"
    done
    # Scene depth: a veil (a closed 20 cm box) round p0 added to the images'
    # scene, so that p0's image shows another surface everywhere; the preview
    # gives way to the other probes as the CPU renderer does (a fifth of the
    # pixels change probe: the page without scene depth fails the same case).
    run 0 convert "$DIR/s/plaza_dense.glb" "$DIR/dense.obj" -q
    python3 - "$DIR" <<'PY' || fail "the veiled scene"
import json, sys
d = sys.argv[1]
p, h = json.load(open(d + "/s/plaza.json"))["probes"][0]["position"], 0.1
lines = open(d + "/dense.obj").read().splitlines()
last = max(i for i, s in enumerate(lines) if s.startswith("v "))
n = sum(1 for s in lines if s.startswith("v "))
box = ["v %r %r %r" % (p[0] + a * h, p[1] + b * h, p[2] + c * h) for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)]
faces = [(1, 2, 4), (1, 4, 3), (5, 7, 8), (5, 8, 6), (1, 5, 6), (1, 6, 2), (3, 4, 8), (3, 8, 7), (1, 3, 7), (1, 7, 5),
         (2, 6, 8), (2, 8, 4)]
out = lines[:last + 1] + box + lines[last + 1:] + ["f %d %d %d" % (a + n, b + n, c + n) for a, b, c in faces]
open(d + "/veiled.obj", "w").write("\n".join(out) + "\n")
PY
    run 0 bake-depth "$DIR/veiled.obj" --layout "$DIR/s/plaza.json" --out-dir "$DIR/veil" --res 1024 --scene-depth -q
    run 0 preview "$DIR/s/plaza_low.glb" --layout "$DIR/veil/layout.json" -o "$DIR/site_veil" --depth-res 1024
    run 0 render "$DIR/s/plaza_low.glb" --layout "$DIR/veil/layout.json" --at 4,1.6,4 --mode probe-index --width 512 \
      --depth-res 1024 -o "$DIR/ref/veil_index.png" -q
    run 0 render "$DIR/s/plaza_low.glb" --layout "$DIR/veil/layout.json" --at 4,1.6,4 --blend 2 --width 512 \
      --depth-res 1024 -o "$DIR/ref/veil_blend2.png" -q
    echo '[{"query": "at=4,1.6,4&mode=probe-index&capture=equirect&width=512", "reference": "veil_index.png",
            "min_agree": 0.99},
           {"query": "at=4,1.6,4&capture=equirect&width=512&blend=2", "reference": "veil_blend2.png",
            "min_ws_psnr_db": 30}]' >"$DIR/ref/veil.json"
    node "$src/tests/tools/preview_capture.js" "$DIR/site_veil" "$DIR/ref/veil.json" >"$DIR/capture.txt" 2>&1 ||
      fail "scene depth in the preview: $(cat "$DIR/capture.txt")"
    cat "$DIR/capture.txt"
    node "$src/tests/tools/preview_capture.js" "$DIR/site" "$DIR/ref/veil.json" >"$DIR/capture.txt" 2>&1
    [[ $? -eq 1 ]] || fail "the page without scene depth passed the veiled case: $(cat "$DIR/capture.txt")"
    # Bad input leaves nothing: a scene depth map that is no image (exit 3, the file named, no site, no staging).
    sed 's#"scene_depth": "p0.exr"#"scene_depth": "junk.exr"#' "$DIR/veil/layout.json" >"$DIR/veil/bad.json"
    printf 'junk' >"$DIR/veil/junk.exr"
    run 3 preview "$DIR/s/plaza_low.glb" --layout "$DIR/veil/bad.json" -o "$DIR/site_bad"
    grep -q "junk.exr: cannot read depth map" "$DIR/stderr" || fail "bad scene depth: $(cat "$DIR/stderr")"
    [[ ! -e "$DIR/site_bad" && ! -e "$DIR/.site_bad.partial" ]] || fail "a refused preview left files"
    # A worse renderer fails: the preview with the probes' images swapped.
    cp -r "$DIR/site" "$DIR/swapped"
    cp "$DIR/site/probes/1.png" "$DIR/swapped/probes/0.png"
    echo '[{"query": "at=-6,1.6,7.4&capture=equirect&width=512", "reference": "v0_shaded.png", "min_ws_psnr_db": 30}]' \
      >"$DIR/ref/swapped.json"
    node "$src/tests/tools/preview_capture.js" "$DIR/swapped" "$DIR/ref/swapped.json" >"$DIR/capture.txt" 2>&1
    [[ $? -eq 1 ]] || fail "a wrong image passed: $(cat "$DIR/capture.txt")"
    # --serve: the site over HTTP on loopback.
    "$bin" preview "$DIR/s/plaza_low.glb" --layout "$DIR/s/plaza.json" -o "$DIR/site2" --depth-res 256 --serve 0 \
      >"$DIR/serve.txt" 2>&1 &
    pid=$!
    for _ in $(seq 100); do grep -q '^serving: ' "$DIR/serve.txt" && break; sleep 0.1; done
    url=$(sed -n 's/^serving: \(http[^ ]*\) .*/\1/p' "$DIR/serve.txt")
    python3 -c "import sys, urllib.request as u; b = u.urlopen(sys.argv[1] + 'index.html').read(); assert b'preview.js' in b
try: u.urlopen(sys.argv[1] + '../site.json'); sys.exit(1)
except OSError: pass" "$url" || { kill $pid; fail "--serve: $(cat "$DIR/serve.txt")"; }
    kill $pid
    ;;
  *)
    fail "unknown case"
    ;;
esac
echo "ok [$case_name]"
