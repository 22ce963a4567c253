#!/usr/bin/env python3
"""The curves of bench/tradeoffs.sh as one SVG of small multiples: the
leave-one-out WS-PSNR against each swept setting (a line per depth
encoding in the depth panel), and the silhouette errors against faces.
Usage: tradeoffs_plot.py OUT_DIR SVG  (OUT_DIR as tradeoffs.sh left it)."""
import csv
import math
import os
import sys

out, svg_path = sys.argv[1], sys.argv[2]


def rows(name):
    path = os.path.join(out, name, "sweep.csv")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return list(csv.reader(f))


W, H, PAD = 300, 210, 46  # one panel
COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"]


def panel(ox, oy, title, xlabel, ylabel, series, logx=True):
    """series: [(label, [(x, y)])]; returns SVG text."""
    pts = [p for _, s in series for p in s if math.isfinite(p[1])]
    if not pts:
        return ""
    fx = (lambda v: math.log2(v)) if logx else (lambda v: v)
    x0, x1 = min(fx(p[0]) for p in pts), max(fx(p[0]) for p in pts)
    y0, y1 = min(p[1] for p in pts), max(p[1] for p in pts)
    if x1 == x0:
        x1 = x0 + 1
    if y1 == y0:
        y1 = y0 + 1
    margin = 0.08 * (y1 - y0)
    y0, y1 = y0 - margin, y1 + margin
    sx = lambda v: ox + PAD + (fx(v) - x0) / (x1 - x0) * (W - PAD - 12)
    sy = lambda v: oy + H - PAD + 10 - (v - y0) / (y1 - y0) * (H - PAD - 20)
    t = [f'<g font-family="sans-serif" font-size="10">',
         f'<text x="{ox + W / 2}" y="{oy + 12}" text-anchor="middle" font-size="12">{title}</text>',
         f'<line x1="{ox + PAD}" y1="{oy + H - PAD + 10}" x2="{ox + W - 12}" y2="{oy + H - PAD + 10}" stroke="#444"/>',
         f'<line x1="{ox + PAD}" y1="{oy + 20}" x2="{ox + PAD}" y2="{oy + H - PAD + 10}" stroke="#444"/>',
         f'<text x="{ox + W / 2}" y="{oy + H - 6}" text-anchor="middle">{xlabel}</text>',
         f'<text x="{ox + 10}" y="{oy + H / 2}" text-anchor="middle" transform="rotate(-90 {ox + 10} {oy + H / 2})">{ylabel}</text>']
    for v in sorted({p[0] for p in pts}):
        t.append(f'<text x="{sx(v):.1f}" y="{oy + H - PAD + 22}" text-anchor="middle">{v:g}</text>')
    for k in range(5):
        v = y0 + margin + k * (y1 - y0 - 2 * margin) / 4
        t.append(f'<text x="{ox + PAD - 4}" y="{sy(v) + 3:.1f}" text-anchor="end">{v:.3g}</text>')
    for i, (label, s) in enumerate(series):
        c = COLORS[i % len(COLORS)]
        s = [p for p in s if math.isfinite(p[1])]
        t.append('<polyline fill="none" stroke="%s" stroke-width="1.5" points="%s"/>' %
                 (c, " ".join(f"{sx(x):.1f},{sy(y):.1f}" for x, y in s)))
        for x, y in s:
            t.append(f'<circle cx="{sx(x):.1f}" cy="{sy(y):.1f}" r="2.5" fill="{c}"><title>{label} {x:g}: {y:.4g}</title></circle>')
        if label:
            y = oy + H - PAD - 2 - 12 * (len(series) - 1 - i)
            t.append(f'<text x="{ox + W - 14}" y="{y}" text-anchor="end" fill="{c}">{label}</text>')
    t.append("</g>")
    return "\n".join(t)


panels = []
d = rows("depth")
if d:
    by = {}
    for r in d[1:]:
        by.setdefault(r[1], []).append((float(r[0]), float(r[5])))
    panels.append(("depth-map width", "px (lat-long)", "leave-one-out dB", list(by.items()), True))
for name, title, xlabel in [("image2k", "probe-image width", "px"), ("probes", "probes", "count")]:
    r = rows(name)
    if r:
        col = r[0].index("ws_psnr_db")
        panels.append((title, xlabel, "leave-one-out dB", [("", [(float(x[0]), float(x[col])) for x in r[1:]])],
                       name != "probes"))
f = rows("faces")
if f:
    ws, ch = f[0].index("wrong_surface"), f[0].index("contour_chamfer_deg")
    panels.append(("faces (culled)", "faces", "wrong surface (%)",
                   [("", [(float(x[5]), 100 * float(x[ws])) for x in f[1:]])], True))
    panels.append(("faces (culled)", "faces", "contour chamfer (deg, log10)",
                   [("", [(float(x[5]), math.log10(max(float(x[ch]), 1e-6))) for x in f[1:]])], True))
cols = 3
body = [panel((i % cols) * W, (i // cols) * H, *p) for i, p in enumerate(panels)]
height = H * ((len(panels) + cols - 1) // cols)
with open(svg_path, "w") as fsvg:
    fsvg.write(f'<svg xmlns="http://www.w3.org/2000/svg" width="{cols * W}" height="{height}" '
               f'viewBox="0 0 {cols * W} {height}"><rect width="100%" height="100%" fill="white"/>\n')
    fsvg.write("\n".join(body))
    fsvg.write("\n</svg>\n")
print(f"{len(panels)} panels in {svg_path}")
