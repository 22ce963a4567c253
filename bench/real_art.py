#!/usr/bin/python3
"""A statue garden of real art no one here wrote, for the benchmarks only.

    bench/real_art.py OUT_DIR [SEED]

Writes OUT_DIR/garden.ply (binary) and OUT_DIR/garden.json (a probe layout
with a 20 x 20 m walk volume, five probes and three views). The art comes
from Debian's libcgal-demo (its data.tar.gz: scanned statues and CAD parts;
scripts/setup installs it where the mirror has it) and nothing is
downloaded:

- 24 statues (armadillo, bunny, elephant, camel, bull, man, bear; closed
  surfaces, 12k-89k faces each) 1.5-2.5 m tall, each sunk 2 cm into a
  closed plinth (touching closed pieces: what `--shells union` joins), on
  two rings 14 and 22 m from the centre;
- 12 heaps of 40 small props (pig, boeing, anchor, rotor, spool, pinion,
  helmet, hand, elk, head; 0.15-0.4 m, mostly open surfaces) 6-18 m out:
  the clutter of separate pieces edge collapse cannot merge (`--shells
  wrap`);
- 8 closed blocks 34 m out and an 80 x 80 m ground of 3,200 faces.

Each part has a colour, varied a vertex, for the projection benchmarks.
The same seed gives the same file: 2.0 M faces, 537 pieces once welded, 391
of them closed.
"""
import json
import math
import os
import sys
import tarfile

import numpy as np

DATA = "/usr/share/doc/libcgal-dev/data.tar.gz"
STATUES = ["armadillo", "bunny00", "refined_elephant", "camel", "bull", "man", "bear"]
PROPS = ["pig", "boeing", "anchor", "rotor", "spool", "pinion", "helmet", "hand", "elk", "head"]


def read_off(text):
    """Vertices (n, 3) and triangles (m, 3) of an OFF file (polygons fanned;
    colours after a vertex's or face's numbers are left out)."""
    lines = [l.split("#", 1)[0].split() for l in text.splitlines()]
    lines = [l for l in lines if l]
    if lines[0][0] != "OFF":
        raise ValueError("not an OFF file")
    head = lines[0][1:] if len(lines[0]) > 1 else lines[1]
    first = 1 if len(lines[0]) > 1 else 2
    nv, nf = int(head[0]), int(head[1])
    verts = np.array([[float(x) for x in l[:3]] for l in lines[first:first + nv]])
    tris = []
    for l in lines[first + nv:first + nv + nf]:
        idx = [int(x) for x in l[1:1 + int(l[0])]]
        tris.extend([idx[0], idx[j], idx[j + 1]] for j in range(1, len(idx) - 1))
    return verts, np.array(tris, dtype=np.int64)


def load_models(names):
    out = {}
    with tarfile.open(DATA) as tar:
        for name in names:
            member = tar.getmember("data/meshes/%s.off" % name)
            out[name] = read_off(tar.extractfile(member).read().decode("ascii", "replace"))
    return out


def normalised(model, size):
    """The model with its largest extent `size`, centred in x and z, standing on y = 0."""
    v, f = model
    lo, hi = v.min(axis=0), v.max(axis=0)
    v = (v - [(lo[0] + hi[0]) / 2, lo[1], (lo[2] + hi[2]) / 2]) * (size / (hi - lo).max())
    return v, f


def rotated_y(v, angle):
    c, s = math.cos(angle), math.sin(angle)
    r = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return v @ r.T


