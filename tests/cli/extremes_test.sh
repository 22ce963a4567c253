#!/usr/bin/env bash
# The extremes of docs/numerics.md through the real commands: the sample
# scaled and moved, numbers no stage can hold, degenerate geometry, probes
# on and inside surfaces. Each tolerance is stated where it is asserted and
# in docs/numerics.md. Usage: extremes_test.sh PANOPREP SOURCE_DIR CASE
set -u
bin=$1
case_name=$3
# shellcheck source=tests/cli/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
# says TEXT: stderr of the last run holds TEXT.
says() { grep -qF -- "$1" "$DIR/stderr" || fail "stderr lacks '$1': $(cat "$DIR/stderr")"; }
sample() { run 0 sample "$DIR/s" --detail 0.02 --reference-width 256 -q; }

# scene NAME SCALE OFFSET: the sample and its layout mapped by p -> SCALE p + OFFSET,
# decimated (the layout as viewing region, culling on), its silhouette
# scored against the dense mesh, depth maps baked of the low-poly mesh
# (ENCODING) and the low-poly mesh scored at the probes and leave-one-out.
scene() {
  local n=$DIR/$1 s=$2 t=$3 enc=$4
  mkdir -p "$n"
  run 0 convert "$DIR/s/plaza_dense.glb" "$n/dense.glb" --scale "$s" --translate "$t" \
    --layout "$DIR/s/plaza.json" --layout-out "$n/plaza.json" -q
  run 0 convert "$DIR/s/plaza_low.glb" "$n/low.glb" --scale "$s" --translate "$t" -q
  run 0 decimate "$n/dense.glb" -o "$n/dec.glb" --faces 600 --layout "$n/plaza.json" --report "$n/dec.json" -q
  run 0 silhouette "$n/dense.glb" "$n/dec.glb" --layout "$n/plaza.json" --report "$n/sil.json" -q
  run 0 bake-depth "$n/low.glb" --layout "$n/plaza.json" --out-dir "$n/depth" --res 512 --encoding "$enc" -q
  run 0 score "$n/low.glb" --layout "$n/depth/layout.json" --report "$n/score.json" -q
  run 0 score "$n/low.glb" --layout "$n/depth/layout.json" --report "$n/loo.json" --leave-one-out -q
}

case "$case_name" in
  scales)
    # Exact binary scales must give the same numbers; decimal ones differ
    # only where rounding breaks ties between equal collapses.
    sample
    for enc in f32 u16; do
      scene one_$enc 1 0,0,0 $enc
      scene binary_small_$enc 0.0009765625 0,0,0 $enc
      scene binary_large_$enc 128 0,0,0 $enc
      scene milli_$enc 0.001 0,0,0 $enc
      scene hundred_$enc 100 0,0,0 $enc
      scene far_$enc 1 1000000,-20,3000000 $enc
    done
    /usr/bin/python3 - "$DIR" <<'PY' || fail "a scaled or moved scene did not match the scene at 1x"
import json, sys
d = sys.argv[1]
def load(n, f):
    return json.load(open(f"{d}/{n}/{f}.json"))
bad = []
for enc in ["f32", "u16"]:
    one = {f: load(f"one_{enc}", f) for f in ["dec", "sil", "score", "loo"]}
    for case, exact in [("binary_small", True), ("binary_large", True), ("milli", False), ("hundred", False), ("far", False)]:
        n = f"{case}_{enc}"
        got = {f: load(n, f) for f in ["dec", "sil", "score", "loo"]}
        # Exact scales: the same faces; decimal ones at the target too, within
        # a face of 1x's (a last collapse takes one face or two).
        faces, faces_1x = got["dec"]["output_faces"], one["dec"]["output_faces"]
        if faces != faces_1x if exact else (faces > 600 or abs(faces - faces_1x) > 1):
            bad.append(f"{n}: {got['dec']['output_faces']} faces, {one['dec']['output_faces']} at 1x")
        for k in ["wrong_surface", "contour_chamfer_deg", "coverage_error"]:
            a, b = got["sil"]["mean"][k], one["sil"]["mean"][k]
            # Stated tolerance: exact scales 1e-9 relative; decimal scales 25 %
            # (the decimation's ties; 1e-4 absolute for values near zero).
            tol = 1e-9 * abs(b) + 1e-12 if exact else 0.25 * abs(b) + 1e-4
            if abs(a - b) > tol:
                bad.append(f"{n}: silhouette {k} {a:.6g}, {b:.6g} at 1x")
        for f in ["score", "loo"]:
            a, b = got[f]["mean"]["ws_psnr_db"], one[f]["mean"]["ws_psnr_db"]
            # Stated tolerance: 0.5 dB WS-PSNR (exact scales 0.01 dB).
            if not abs(a - b) <= (0.01 if exact else 0.5):
                bad.append(f"{n}: {f} WS-PSNR {a:.3f} dB, {b:.3f} at 1x")
        print(f"{n}: {got['dec']['output_faces']} faces, wrong surface {got['sil']['mean']['wrong_surface']:.4f}, "
              f"chamfer {got['sil']['mean']['contour_chamfer_deg']:.3f} deg, at-probe {got['score']['mean']['ws_psnr_db']:.2f} dB, "
              f"leave-one-out {got['loo']['mean']['ws_psnr_db']:.2f} dB")
