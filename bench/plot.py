#!/usr/bin/env python3
"""Bar charts of the speedup per control parameter, after the paper's
Figures 7 (Phong) and 8 (Texture), from `shaderjit bench`'s results.json.

Usage: python3 bench/plot.py RESULTS.json OUT_DIR

One group of bars per parameter: our cache reader's speedup (original time /
reader time, exact mode) at each resolution the bench ran, and, for Texture,
the paper's Table 1 ratio. The paper gives no per-parameter Phong numbers, so
Figure 7 shows its stated range (1.4 to 7.4) as a band and its thresholds
(3x, 7x) as lines. Log scale: the ratios span two orders of magnitude.
"""

import json
import sys

import matplotlib

matplotlib.use("Agg")  # no display on a build machine
import matplotlib.pyplot as plt  # noqa: E402


def plot_shader(results, shader, figure, path):
    groups = []  # (label, {param: ratio})
    params = None
    paper = {}
    for res in results["resolutions"]:
        for sh in res["shaders"]:
            if sh["shader"] != shader:
                continue
            params = [r["param"] for r in sh["rows"]]
            label = "shaderjit, %dx%d" % (res["width"], res["height"])
            groups.append((label, {r["param"]: r["exact"]["ratio"]
                                   for r in sh["rows"]}))
            for r in sh["rows"]:
                if r.get("paper_ratio") is not None:
                    paper[r["param"]] = r["paper_ratio"]
            title = sh["title"]
    if params is None:
        return
    if paper:
        groups.append(("paper (Table 1, 320x243)", paper))

    n = len(groups)
    width = 0.8 / n
    colours = ["#4C72B0", "#55A868", "#C44E52", "#8172B2"]
    fig, ax = plt.subplots(figsize=(max(6, 0.6 * len(params) + 2), 4.2))
    for g, (label, ratios) in enumerate(groups):
        xs = [k + (g - (n - 1) / 2) * width for k in range(len(params))]
        ys = [ratios.get(p, float("nan")) for p in params]
        colour = "#999999" if label.startswith("paper") else colours[g % 4]
        ax.bar(xs, ys, width, label=label, color=colour)
    ax.set_yscale("log")
    ax.axhline(1.0, color="black", linewidth=0.8)
    if shader == "phong":
        ax.axhspan(1.4, 7.4, color="#DDDDDD", alpha=0.5, zorder=0,
                   label="paper's range (1.4-7.4)")
        for t in (3, 7):
            ax.axhline(t, color="#777777", linestyle="--", linewidth=0.8)
    else:
        for t in (25, 90):
            ax.axhline(t, color="#777777", linestyle="--", linewidth=0.8)
    ax.set_xticks(range(len(params)))
    ax.set_xticklabels(params, rotation=45, ha="right")
    ax.set_ylabel("speedup (original / cache reader)")
    ax.set_title("Figure %d: relative speedup due to specialization for %s"
                 % (figure, title))
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot.py RESULTS.json OUT_DIR")
    with open(sys.argv[1]) as f:
        results = json.load(f)
    plot_shader(results, "phong", 7, sys.argv[2] + "/figure7.png")
    plot_shader(results, "texture", 8, sys.argv[2] + "/figure8.png")


if __name__ == "__main__":
    main()
