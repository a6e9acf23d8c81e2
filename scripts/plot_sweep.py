#!/usr/bin/python3
"""Plot the summary of a `depostress sweep`: SWEEP_DIR/summary.csv -> SWEEP_DIR/summary.png.

One swept key: every statistic against it (mean with a +-1 std band, max as markers).
Two keys: heat maps of the mean over the grid, one per statistic. More: bars per point.
Run with Debian's /usr/bin/python3 (matplotlib, numpy)."""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def main(folder):
    folder = Path(folder)
    with open(folder / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"error: {folder / 'summary.csv'}: no points")
    header = list(rows[0].keys())
    keys = header[1:header.index("realizations_ok")]
    stats = [c[: -len("_mean")] for c in header if c.endswith("_mean")]

    def column(name):
        return np.array([number(r[name]) if r[name] != "" else np.nan for r in rows], dtype=float)

    fig, axes = plt.subplots(1, len(stats), figsize=(4.2 * len(stats), 3.6), squeeze=False)
    for ax, stat in zip(axes[0], stats):
        mean, sd, mx = column(stat + "_mean"), column(stat + "_std"), column(stat + "_max")
        label = "volume metric (24) [Pa]" if stat == "volume_metric" else f"peak |s'| {stat[len('peak_dev_'):]} [Pa]"
        if len(keys) == 1:
            xs = [number(r[keys[0]]) for r in rows]
            numeric = all(x is not None for x in xs)
            x = np.array(xs, dtype=float) if numeric else np.arange(len(rows))
            ax.plot(x, mean, "o-", label="mean")
            ax.fill_between(x, mean - sd, mean + sd, alpha=0.25, label="mean +- std")
            ax.plot(x, mx, "k^", ms=4, label="max")
            if not numeric:
                ax.set_xticks(x, [r[keys[0]] for r in rows], rotation=30)
            ax.set_xlabel(keys[0])
            ax.legend(fontsize=7)
        elif len(keys) == 2:
            a = list(dict.fromkeys(r[keys[0]] for r in rows))
            b = list(dict.fromkeys(r[keys[1]] for r in rows))
            grid = np.full((len(a), len(b)), np.nan)
            for r, m in zip(rows, mean):
                grid[a.index(r[keys[0]]), b.index(r[keys[1]])] = m
            im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
            ax.set_xticks(range(len(b)), b)
            ax.set_yticks(range(len(a)), a)
            ax.set_xlabel(keys[1])
            ax.set_ylabel(keys[0])
            for i in range(len(a)):
                for j in range(len(b)):
                    if np.isfinite(grid[i, j]):
                        ax.text(j, i, f"{grid[i, j]:.3g}", ha="center", va="center", color="w", fontsize=7)
            fig.colorbar(im, ax=ax, shrink=0.8)
            label = "mean " + label
        else:
            x = np.arange(len(rows))
            ax.bar(x, mean, yerr=sd, capsize=2)
            ax.set_xlabel("sweep point (see summary.csv)")
        ax.set_title(label, fontsize=9)
    fig.suptitle(f"depostress sweep: {folder.name}", fontsize=10)
    fig.tight_layout()
    fig.savefig(folder / "summary.png", dpi=120)
    print(f"plot_sweep: {folder / 'summary.png'}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_sweep.py SWEEP_DIR")
    main(sys.argv[1])