print("\n".join(bad), file=sys.stderr)
sys.exit(1 if bad else 0)
PY
    ;;
  beyond_range)
    # Numbers no stage can hold are exit 3 naming the file and the element,
    # or a usage error when a command would make them; nothing is written.
    sample
    printf 'v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n' >"$DIR/nan.obj"
    run 3 info "$DIR/nan.obj"
    says "nan.obj: line 3: vertex position is not finite"
    printf 'v 0 0 0\nv 1 0 0\nv 0 -inf 0\nf 1 2 3\n' >"$DIR/inf.obj"
    run 3 decimate "$DIR/inf.obj" -o "$DIR/inf_out.glb" --faces 1
    says "inf.obj: line 3: vertex position is not finite"
    [[ ! -e "$DIR/inf_out.glb" ]] || fail "decimate wrote an output for a bad input"
    printf 'v 0 0 0\nv 1e30 0 0\nv 0 1e30 0\nf 1 2 3\n' >"$DIR/huge.obj"
    run 3 info "$DIR/huge.obj"
    says "huge.obj: vertex 1 is at (1e+30, 0, 0), beyond 1e+15 m from the origin"
    printf 'v 0 0 0\nv 1e-310 0 0\nv 0 1e-310 0\nf 1 2 3\n' >"$DIR/denormal.obj"
    run 3 info "$DIR/denormal.obj"
    says "denormal.obj: the mesh spans 1e-310 m, less than 1e-06 m"
    run 2 convert "$DIR/s/plaza_dense.glb" "$DIR/moved.glb" --scale 1e28
    says "--scale / --translate: once moved, vertex"
    [[ ! -e "$DIR/moved.glb" ]] || fail "convert wrote a mesh it refused"
    # JSON has no NaN; a number beyond double is infinite once parsed.
    sed 's/"weight": 1.0/"weight": 1e999/' "$DIR/s/plaza.json" >"$DIR/s/inf_weight.json"
    run 3 render "$DIR/s/plaza_low.glb" --layout "$DIR/s/inf_weight.json" --at 0,1.6,0 -o "$DIR/r.exr"
    says "inf_weight.json: not valid JSON"
    says "number overflow parsing '1e999'"
    sed 's/"weight": 1.0/"weight": NaN/' "$DIR/s/plaza.json" >"$DIR/s/nan_weight.json"
    run 3 render "$DIR/s/plaza_low.glb" --layout "$DIR/s/nan_weight.json" --at 0,1.6,0 -o "$DIR/r.exr"
    says "nan_weight.json: not valid JSON"
    run 2 render "$DIR/s/plaza_low.glb" --layout "$DIR/s/plaza.json" --at nan,1.6,0 -o "$DIR/r.exr"
    says "--at: 'nan' is not a number"
    # One NaN pixel in a probe's image.
    oiiotool --pattern constant:color=-1,-1,-1 1x1 3 --d float --powc 0.5 -o "$DIR/nan_pixel.exr" ||
      fail "oiiotool cannot make a NaN pixel"
    oiiotool "$DIR/nan_pixel.exr" "$DIR/s/ref/p0.exr" --paste +5+3 -o "$DIR/s/ref/p0_nan.exr"
    sed 's#ref/p0.exr#ref/p0_nan.exr#' "$DIR/s/plaza.json" >"$DIR/s/nan_image.json"
    for cmd in "render $DIR/s/plaza_low.glb --layout $DIR/s/nan_image.json --at 0,1.6,0 -o $DIR/r.exr" \
      "score $DIR/s/plaza_low.glb --layout $DIR/s/nan_image.json --report $DIR/score.json"; do
      # shellcheck disable=SC2086
      run 3 $cmd
      says "p0_nan.exr: a non-finite value (NaN) at pixel (5, 3), channel 0"
    done
    [[ ! -e "$DIR/r.exr" && ! -e "$DIR/score.json" ]] || fail "a render or score was written from a NaN image"
    ;;
  degenerate)
    # Slivers, zero-area faces and duplicate vertices beside a unit cube;
    # denormal offsets on a cube's corners. Clean drops the zero-area and
    # duplicate faces, keeps the slivers, and decimate's result is finite.
    /usr/bin/python3 - "$DIR" <<'PY'
