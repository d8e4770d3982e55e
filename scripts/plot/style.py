"""Figure style and the Plot helper shared by every granlc figure.

Sizes are in inches and default to the paper's column width, 3.4 in (granlc plot --width,
--height). Fonts are 8 pt (tick labels 7 pt, legends 6.5 pt), lines 1 pt, markers 3 pt:
readable when the figure is printed at that width. Colours: friction mu_p by the viridis
map on a log scale (mu_p = 0 drawn with the lowest colour), aspect ratio by the tab10 cycle.

Every figure's data is also written as CSV beside the image (same basename, .csv), with
comment lines naming the kind and each panel's axis labels, then the columns
panel,series,x,y,y_err,z (z: the colour value of map kinds, else empty).
Writes are atomic: image and CSV go to temporary names and are renamed into place only
when both are complete.
"""
import csv
import io
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import colors as mcolors  # noqa: E402

from errors import InputError  # noqa: E402

DEFAULT_WIDTH = 3.4   # in, one column of the paper
DEFAULT_HEIGHT = 2.6  # in, single-panel kinds (multi-panel kinds choose their own)
MU_FLOOR = 1e-4       # mu_p = 0 is drawn at this value on the log colour scale

plt.rcParams.update({
    "font.size": 8, "axes.labelsize": 8, "axes.titlesize": 8,
    "xtick.labelsize": 7, "ytick.labelsize": 7, "legend.fontsize": 6.5,
    "legend.frameon": False, "lines.linewidth": 1.0, "lines.markersize": 3,
    "axes.linewidth": 0.6, "xtick.major.width": 0.6, "ytick.major.width": 0.6,
    "savefig.facecolor": "white", "figure.facecolor": "white",
    "pdf.fonttype": 42,
})

MU_CMAP = plt.get_cmap("viridis")


def mu_norm(mus):
    pos = [m for m in mus if m > 0]
    hi = max(pos) if pos else 1.0
    lo = min([MU_FLOOR] + pos)
    if hi <= lo:
        hi = lo * 10
    return mcolors.LogNorm(vmin=lo, vmax=hi)


def mu_colour(mu, norm):
    return MU_CMAP(norm(max(mu, norm.vmin)))


def alpha_colour(index):
    return plt.get_cmap("tab10")(index % 10)


def set_mu_axis(ax, axis="x"):
    """symlog axis for mu_p: linear below 1e-3 (so that mu_p = 0 is shown), log above."""
    if axis == "x":
        ax.set_xscale("symlog", linthresh=1e-3, linscale=0.5)
    else:
        ax.set_yscale("symlog", linthresh=1e-3, linscale=0.5)


def mu_colourbar(plot, ax, norm, label=r"$\mu_p$"):
    sm = plt.cm.ScalarMappable(norm=norm, cmap=MU_CMAP)
    cb = plot.fig.colorbar(sm, ax=ax, pad=0.02, fraction=0.06)
    cb.set_label(label)
    return cb


def _num(v):
    if v is None:
        return ""
    v = float(v)
    return "" if math.isnan(v) else repr(v)


class Plot:
    """One figure: matplotlib axes plus the plotted data (for the CSV) and the labels."""

    def __init__(self, kind, width, height, nrows=1, ncols=1, sharex=False, dpi=100):
        self.kind = kind
        self.width = width
        self.height = height
        self.fig, axes = plt.subplots(nrows, ncols, figsize=(width, height), dpi=dpi,
                                      sharex=sharex, squeeze=False, layout="constrained")
        self.axes = [a for row in axes for a in row]
        self.panels = [{"xlabel": "", "ylabel": "", "title": ""} for _ in self.axes]
        self.rows = []
        self.notes = []

    def ax(self, i=0):
        return self.axes[i]

    def label(self, i, xlabel, ylabel, title=""):
        ax = self.axes[i]
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        if title:
            ax.set_title(title)
        self.panels[i] = {"xlabel": xlabel, "ylabel": ylabel, "title": title}

    def add(self, panel, series, xs, ys, yerr=None, z=None):
        n = len(xs)
        for k in range(n):
            self.rows.append((panel, series, xs[k], ys[k],
                              None if yerr is None else yerr[k],
                              None if z is None else (z[k] if hasattr(z, "__len__") else z)))

    def note(self, text):
        self.notes.append(text)

    def csv_text(self):
        buf = io.StringIO()
        buf.write(f"# granlc figure: {self.kind}\n")
        for i, p in enumerate(self.panels):
            buf.write(f"# panel {i}: x = {p['xlabel']}; y = {p['ylabel']}\n")
        for n in self.notes:
            buf.write(f"# note: {n}\n")
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(["panel", "series", "x", "y", "y_err", "z"])
        for (panel, series, x, y, e, z) in self.rows:
            w.writerow([panel, series, _num(x), _num(y), _num(e), _num(z)])
        return buf.getvalue()

    def check_complete(self):
        if not self.rows:
            raise InputError(f"--kind {self.kind}: nothing to plot")
        for i, p in enumerate(self.panels):
            if not p["xlabel"] or not p["ylabel"]:
                raise RuntimeError(f"kind {self.kind}: panel {i} has no axis labels")

    def image_bytes(self, fmt="png", dpi=100):
        self.check_complete()
        buf = io.BytesIO()
        self.fig.savefig(buf, format=fmt, dpi=dpi)
        plt.close(self.fig)
        return buf.getvalue()

    def save(self, out, dpi):
        """Write out (png or pdf) and its CSV atomically; returns the result summary."""
        self.check_complete()
        base, ext = os.path.splitext(out)
        fmt = ext.lower().lstrip(".")
        if fmt not in ("png", "pdf"):
            raise InputError(f"--out {out}: the image must be a .png or .pdf file")
        csv_path = base + ".csv"
        tag = f".tmp.{os.getpid()}"
        img_tmp, csv_tmp = out + tag, csv_path + tag
        try:
            self.fig.savefig(img_tmp, format=fmt, dpi=dpi)
            with open(csv_tmp, "w", encoding="utf-8") as f:
                f.write(self.csv_text())
            os.replace(img_tmp, out)
            os.replace(csv_tmp, csv_path)
        finally:
            for t in (img_tmp, csv_tmp):
                if os.path.exists(t):
                    os.remove(t)
            plt.close(self.fig)
        return {"image": out, "csv": csv_path, "kind": self.kind, "width_in": self.width,
                "height_in": self.height, "dpi": dpi,
                "pixels": [int(round(self.width * dpi)), int(round(self.height * dpi))],
                "panels": self.panels, "rows": len(self.rows), "notes": self.notes}
