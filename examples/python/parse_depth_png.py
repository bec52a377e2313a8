#!/usr/bin/env python3
"""Parse a depth PNG (16-bit mm, docs/formats.md) and plot the wrinkles on it.

  python3 examples/python/parse_depth_png.py DEPTH.png CAMERA.yaml [MASK.png] [--out wrinkles.png]

Without arguments it renders a committed flatten8 state first (exp1) and parses that. The plot
needs matplotlib (Debian python3-matplotlib); without it the wrinkles are printed only.
"""

import argparse
import tempfile

import numpy as np

import clothbench as cb


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("depth", nargs="?")
    ap.add_argument("camera", nargs="?")
    ap.add_argument("mask", nargs="?", default="")
    ap.add_argument("--method", default="geometry", choices=["geometry", "clustering"])
    ap.add_argument("--out", default="wrinkles.png")
    a = ap.parse_args()
    if not a.depth:
        d = tempfile.mkdtemp(prefix="clothbench_")
        cell = cb.make_cell(cb.cell_spec(snapshot=cb.flatten8_state("exp1"),
                                         framing="follow_cloth", table_size=(4, 4)))
        cell.capture().save(d)
        a.depth, a.camera, a.mask = d + "/depth.png", d + "/camera.yaml", d + "/mask.png"
    frame = cb.load_frame(a.depth, a.camera, a.mask)
    p = cb.parse(frame, method=a.method, maps=True)
    print(p.summary())
    for k, w in enumerate(p.wrinkles[:5]):
        print("wrinkle %d: length %.3f m, height %.4f m, score %.2f, %d triplets"
              % (k, w.length, w.mean_height, w.score, len(w.triplets)))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not installed: no plot")
        return
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    ax[0].imshow(frame.depth, cmap="viridis")
    for w in p.wrinkles:
        ax[0].plot(w.polyline_px[:, 0], w.polyline_px[:, 1], "r-", lw=2)
    ax[0].set_title("depth [m] and wrinkles (%s)" % a.method)
    if "shape_index" in p.maps:
        ax[1].imshow(np.where(p.maps["valid"] > 0, p.maps["shape_index"], np.nan), cmap="coolwarm")
        ax[1].set_title("shape index")
    fig.savefig(a.out, dpi=100, bbox_inches="tight")
    print("wrote", a.out)


if __name__ == "__main__":
    main()