import sys
d = sys.argv[1]
cube = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0), (0, 0, 1), (1, 0, 1), (0, 1, 1), (1, 1, 1)]
quads = [(1, 3, 4, 2), (5, 6, 8, 7), (1, 2, 6, 5), (3, 7, 8, 4), (1, 5, 7, 3), (2, 4, 8, 6)]
def write(name, verts, faces):
    with open(f"{d}/{name}", "w") as f:
        for v in verts: f.write("v %r %r %r\n" % v)
        for q in faces: f.write("f " + " ".join(map(str, q)) + "\n")
# 9..12: a sliver pair 1e-4 high beside the cube; 13..15: a zero-area face
# (collinear); 16: vertex 1 again (a duplicate vertex); then a duplicate face.
extra = [(3, 0, 0), (4, 0, 0), (3.5, 1e-4, 0), (3.5, -1e-4, 0), (5, 0, 0), (6, 0, 0), (7, 0, 0), (0, 0, 0)]
write("junk.obj", cube + extra, quads + [(9, 10, 11), (10, 9, 12), (13, 14, 15), (16, 3, 4, 2), (9, 10, 11)])
write("denormal_cube.obj", [tuple(c + 1e-310 * (i % 3) for c in v) for i, v in enumerate(cube)], quads)
write("cube.obj", cube, quads)
PY
    run 0 info "$DIR/junk.obj" --json
    /usr/bin/python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["faces"] == 18 and j["degenerate_faces"] == 1, j' "$DIR/stdout" ||
      fail "info miscounts: $(cat "$DIR/stdout")"
    run 0 clean "$DIR/junk.obj" -o "$DIR/junk_clean.obj" --report "$DIR/clean.json"
    /usr/bin/python3 - "$DIR/clean.json" <<'PY' || fail "clean of the junk mesh: $(cat "$DIR/clean.json")"
import json, sys
r = json.load(open(sys.argv[1]))
# 18 faces: 1 zero-area and 2 duplicates (the repeated sliver, the repeated
# quad's two triangles welded onto the cube's) go; the slivers stay.
assert r["output_faces"] == 14, r
PY
    run 0 decimate "$DIR/junk.obj" -o "$DIR/junk_dec.obj" --faces 6 -q
    ! grep -qiE "nan|inf" "$DIR/junk_dec.obj" || fail "a non-finite number in the decimated junk mesh"
    run 0 decimate "$DIR/cube.obj" -o "$DIR/cube_dec.obj" --max-error-deg 0 --report "$DIR/cube.json" -q
    run 0 decimate "$DIR/denormal_cube.obj" -o "$DIR/denormal_dec.obj" --max-error-deg 0 --report "$DIR/denormal.json" -q
    /usr/bin/python3 - "$DIR/cube.json" "$DIR/denormal.json" <<'PY' || fail "denormal offsets changed the decimation"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert a["output_faces"] == b["output_faces"] == 12, (a["output_faces"], b["output_faces"])
PY
    ;;
  probes_on_and_inside)
    # p7 of the sample's plaza_probe_in_wall.json stands inside the north
    # block: it sees only the block's inside, so no point of the plaza
    # passes its depth test, and the render is the render without it (the
    # same image to the last bit). A probe exactly on the ground renders
    # finite values. check names both.
    sample
    for excluded in "" p7; do
      run 0 render "$DIR/s/plaza_low.glb" --layout "$DIR/s/plaza_probe_in_wall.json" --at 4,1.6,4 --width 256 \
        ${excluded:+--exclude $excluded} -o "$DIR/r_${excluded:-all}.exr" -q
    done
    oiiotool "$DIR/r_all.exr" "$DIR/r_p7.exr" --diff --fail 0 >"$DIR/diff" 2>&1 ||
      fail "the probe inside the block changed the render: $(cat "$DIR/diff")"
    /usr/bin/python3 - "$DIR/s/plaza.json" "$DIR/s/on_ground.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["probes"].append({"name": "ground", "position": [2.0, 0.0, 2.0], "color": j["probes"][0]["color"]})
