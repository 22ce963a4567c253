"""The Python API: the CLI's results, zero-copy arrays, errors, the GIL, progress and Ctrl-C."""
import _thread
import json
import threading

import numpy as np
import pytest

import panoprep
from conftest import run_cli, without_times


def cube():
    p = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=np.float64)
    f = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                  [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]], dtype=np.uint32)
    return p, f


def test_version_is_the_programs(cli):
    assert panoprep.__version__ == run_cli(cli, "--version")[1].split()[-1]


def test_a_mesh_from_arrays_and_its_zero_copy_views():
    p, f = cube()
    m = panoprep.Mesh(p, f)
    assert (m.vertex_count, m.face_count) == (8, 12)
    pos, faces = m.positions, m.faces
    assert pos.dtype == np.float64 and pos.shape == (8, 3)
    assert faces.dtype == np.uint32 and faces.shape == (12, 3)
    # Views of the mesh's own arrays: two views share memory, and a write shows in the mesh.
    assert np.shares_memory(m.positions, pos) and np.shares_memory(m.faces, faces)
    assert not np.shares_memory(pos, p)  # the constructor copies
    pos[7] = (2, 2, 2)
    assert m.info()["bounds"]["max"] == [2.0, 2.0, 2.0]
    assert m.info()["welded"]["solids"] == 1
    # The view keeps the mesh alive.
    v = panoprep.Mesh(p, f).positions
    assert v[1].tolist() == [0, 0, 1]


@pytest.mark.parametrize("positions, faces, message", [
    (np.zeros((4, 2)), np.zeros((1, 3), int), "positions must have shape"),
    (np.zeros(12), np.zeros((1, 3), int), "positions must have shape"),
    (np.array([["a", "b", "c"]]), np.zeros((1, 3), int), "positions must be of numbers"),
    (np.array([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]]), [[0, 1, 2]], "is not finite"),
    (np.array([[0, 0, np.inf], [1, 0, 0], [0, 1, 0]]), [[0, 1, 2]], "is not finite"),
    (np.eye(3), [[0, 1, 3]], "is not a vertex index"),
    (np.eye(3), [[0, -1, 2]], "is not a vertex index"),
    (np.eye(3), [[0.5, 1, 2]], "faces must be of integers"),
    (np.eye(3), [[0, 1]], "faces must have shape"),
    ("not an array", [[0, 1, 2]], "positions must"),
])
def test_bad_arrays_are_usage_errors(positions, faces, message):
    with pytest.raises(panoprep.UsageError, match=message):
        panoprep.Mesh(positions, faces)


def test_random_arrays_never_crash():
    rng = np.random.default_rng(3)
    for _ in range(300):
        n = int(rng.integers(0, 6))
        shape = [(n, 3), (n, 2), (n,), (n, 3, 1)][int(rng.integers(0, 4))]
        dtype = [np.float64, np.float32, np.int64, np.uint8, np.complex64, object][int(rng.integers(0, 6))]
        pos = rng.normal(size=shape).astype(dtype) if dtype is not object else np.empty(shape, dtype=object)
        if dtype is np.float64 and pos.size and rng.random() < 0.3:
            pos.flat[int(rng.integers(0, pos.size))] = [np.nan, np.inf, 1e300][int(rng.integers(0, 3))]
        faces = rng.integers(-2, n + 2, size=(int(rng.integers(0, 4)), 3))
        try:
            m = panoprep.Mesh(pos, faces)
            assert m.face_count == len(faces)
        except ValueError:
            pass  # UsageError or InputError: a clear error, no crash


