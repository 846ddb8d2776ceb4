# mop report: renders the figure specifications written by mop::report (C++) with matplotlib.
# Embedded into the mop library at build time and written next to the specifications when a
# report is made; run by Debian's /usr/bin/python3 (python3-matplotlib).
#
# usage: plot.py SPEC.json OUTDIR    (SPEC: {"dpi": n, "figures": [{"file", "size", "grid",
#                                      "title", "panels": [...]}, ...]}; every figure is drawn
#                                      from its own data only: the C++ side decides what is shown)
# exit status: 0 ok, 3 matplotlib missing, 1 anything else (message on stderr)

import json
import os
import sys


def main():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        sys.stderr.write("matplotlib is not importable: %s\n" % e)
        return 3
    if len(sys.argv) != 3:
        sys.stderr.write("usage: plot.py SPEC.json OUTDIR\n")
        return 1
    with open(sys.argv[1]) as f:
        spec = json.load(f)
    outdir = sys.argv[2]
    dpi = spec.get("dpi", 100)
    plt.rcParams.update({"font.size": 9, "axes.titlesize": 10, "figure.titlesize": 12,
                         "legend.fontsize": 8, "axes.grid": False})
    for fig in spec["figures"]:
        render(plt, fig, os.path.join(outdir, fig["file"]), dpi)
    return 0


def render(plt, fig, path, dpi):
    rows, cols = fig.get("grid", [1, 1])
    w, h = fig.get("size", [6.4, 4.8])
    f, axes = plt.subplots(rows, cols, figsize=(w, h), squeeze=False)
    panels = fig["panels"]
    for i, ax in enumerate(axes.flat):
        if i >= len(panels):
            ax.axis("off")
            continue
        p = panels[i]
        kind = p["type"]
        if kind == "lines":
            lines(ax, p)
        elif kind == "matrix":
            matrix(f, ax, p)
        elif kind == "bars":
            bars(ax, p)
        elif kind == "scatter":
            scatter(f, ax, p)
        else:
            raise ValueError("%s: unknown panel type %r" % (fig["file"], kind))
    if fig.get("title"):
        f.suptitle(fig["title"])
    f.tight_layout()
    f.savefig(path, dpi=dpi)
    plt.close(f)


def axis_labels(ax, p):
    if p.get("title"):
        ax.set_title(p["title"])
    if p.get("xlabel"):
        ax.set_xlabel(p["xlabel"])
    if p.get("ylabel"):
        ax.set_ylabel(p["ylabel"])
    if p.get("xlim"):
        ax.set_xlim(*p["xlim"])
    if p.get("ylim"):
        ax.set_ylim(*p["ylim"])


def num(values, missing=float("nan")):
    # JSON null (NaN on the C++ side) -> missing
    return [missing if v is None else v for v in values]


def lines(ax, p):
    for s in p["series"]:
        kw = {}
        for key in ("color", "marker", "linestyle", "linewidth", "markersize", "alpha"):
            if key in s:
                kw[key] = s[key]
        x, y = num(s["x"]), num(s["y"])
        ax.plot(x, y, label=s.get("label"), **kw)
        if s.get("band"):
            band = num(s["band"], 0.0)
            lo = [a - b for a, b in zip(y, band)]
            hi = [a + b for a, b in zip(y, band)]
            ax.fill_between(x, lo, hi, alpha=0.15, color=ax.lines[-1].get_color(), linewidth=0)
    if p.get("xticks"):
        ax.set_xticks(p["xticks"])
    if p.get("grid", True):
        ax.grid(True, alpha=0.3)
    axis_labels(ax, p)
    if any(s.get("label") for s in p["series"]):
        ax.legend(loc=p.get("legend", "best"), ncol=p.get("legend_columns", 1))


def matrix(f, ax, p):
    m = p["values"]
    vmin, vmax = p.get("vmin", 0.0), p.get("vmax", 1.0)
    im = ax.imshow(m, cmap=p.get("cmap", "Blues"), vmin=vmin, vmax=vmax,
                   interpolation="nearest", aspect="auto")
    ax.set_xticks(range(len(p["col_labels"])))
    ax.set_xticklabels(p["col_labels"], rotation=p.get("xrotation", 90))
    ax.set_yticks(range(len(p["row_labels"])))
    ax.set_yticklabels(p["row_labels"])
    text = p.get("text")
    if text:
        fs = p.get("text_size", 7)
        for i, row in enumerate(text):
            for j, t in enumerate(row):
                if t == "":
                    continue
                dark = m[i][j] > vmin + 0.6 * (vmax - vmin)
                ax.text(j, i, t, ha="center", va="center", fontsize=fs,
                        color="white" if dark else "black")
    axis_labels(ax, p)
    if p.get("colorbar"):
        cb = f.colorbar(im, ax=ax, fraction=0.046, pad=0.04)
        cb.set_label(p["colorbar"])


def bars(ax, p):
    cats = p["categories"]
    groups = p["groups"]
    n = max(1, len(groups))
    width = 0.8 / n
    for k, g in enumerate(groups):
        xs = [i - 0.4 + width * (k + 0.5) for i in range(len(cats))]
        kw = {}
        if "color" in g:
            kw["color"] = g["color"]
        errors = num(g["errors"], 0.0) if g.get("errors") else None
        ax.bar(xs, num(g["values"]), width, yerr=errors, capsize=2, label=g.get("label"), **kw)
    ax.set_xticks(range(len(cats)))
    ax.set_xticklabels(cats, rotation=p.get("rotation", 45), ha="right" if p.get("rotation", 45) else "center")
    ax.grid(True, axis="y", alpha=0.3)
    axis_labels(ax, p)
    if any(g.get("label") for g in groups) and len(groups) > 1:
        ax.legend(loc=p.get("legend", "best"), ncol=p.get("legend_columns", 1))


def scatter(f, ax, p):
    sc = ax.scatter(p["x"], p["y"], s=p.get("sizes", 20), c=p.get("colors"),
                    cmap=p.get("cmap", "viridis"), alpha=p.get("alpha", 0.7), edgecolors="none")
    ax.grid(True, alpha=0.3)
    axis_labels(ax, p)
    if p.get("colorbar") and p.get("colors") is not None:
        cb = f.colorbar(sc, ax=ax, fraction=0.046, pad=0.04)
        cb.set_label(p["colorbar"])


if __name__ == "__main__":
    sys.exit(main())