json.dump(j, open(sys.argv[2], "w"))
PY
    run 0 render "$DIR/s/plaza_low.glb" --layout "$DIR/s/on_ground.json" --at 4,1.6,4 --width 256 -o "$DIR/ground.exr" -q
    oiiotool --stats "$DIR/ground.exr" | grep -q "NanCount: 0 0 0 0" || fail "non-finite pixels with a probe on the ground"
    cat >"$DIR/s/probes.json" <<'JSON'
{"version": 1, "scenes": [{"name": "inside", "dense": "plaza_dense.glb", "simple": "plaza_low.glb", "layout": "plaza_probe_in_wall.json"},
            {"name": "on_ground", "dense": "plaza_dense.glb", "simple": "plaza_low.glb", "layout": "on_ground.json"}]}
JSON
    run 1 check "$DIR/s/probes.json" --report-dir "$DIR/check" -q
    /usr/bin/python3 - "$DIR/check/report.json" <<'PY' || fail "check did not name the probes: $(cat "$DIR/check/report.json")"
import json, sys
r = json.load(open(sys.argv[1]))
msg = {s["name"]: next(c["message"] for c in s["checks"] if c["code"] == "probe_placement") for s in r["scenes"]}
assert "p7" in msg["inside"] and "inside" in msg["inside"], msg
assert "ground" in msg["on_ground"], msg
PY
    ;;
  grazing_poles_seam)
    # A probe in a closed room renders its own image back at its own place,
    # at the poles and across the seam as in the middle: a checker whose
    # squares meet the seam and fill the top and bottom rows. And a ground
    # 400 m across seen from 1.7 m, out to grazing incidence (89.5 deg at
    # 200 m), from a view beside the probe: no ground point is hidden from
    # the probe by its own depth map.
    /usr/bin/python3 - "$DIR" <<'PY'
import json, sys
d = sys.argv[1]
def box(lo, hi):
    v = [(x, y, z) for z in (lo[2], hi[2]) for y in (lo[1], hi[1]) for x in (lo[0], hi[0])]
    q = [(1, 3, 4, 2), (5, 6, 8, 7), (1, 2, 6, 5), (3, 7, 8, 4), (1, 5, 7, 3), (2, 4, 8, 6)]
    return v, q
with open(f"{d}/room.obj", "w") as f:
    v, q = box((-5, -1, -4), (6, 4, 5))
    for p in v: f.write("v %r %r %r\n" % p)
    for t in q: f.write("f %d %d %d %d\n" % t)
with open(f"{d}/ground.obj", "w") as f:
    f.write("v -200 0 -200\nv 200 0 -200\nv 200 0 200\nv -200 0 200\nf 1 4 3 2\n")
for name, pos in [("room", [0.3, 1.6, -0.2]), ("ground", [0.0, 1.7, 0.0])]:
    json.dump({"version": 1, "probes": [{"name": "p", "position": pos, "color": "checker.exr"}],
               "views": [[pos[0] + 0.5, pos[1], pos[2] + 0.3]]}, open(f"{d}/{name}.json", "w"))
PY
    oiiotool --pattern checker:width=8:height=8:color1=0.9,0.8,0.1:color2=0.1,0.2,0.7 512x256 3 -d float \
      -o "$DIR/checker.exr" || fail "oiiotool cannot make the checker"
    run 0 render "$DIR/room.obj" --layout "$DIR/room.json" --probe p --width 512 --filter bilinear -o "$DIR/back.exr" -q
    oiiotool "$DIR/back.exr" --ch R,G,B -o "$DIR/back_rgb.exr"
    for roi in "512x2+0+0:the north pole's rows" "512x2+0+254:the south pole's rows" \
      "4x256+0+0:the first columns (the seam)" "4x256+508+0:the last columns (the seam)" "512x256+0+0:the whole image"; do
      oiiotool "$DIR/back_rgb.exr" --cut "${roi%%:*}" "$DIR/checker.exr" --cut "${roi%%:*}" --fail 0.02 --failpercent 1 --diff \
        >"$DIR/diff" 2>&1 || fail "${roi#*:} differ from the probe's image: $(cat "$DIR/diff")"
    done
    run 0 render "$DIR/ground.obj" --layout "$DIR/ground.json" --at 0.5,1.7,0.3 --width 1024 -o "$DIR/ground.exr" \
      --report "$DIR/ground_report.json" -q
    /usr/bin/python3 - "$DIR/ground_report.json" <<'PY' || fail "grazing ground hidden from its probe: $(cat "$DIR/ground_report.json")"
import json, sys
r = json.load(open(sys.argv[1]))
# Stated tolerance: none of the ground seen is left to a fallback.
assert r["hit_pixels"] > 0 and r["fallback_fraction"] == 0, r
PY
    ;;
  *)
    fail "unknown case"
    ;;
esac
echo "PASS [$case_name]"
