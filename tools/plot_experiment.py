#!/usr/bin/python3
"""Plots of an inspection run like the paper's state figure (Fig. "states").

Reads OUT_DIR/flight.csv (or OUT_DIR/flight.csv.gz, `aerondt run
--log-compress`), OUT_DIR/truth.csv (if present; matched to the flight log by
time when `--log-rate` wrote the flight log at another rate) and
OUT_DIR/events.jsonl written by aerondt's VehicleRuntime and writes
OUT_DIR/experiment.png with three panels over time:
  1. position: reference p_r (dashed) vs odometry p, per axis, with the
     inspection state number (paper, Section "Inspection algorithm") above;
  2. roll, pitch, yaw (deg);
  3. estimated external force (solid) vs true contact force (dotted, from the
     simulator's ground truth), the good-and-stable NDT readings shaded green.
Also OUT_DIR/force_zoom.png: the force panel around the contact.

Uses Debian's matplotlib (python3-matplotlib) and numpy only:
  /usr/bin/python3 tools/plot_experiment.py OUT_DIR [--show]
"""
import argparse
import gzip
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

STATE_NAMES = {1: "Idle", 2: "Approach", 3: "Prepare", 4: "Move fwd", 5: "Measure",
               6: "Detach", 7: "Hover", 8: "Home", 9: "Land", 10: "SafeStop"}
AXES = "xyz"
COLORS = ["tab:red", "tab:green", "tab:blue"]


def load_csv(path):
    """PATH, or PATH.gz when only that exists (read as a stream); None if neither."""
    if not os.path.exists(path) and os.path.exists(path + ".gz"):
        try:
            with gzip.open(path + ".gz", "rt") as f:
                lines = []
                try:
                    for line in f:
                        lines.append(line)
                except EOFError:  # a run killed mid-write: the rows before the cut
                    pass
            if lines and not lines[-1].endswith("\n"):
                lines.pop()
            data = np.genfromtxt(lines, delimiter=",", names=True)
        except (OSError, ValueError):
            return None
    elif not os.path.exists(path):
        return None
    else:
        data = np.genfromtxt(path, delimiter=",", names=True)
    if data.size == 0:
        return None
    return np.atleast_1d(data)


def truth_at(tr, t):
    """Rows of truth TR at the flight log's times T (truth is kept at 200 Hz
    whatever the flight log's rate), or None if some time has no truth row."""
    if tr is None:
        return None
    if len(tr) == len(t):
        return tr
    tt = tr["t_s"]
    idx = np.clip(np.searchsorted(tt, t - 1e-9), 0, len(tt) - 1)
    if not np.all(np.abs(tt[idx] - t) <= 1e-9):
        return None
    return tr[idx]


def load_events(path):
    out = []
    if not os.path.exists(path):
        return out
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            try:
                out.append(json.loads(line))
            except json.JSONDecodeError:
                pass
    return out


def segments(t, flags):
    """[(t_start, t_end)] where flags is true."""
    out = []
    start = None
    for i, on in enumerate(flags):
        if on and start is None:
            start = t[i]
        if not on and start is not None:
            out.append((start, t[i]))
            start = None
    if start is not None:
        out.append((start, t[-1]))
    return out


def state_spans(t, state):
    spans = []
    i0 = 0
    for i in range(1, len(t) + 1):
        if i == len(t) or state[i] != state[i0]:
            spans.append((t[i0], t[i - 1], int(state[i0])))
            i0 = i
    return spans


def annotate_states(ax, spans):
    for t0, t1, s in spans:
        if t1 - t0 <= 0:
            continue
        ax.axvline(t0, color="0.6", lw=0.6, ls=":")
        ax.text(0.5 * (t0 + t1), 1.02, str(s), transform=ax.get_xaxis_transform(),
                ha="center", va="bottom", fontsize=9, fontweight="bold")


def shade_good(ax, t, good):
    for a, b in segments(t, good > 0.5):
        ax.axvspan(a, b, color="tab:green", alpha=0.2, lw=0)