def test_files_round_trip_and_bad_files_name_themselves(tmp_path):
    p, f = cube()
    path = str(tmp_path / "cube.ply")
    panoprep.Mesh(p, f).save(path)
    back = panoprep.load(path)
    assert np.array_equal(back.positions, p) and back.face_count == 12
    with pytest.raises(panoprep.InputError, match="missing.glb"):
        panoprep.load(str(tmp_path / "missing.glb"))
    (tmp_path / "bad.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    with pytest.raises(panoprep.InputError, match="bad.off"):
        panoprep.load(str(tmp_path / "bad.off"))
    assert issubclass(panoprep.InputError, ValueError) and issubclass(panoprep.UsageError, ValueError)


def test_layouts_from_files_and_dicts(sample, tmp_path):
    layout = panoprep.Layout.load(sample["layout"])
    assert len(layout.probe_names) == 7 and len(layout.views) == 3
    again = panoprep.Layout.from_dict(layout.to_dict())
    assert again.probe_names == layout.probe_names and again.views == layout.views
    with pytest.raises(panoprep.InputError, match="<dict>.*version"):
        panoprep.Layout.from_dict({"probes": []})
    with pytest.raises(panoprep.InputError, match="<dict>: is not JSON"):
        panoprep.Layout.from_dict({"version": 1, "probes": [{"name": "p", "position": [0, float("nan"), 0]}]})
    with pytest.raises(panoprep.InputError, match="<dict>: probes.0..position"):
        panoprep.Layout.from_dict({"version": 1, "probes": [{"name": "p", "position": [0, 1]}]})


def test_decimate_is_the_programs(cli, sample, tmp_path):
    layout = panoprep.Layout.load(sample["layout"])
    dense = panoprep.load(sample["dense"])
    out, report = panoprep.decimate(dense, faces=600, layout=layout, cull=True, provenance=True)
    out.save(str(tmp_path / "py.glb"))
    code, _, err = run_cli(cli, "decimate", sample["dense"], "-o", tmp_path / "cli.glb", "--faces", 600,
                           "--layout", sample["layout"], "--cull", "--report", tmp_path / "cli.json",
                           "--provenance", tmp_path / "cli_prov.json")
    assert code == 0, err
    assert (tmp_path / "py.glb").read_bytes() == (tmp_path / "cli.glb").read_bytes()
    cli_report = json.loads((tmp_path / "cli.json").read_text())
    provenance = report.pop("provenance")
    assert without_times(report) == without_times(cli_report)
    assert provenance == json.loads((tmp_path / "cli_prov.json").read_text())
    assert report["output_faces"] <= 600 and "cull" in report


def test_decimate_with_shells_is_the_programs(cli, sample, tmp_path):
    layout = panoprep.Layout.load(sample["layout"])
    dense = panoprep.load(sample["dense"])
    out, report = panoprep.decimate(dense, faces=600, layout=layout, shells="both")
    out.save(str(tmp_path / "py.glb"))
    code, _, err = run_cli(cli, "decimate", sample["dense"], "-o", tmp_path / "cli.glb", "--faces", 600,
                           "--layout", sample["layout"], "--shells", "both", "--report", tmp_path / "cli.json")
    assert code == 0, err
    assert (tmp_path / "py.glb").read_bytes() == (tmp_path / "cli.glb").read_bytes()
    assert without_times(report) == without_times(json.loads((tmp_path / "cli.json").read_text()))
    assert "shells" in report and "shells" not in panoprep.decimate(dense, faces=600, layout=layout)[1]
    with pytest.raises(panoprep.UsageError, match="shells must be"):
        panoprep.decimate(dense, faces=600, shells="all")


def test_clean_is_the_programs(cli, sample, tmp_path):
    cleaned, report = panoprep.clean(panoprep.load(sample["dense"]))
    code, _, err = run_cli(cli, "clean", sample["dense"], "-o", tmp_path / "c.ply", "--report", tmp_path / "c.json")
    assert code == 0, err
    cli_report = json.loads((tmp_path / "c.json").read_text())
    del cli_report["topology"]
    assert report == cli_report
    assert cleaned.face_count == report["output_faces"]


def test_scores_and_checks_are_the_programs(cli, sample, tmp_path):
    layout = panoprep.Layout.load(sample["layout"])
    simple = panoprep.load(sample["simple"])
    dense = panoprep.load(sample["dense"])
    sil = panoprep.silhouette(dense, simple, layout, width=256)
    code, _, err = run_cli(cli, "silhouette", sample["dense"], sample["simple"], "--layout", sample["layout"],
                           "--width", 256, "--report", tmp_path / "s.json")
    assert code == 0, err
    cli_sil = json.loads((tmp_path / "s.json").read_text())
    assert without_times(sil)["viewpoints"] == without_times(cli_sil)["viewpoints"]
    assert sil["mean"] == cli_sil["mean"]
    sc = panoprep.score(simple, layout, leave_one_out=True)
    code, _, err = run_cli(cli, "score", sample["simple"], "--layout", sample["layout"], "--leave-one-out",
                           "--report", tmp_path / "sc.json")
    assert code == 0, err
    assert sc["mean"] == json.loads((tmp_path / "sc.json").read_text())["mean"]
    report = panoprep.check(sample["manifest"], report_dir=str(tmp_path / "chk"))
    code, _, err = run_cli(cli, "check", sample["manifest"], "--report-dir", tmp_path / "chk_cli")
    assert code in (0, 1), err
    cli_check = json.loads((tmp_path / "chk_cli" / "report.json").read_text())
    assert without_times(report) == without_times(cli_check)
    assert (tmp_path / "chk" / "report.html").exists()
    with pytest.raises(panoprep.UsageError, match="shard"):
        panoprep.check(sample["manifest"], shard="3/2")
    (tmp_path / "bad.json").write_text('{"version": 2}')
    with pytest.raises(panoprep.InputError, match="bad.json"):
        panoprep.check(str(tmp_path / "bad.json"))


def test_render_and_bake(sample, tmp_path):
    layout = panoprep.Layout.load(sample["layout"])
    simple = panoprep.load(sample["simple"])
    baked = panoprep.bake_depth(simple, layout, str(tmp_path / "depth"), res=256, encoding="f16")
    assert (tmp_path / "depth" / "layout.json").exists()
    dense = panoprep.load(sample["dense"])
    informed = panoprep.bake_depth(dense, baked, str(tmp_path / "scene"), res=256, scene_depth=True)
    probe = informed.to_dict()["probes"][0]
    assert probe["scene_depth"].endswith("p0.exr") and probe["depth"].endswith("p0.exr") and probe["depth"] != probe["scene_depth"]
    assert np.isfinite(panoprep.render(simple, informed, at=layout.views[0], width=64, blend=3)).all()
    moved = panoprep.render(simple, informed, at=layout.views[0], width=64, blend=3, reproject=0.1)
    assert np.isfinite(moved).all()
    with pytest.raises(panoprep.UsageError, match="reproject"):
        panoprep.render(simple, informed, at=layout.views[0], width=64, reproject=2)
    img = panoprep.render(simple, baked, at=layout.views[0], width=128)
    assert img.dtype == np.float32 and img.shape == (64, 128, 3)
    assert np.isfinite(img).all() and img.max() > 0
    # A blend of three with and without agreement: both finite, and not the same image.
    agreeing = panoprep.render(simple, baked, at=layout.views[0], width=128, blend=3)
    plain = panoprep.render(simple, baked, at=layout.views[0], width=128, blend=3, blend_agree=0)
    assert np.isfinite(agreeing).all() and not np.array_equal(agreeing, plain)
    index = panoprep.render(simple, baked, probe=layout.probe_names[0], width=128, mode="probe-index")
    assert not np.array_equal(index, img)
    for kwargs, message in [({}, "at="), ({"at": (0, 1, 0), "mode": "fancy"}, "mode: 'fancy'"),
                            ({"probe": "nobody"}, "no probe is named"), ({"at": (0, 1, 0), "width": 127}, "even"),
                            ({"at": (0, 1, 0), "blend": 2, "blend_agree": -1}, "blend_agree")]:
        with pytest.raises(panoprep.UsageError, match=message):
            panoprep.render(simple, baked, **kwargs)
    with pytest.raises(panoprep.UsageError, match="faces=N"):
        panoprep.decimate(simple)
    with pytest.raises(panoprep.UsageError, match="cull needs a layout"):
        panoprep.decimate(simple, faces=10, cull=True)
    with pytest.raises(panoprep.UsageError, match="encoding"):
        panoprep.bake_depth(simple, layout, str(tmp_path / "x"), encoding="f8")


def test_long_calls_release_the_gil(sample):
    dense = panoprep.load(sample["dense"])
    layout = panoprep.Layout.load(sample["layout"])
    done = threading.Event()
    result = {}

    def work():
        result["faces"] = panoprep.decimate(dense, faces=300, layout=layout, cull=True)[0].face_count
        done.set()

    t = threading.Thread(target=work)
    ticks = 0
    t.start()
    while not done.is_set():  # runs only while the call has let the GIL go
        ticks += 1
    t.join()
    assert result["faces"] <= 300
    assert ticks > 10000, ticks


def test_progress_reaches_100_and_a_callbacks_error_stops_the_call(sample):
    dense = panoprep.load(sample["dense"])
    layout = panoprep.Layout.load(sample["layout"])
    seen = []
    panoprep.decimate(dense, faces=300, layout=layout, progress=lambda label, pct: seen.append((label, pct)))
    assert seen and seen[-1] == ("decimation", 100)
    # Each stage's own percentages rise (culling comes first: a layout culls by default).
    for label in {l for l, _ in seen}:
        mine = [p for l, p in seen if l == label]
        assert mine == sorted(mine), (label, mine)

    def stop(label, pct):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        panoprep.decimate(dense, faces=300, layout=layout, progress=stop)


def test_ctrl_c_interrupts_a_long_call(sample):
    dense = panoprep.load(sample["dense"])
    simple = panoprep.load(sample["simple"])
    layout = panoprep.Layout.load(sample["layout"])
    ticks = []

    def press_ctrl_c_once_started(label, pct):
        ticks.append(pct)
        if len(ticks) == 1:
            _thread.interrupt_main()  # as SIGINT: seen at the call's next percentage

    with pytest.raises(KeyboardInterrupt):
        panoprep.silhouette(dense, simple, layout, width=256, walk_samples=400, progress=press_ctrl_c_once_started)
    assert len(ticks) == 1 and ticks[0] < 100
    # The library is usable after it.
    assert panoprep.silhouette(dense, simple, layout, width=64)["mean"]["coverage_error"] >= 0


def test_help_reads_like_the_programs():
    doc = panoprep.decimate.__doc__
    for word in ("faces", "ratio", "max_error_deg", "layout", "cull", "progress", "Returns (mesh, report)"):
        assert word in doc, word


def test_advise_and_moving_a_scene_are_the_programs(cli, sample, tmp_path):
    layout = panoprep.Layout.load(sample["layout"])
    simple = panoprep.load(sample["simple"])
    dense = panoprep.load(sample["dense"])
    advice = panoprep.advise(simple, layout, dense=dense)
    code, _, err = run_cli(cli, "advise", sample["simple"], "--layout", sample["layout"], "--dense", sample["dense"],
                           "--report", tmp_path / "a.json")
    assert code == 0, err
    cli_advice = json.loads((tmp_path / "a.json").read_text())
    assert without_times(advice) == without_times(cli_advice)
    assert advice["image"]["width"] > 0 and advice["image"]["steps"]
    # A scene read in centimetres, moved as `convert --scale` moves it.
    moved = dense.scaled_and_moved(100.0, (1e6, 0, 0))
    assert moved.positions[0][0] == pytest.approx(100 * dense.positions[0][0] + 1e6)
    big = layout.scaled_and_moved(100.0, (1e6, 0, 0))
    assert big.views[0][0] == pytest.approx(100 * layout.views[0][0] + 1e6)
    code, _, err = run_cli(cli, "convert", sample["dense"], tmp_path / "m.glb", "--scale", 100, "--translate",
                           "1000000,0,0")
    assert code == 0, err
    written = panoprep.load(str(tmp_path / "m.glb")).positions
    assert written.shape == moved.positions.shape
    assert np.abs(written - moved.positions).max() < 1e-3  # float offsets about a node at 1e6 m
    with pytest.raises(panoprep.UsageError, match="beyond"):
        dense.scaled_and_moved(1e28)
    with pytest.raises(panoprep.UsageError, match="positive"):
        layout.scaled_and_moved(0.0)
