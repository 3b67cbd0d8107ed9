#!/usr/bin/python3
"""Outcome of a robustness campaign against each drawn parameter.

Reads DIR/campaign.csv written by `aerondt campaign` and writes
DIR/summary.png: one small scatter panel per drawn parameter (the columns
between `seed` and `exit_code`), each run a dot at its drawn value, on the
row of its outcome (measured / failed / unsafe), so the edge of the envelope
shows as the value where dots move up a row.

Uses Debian's matplotlib (python3-matplotlib) only:
  /usr/bin/python3 tools/plot_campaign.py DIR
Exit code 2 without matplotlib (the campaign warns and writes no png).
"""
import csv
import math
import os
import sys

OUTCOMES = ["measured", "failed", "unsafe"]
COLORS = {"measured": "tab:green", "failed": "tab:orange", "unsafe": "tab:red"}


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 1
    folder = sys.argv[1]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"plot_campaign: matplotlib is not available ({e}); no summary.png", file=sys.stderr)
        return 2
    with open(os.path.join(folder, "campaign.csv"), newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = list(reader)
    first, last = header.index("seed") + 1, header.index("exit_code")
    params = header[first:last]
    col = {name: i for i, name in enumerate(header)}
    if not params or not rows:
        print("plot_campaign: no drawn parameters or no runs; no summary.png", file=sys.stderr)
        return 0
    n = len(params)
    cols = min(4, n)
    nrows = math.ceil(n / cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(3.2 * cols, 2.0 * nrows + 0.6), squeeze=False)
    for k, name in enumerate(params):
        ax = axes[k // cols][k % cols]
        for outcome in OUTCOMES:
            xs, ys = [], []
            for i, r in enumerate(rows):
                if r[col["outcome"]] != outcome or r[col[name]] == "":
                    continue
                xs.append(float(r[col[name]]))
                # a deterministic jitter so that equal outcomes do not overlap
                ys.append(OUTCOMES.index(outcome) + 0.3 * (((i * 0.618034) % 1.0) - 0.5))
            ax.scatter(xs, ys, s=9, color=COLORS[outcome], alpha=0.8, linewidths=0)
        ax.set_title(name, fontsize=8)
        ax.set_yticks(range(len(OUTCOMES)))
        ax.set_yticklabels(OUTCOMES if k % cols == 0 else [], fontsize=7)
        ax.set_ylim(-0.5, len(OUTCOMES) - 0.5)
        ax.tick_params(axis="x", labelsize=7)
        ax.grid(True, axis="x", alpha=0.3)
    for k in range(n, nrows * cols):
        axes[k // cols][k % cols].axis("off")
    counts = {o: sum(1 for r in rows if r[col["outcome"]] == o) for o in OUTCOMES}
    fig.suptitle(f"{len(rows)} runs: " + ", ".join(f"{counts[o]} {o}" for o in OUTCOMES), fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "summary.png"), dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