def plot(out_dir, show=False):
    fl = load_csv(os.path.join(out_dir, "flight.csv"))
    if fl is None:
        print(f"no flight.csv (nor flight.csv.gz) in {out_dir}", file=sys.stderr)
        return 1
    t = fl["t_s"]
    tr = truth_at(load_csv(os.path.join(out_dir, "truth.csv")), t)
    events = load_events(os.path.join(out_dir, "events.jsonl"))
    spans = state_spans(t, fl["state"])
    good = fl["ndt_good_stable"]

    fig, axs = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    ax = axs[0]
    for k, a in enumerate(AXES):
        ax.plot(t, fl["p" + a], color=COLORS[k], lw=1.2, label=f"{a}")
        ax.plot(t, fl["pr_" + a], color=COLORS[k], lw=1.0, ls="--", label=f"{a} ref $p_r$")
    ax.set_ylabel("position [m]")
    ax.legend(ncol=6, fontsize=8, loc="lower right")
    annotate_states(ax, spans)
    ax.grid(alpha=0.3)

    ax = axs[1]
    for k, name in enumerate(["roll", "pitch", "yaw"]):
        ax.plot(t, np.degrees(fl[name]), color=COLORS[k], lw=1.0, label=name)
    ax.set_ylabel("attitude [deg]")
    ax.legend(ncol=3, fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)

    ax = axs[2]
    shade_good(ax, t, good)
    for k, a in enumerate(AXES):
        ax.plot(t, fl["f" + a], color=COLORS[k], lw=1.2, label=f"$\\hat f_{a}$ estimate")
        if tr is not None:
            ax.plot(t, tr["f" + a], color=COLORS[k], lw=0.8, ls=":", label=f"$f_{a}$ true")
    ax.set_ylabel("external force [N]")
    ax.set_xlabel("time [s]")
    # Scale to the estimate; truth spikes (impacts) are clipped, not hidden.
    est = np.concatenate([fl["f" + a] for a in AXES])
    est = est[np.isfinite(est)]
    if est.size:
        lo, hi = np.percentile(est, 0.2), np.percentile(est, 99.8)
        pad = max(0.5, 0.15 * (hi - lo))
        ax.set_ylim(lo - pad, hi + pad)
    ax.legend(ncol=3, fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    title = os.path.basename(os.path.normpath(out_dir))
    meas = [e for e in events if e.get("kind") == "measurement"]
    if meas:
        title += f"  thickness {meas[-1].get('thickness_mm', float('nan')):.3f} mm"
    fails = [e for e in events if e.get("kind") == "failure"]
    if fails:
        title += f"  failure: {fails[0].get('message', '')}"
    fig.suptitle(title + "   (state numbers: " +
                 ", ".join(f"{k} {v}" for k, v in STATE_NAMES.items() if k <= 6) + ")",
                 fontsize=9)
    fig.tight_layout()
    path = os.path.join(out_dir, "experiment.png")
    fig.savefig(path, dpi=120)
    print(path)

    # Zoom on the contact: from Move Forward to the end of Detach.
    contact = [s for s in spans if s[2] in (4, 5, 6)]
    if contact:
        t0, t1 = contact[0][0] - 1.0, contact[-1][1] + 1.0
        fig2, ax = plt.subplots(1, 1, figsize=(10, 4))
        m = (t >= t0) & (t <= t1)
        shade_good(ax, t[m], good[m])
        fn = fl["f_normal"]
        ax.plot(t[m], fn[m], color="k", lw=1.2, label="estimated force along the target normal")
        if tr is not None and events:
            tgt = [e for e in events if e.get("kind") == "target"]
            if tgt:
                n = np.array(tgt[0]["normal"], dtype=float)
                ftn = tr["fx"] * n[0] + tr["fy"] * n[1] + tr["fz"] * n[2]
                ax.plot(t[m], ftn[m], color="tab:orange", lw=0.8, ls=":",
                        label="true contact force along the normal")
        annotate_states(ax, [s for s in spans if s[1] >= t0 and s[0] <= t1])
        ax.set_xlim(t0, t1)
        fin = fn[m][np.isfinite(fn[m])]
        if fin.size:
            ax.set_ylim(min(-1.0, fin.min() - 0.5), max(3.0, fin.max() + 0.5))
        ax.set_xlabel("time [s]")
        ax.set_ylabel("force [N]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper left")
        fig2.tight_layout()
        path2 = os.path.join(out_dir, "force_zoom.png")
        fig2.savefig(path2, dpi=120)
        print(path2)
    if show:
        plt.show()
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dir")
    ap.add_argument("--show", action="store_true")
    args = ap.parse_args()
    return plot(args.out_dir, args.show)


if __name__ == "__main__":
    sys.exit(main())
