#!/usr/bin/env python3
"""The popping measure of panoprep_bench_between as one SVG: per step along
the walk path, the renderer's change between consecutive frames over the
reference's (WS-MSE ratio), over the whole frame and over the pixels that
changed probe, a line per mesh and variant, with the target (2) marked.
Usage: popping_plot.py DIR SVG  (DIR as PANOPREP_POPPING_DIR left it)."""
import csv
import glob
import math
import os
import sys

W, H, PAD = 420, 260, 50
COLORS = {"naive": "#7f7f7f", "best": "#1f77b4", "blend3": "#2ca02c", "agree3": "#ff7f0e", "agree3depth": "#9467bd", "reprojected": "#8c564b"}
DASH = {"low": "", "dense": "5,3"}


def load(d):
    series = []
    for path in sorted(glob.glob(os.path.join(d, "*.csv"))):
        mesh, variant = os.path.basename(path)[:-4].split("_", 1)
        with open(path) as f:
            rows = list(csv.DictReader(f))
        series.append((mesh, variant, rows))
    return series


def panel(ox, title, series, column):
    ymax = max([2.5] + [float(r[column]) for _, _, rows in series for r in rows if math.isfinite(float(r[column]))])
    steps = max(len(rows) for _, _, rows in series)
    sx = lambda i: ox + PAD + (W - 2 * PAD) * i / max(steps - 1, 1)
    sy = lambda y: H - PAD - (H - 2 * PAD) * min(y, ymax) / ymax
    out = ['<text x="%g" y="20" font-size="13" text-anchor="middle">%s</text>' % (ox + W / 2, title)]
    out.append('<line x1="%g" y1="%g" x2="%g" y2="%g" stroke="black"/>' % (sx(0), sy(0), sx(steps - 1), sy(0)))
    out.append('<line x1="%g" y1="%g" x2="%g" y2="%g" stroke="black"/>' % (sx(0), sy(0), sx(0), sy(ymax)))
    out.append('<line x1="%g" y1="%g" x2="%g" y2="%g" stroke="#d62728" stroke-dasharray="2,2"/>' %
               (sx(0), sy(2), sx(steps - 1), sy(2)))
    out.append('<text x="%g" y="%g" font-size="10" fill="#d62728">target 2</text>' % (sx(steps - 1) - 40, sy(2) - 4))
    for k in range(0, 5):
        y = ymax * k / 4
        out.append('<text x="%g" y="%g" font-size="10" text-anchor="end">%.1f</text>' % (sx(0) - 4, sy(y) + 3, y))
    out.append('<text x="%g" y="%g" font-size="11" text-anchor="middle">step (2 cm)</text>' % (ox + W / 2, H - 12))
    for mesh, variant, rows in series:
        pts = " ".join("%.1f,%.1f" % (sx(int(r["step"])), sy(float(r[column]))) for r in rows)
        out.append('<polyline fill="none" stroke="%s" stroke-dasharray="%s" points="%s"/>' %
                   (COLORS.get(variant, "black"), DASH.get(mesh, ""), pts))
    return "\n".join(out)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    series = load(sys.argv[1])
    if not series:
        sys.exit("popping_plot.py: no CSV in " + sys.argv[1])
    legend = []
    for i, (mesh, variant, _) in enumerate(series):
        y = H + 10 + 14 * i
        legend.append('<line x1="60" y1="%d" x2="90" y2="%d" stroke="%s" stroke-dasharray="%s"/>'
                      '<text x="96" y="%d" font-size="11">%s, %s</text>' %
                      (y, y, COLORS.get(variant, "black"), DASH.get(mesh, ""), y + 4, mesh, variant))
    height = H + 20 + 14 * len(series)
    svg = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif">' % (2 * W, height),
           '<rect width="100%" height="100%" fill="white"/>',
           panel(0, "renderer / reference change, whole frame", series, "ratio"),
           panel(W, "over the pixels that changed probe", series, "ratio_over_switched")] + legend + ["</svg>"]
    tmp = sys.argv[2] + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(svg) + "\n")
    os.replace(tmp, sys.argv[2])


if __name__ == "__main__":
    main()