def box(lo, hi):
    """A closed box, normals out."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = np.array([[x0, y0, z0], [x1, y0, z0], [x0, y1, z0], [x1, y1, z0], [x0, y0, z1], [x1, y0, z1], [x0, y1, z1],
                  [x1, y1, z1]])
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    f = [[a, b, c] for a, b, c, d in quads] + [[a, c, d] for a, b, c, d in quads]
    return v.astype(np.float64), np.array(f, dtype=np.int64)


def ground(size, n):
    xs = np.linspace(-size / 2, size / 2, n + 1)
    gx, gz = np.meshgrid(xs, xs, indexing="ij")
    v = np.stack([gx.ravel(), np.zeros(gx.size), gz.ravel()], axis=1)
    f = []
    for i in range(n):
        for j in range(n):
            a = i * (n + 1) + j
            b, c, d = a + 1, a + n + 1, a + n + 2
            f += [[a, b, d], [a, d, c]]  # normals up
    return v, np.array(f, dtype=np.int64)


def compose(seed):
    rng = np.random.default_rng(seed)
    paint = np.random.default_rng(seed + 1000)  # colours: the geometry's draws stay as they are
    models = load_models(STATUES + PROPS)
    parts = [ground(80.0, 40) + ((0.45, 0.42, 0.36),)]
    for ring, radius in enumerate((14.0, 22.0)):
        for k in range(12):
            a = 2 * math.pi * (k + 0.5 * ring) / 12
            centre = np.array([radius * math.cos(a), 0, radius * math.sin(a)])
            w, h = rng.uniform(0.9, 1.4), rng.uniform(0.6, 1.1)
            parts.append(box(centre - [w / 2, 0, w / 2], centre + [w / 2, h, w / 2]) + ((0.62, 0.6, 0.55),))
            v, f = normalised(models[STATUES[(k + 5 * ring) % len(STATUES)]], rng.uniform(1.5, 2.5))
            v = rotated_y(v, rng.uniform(0, 2 * math.pi)) + centre + [0, h - 0.02, 0]
            parts.append((v, f, tuple(paint.uniform(0.3, 0.8, 3))))
    for k in range(12):
        a, r = rng.uniform(0, 2 * math.pi), rng.uniform(6.0, 18.0)
        centre = np.array([r * math.cos(a), 0, r * math.sin(a)])
        for _ in range(40):
            v, f = normalised(models[PROPS[rng.integers(len(PROPS))]], rng.uniform(0.15, 0.4))
            off = rng.normal(0, 0.35, 3) * [1, 0, 1] + [0, rng.uniform(0, 0.25), 0]
            parts.append((rotated_y(v, rng.uniform(0, 2 * math.pi)) + centre + off, f, tuple(paint.uniform(0.1, 0.9, 3))))
    for k in range(8):
        a = 2 * math.pi * (k + 0.5) / 8
        centre = np.array([34 * math.cos(a), 0, 34 * math.sin(a)])
        v, f = box([-4, 0, -3], [4, rng.uniform(5, 9), 3])
        parts.append((rotated_y(v, -a) + centre, f, (0.7, 0.66, 0.6)))
    verts, faces, colours, base = [], [], [], 0
    for v, f, rgb in parts:
        verts.append(v)
        faces.append(f + base)
        # A part's colour, varied a vertex (+-20 %): detail for the probes to project.
        colours.append(np.clip(np.array(rgb) * paint.uniform(0.8, 1.2, (len(v), 1)), 0, 1))
        base += len(v)
    return np.concatenate(verts), np.concatenate(faces), np.concatenate(colours)


def write_ply(path, v, f, c):
    tmp = path + ".tmp"
    with open(tmp, "wb") as out:
        out.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
                   "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                   "element face %d\nproperty list uchar int vertex_indices\nend_header\n" % (len(v), len(f))).encode())
        rows = np.empty(len(v), dtype=[("p", "<f4", 3), ("c", "u1", 3)])
        rows["p"], rows["c"] = v, np.round(c * 255)
        out.write(rows.tobytes())
        rows = np.empty(len(f), dtype=[("n", "u1"), ("i", "<i4", 3)])
        rows["n"], rows["i"] = 3, f
        out.write(rows.tobytes())
    os.replace(tmp, path)


def layout():
    probes = [[0, 1.7, 0], [7, 1.7, 0], [-7, 1.7, 0], [0, 1.7, 7], [0, 1.7, -7]]
    return {"version": 1, "global_probe": "p0", "fallback_color": [0.5, 0.5, 0.5],
            "probes": [{"name": "p%d" % i, "position": p, "weight": 1.0} for i, p in enumerate(probes)],
            "views": [[-4, 1.6, 5], [5, 1.6, -3], [2, 1.6, 8]],
            "walk_volumes": [{"min": [-10, 1.2, -10], "max": [10, 2.0, 10]}]}


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    if not os.path.exists(DATA):
        sys.exit("real_art.py: %s is missing (apt-get install libcgal-demo)" % DATA)
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    v, f, c = compose(int(sys.argv[2]) if len(sys.argv) > 2 else 1)
    write_ply(os.path.join(out, "garden.ply"), v, f, c)
    with open(os.path.join(out, "garden.json"), "w") as j:
        json.dump(layout(), j, indent=1)
    print("%s: %d vertices, %d faces" % (os.path.join(out, "garden.ply"), len(v), len(f)))


if __name__ == "__main__":
    main()
