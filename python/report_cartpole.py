#!/usr/bin/python3
"""Figures and a report of the cart-pole benchmark (thesis section 6.1).

    /usr/bin/python3 python/report_cartpole.py DIR

reads what `dyadic report cartpole --out DIR` wrote (DIR/report.json and, per case,
DIR/<case dir>/timeseries.csv) and writes

    DIR/figures/case_<name>.png           tip path, horizontal motion, force of one case (Figs. 6.6-6.8, 6.12)
    DIR/figures/group_<group>_path.png    tip paths of a group of cases overlaid (Figs. 6.9, 6.13, 6.16, 6.19)
    DIR/figures/group_<group>_horizontal.png   X.pole.x over t (Figs. 6.10, 6.14, 6.17, 6.20)
    DIR/figures/group_<group>_vertical.png     X.pole.y over t (Figs. 6.11, 6.15, 6.18, 6.21)
    DIR/figures/sweeps.png                success / time to upright vs parameter error and sampling period
    DIR/figures/weights.png               our weights of the demanded accelerations (Fig. 6.5 is missing)
    DIR/figures/baseline.png              time to upright per controller from starts A and B
    DIR/figures/fusion.png                case 8's fusion experiment: rate and angle error per variant, seeds kept
    DIR/report.md, DIR/report.html        summary tables and the figures with captions

Needs numpy and matplotlib (Debian: python3-numpy, python3-matplotlib). Exit status 0 on success,
1 with one line on stderr if DIR/report.json is missing or malformed. A case whose time series is
missing or unreadable is reported (stderr and report) and left without figures, so that one broken
case does not hide the others.
"""
import csv
import math
import os
import shutil
import re
import sys

import report_common
from report_common import case_title, fmt, md_cell, number, write_report, yes_no

PROG = "report_cartpole.py"


def fail(message):
    report_common.fail(PROG, message)


def warn(message):
    report_common.warn(PROG, message)


try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:
    fail(f"needs numpy and matplotlib (Debian: python3-numpy python3-matplotlib): {e}")

DPI = 150
TRACK = 5.0        # m, half length of the track
U_MAX = 20.0       # N, actuator limit
SNAPSHOT_DT = 0.25  # s between drawn pole positions
COLUMNS = ["t", "q.x", "q.phi", "X.cart.x", "X.cart.y", "X.pole.x", "X.pole.y", "u.u1", "u_applied.u1"]

# Thesis figure numbers: the per-case figures by case number (1-based report order), the group
# figures in the order path, horizontal, vertical.
CASE_FIGURES = {1: "6.6", 2: "6.7", 3: "6.8", 4: "6.12"}
GROUP_FIGURES = {
    "tuning": ("6.9", "6.10", "6.11"),
    "parameters": ("6.13", "6.14", "6.15"),
    "noise": ("6.16", "6.17", "6.18"),
    "sampling": ("6.19", "6.20", "6.21"),
}
GROUP_TITLES = {
    "tuning": "tuning (cases 1-3)",
    "start": "start positions",
    "parameters": "parameter errors (cases 4-6)",
    "noise": "measurement noise (cases 4, 7, 8)",
    "sampling": "sampling period (cases 4, 9, 10)",
    "baseline": "hierarchical vs Astrom-Furuta, starts A and B",
    "mujoco": "MuJoCo plant",
}
CONTROLLER_TITLES = {"hierarchical": "hierarchical", "af_fragile": "Astrom-Furuta (fragile)",
                     "af_robust": "Astrom-Furuta (robust)"}


# ----------------------------------------------------------------------------------------------
# Input


def check_report(report):
    """After report_common.check_cases: the first violation of this report's own keys, or None."""
    for i, case in enumerate(report["cases"]):
        groups = case.get("groups")
        if groups is not None and not (isinstance(groups, list) and all(isinstance(g, str) for g in groups)):
            return f'cases[{i}] "groups" is not a list of strings'
    for key in ("sweeps", "thresholds", "thesis_thresholds", "weights_design", "cycle_benchmark", "robustness"):
        if report.get(key) is not None and not isinstance(report[key], dict):
            return f'"{key}" is not an object'
    weights = report.get("weights_design")
    if weights:
        x, series = weights.get("x"), weights.get("series")
        if not isinstance(x, list) or not isinstance(series, dict):
            return '"weights_design" needs a list "x" and an object "series"'
        for label, ys in series.items():
            if not isinstance(ys, list) or len(ys) != len(x):
                return f'weights_design series "{label}" does not have the length of "x"'
    return None


def read_timeseries(path):
    """The COLUMNS of a timeseries.csv as numpy arrays; raises ValueError with the reason."""
    try:
        with open(path, newline="") as f:
            reader = csv.reader(f)
            header = [h.strip() for h in next(reader, [])]
            rows = [row for row in reader if row]
    except OSError as e:
        raise ValueError(f"cannot read {path}: {e}")
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        raise ValueError(f"{path} lacks the columns {', '.join(missing)}")
    if not rows:
        raise ValueError(f"{path} has no samples")
    index = {name: header.index(name) for name in COLUMNS}
    return {name: np.array([number(row[i]) if i < len(row) else math.nan for row in rows])
            for name, i in index.items()}


def case_groups(case):
    """The figure groups of a case: "groups" when given (a case can be the reference of several)."""
    if case.get("groups") is not None:
        return list(case["groups"])
    return [case["figure_group"]] if case.get("figure_group") else []


def groups_in_order(cases):
    """group -> its cases, groups in order of first appearance."""
    groups = {}
    for case in cases:
        for g in case_groups(case):
            groups.setdefault(g, []).append(case)
    return groups


# ----------------------------------------------------------------------------------------------
# Figures


def save(fig, figures, name):
    fig.savefig(os.path.join(figures, name), dpi=DPI)
    plt.close(fig)
    return name


def pole_length(ts):
    """Distance cart -> tip, the median so that a few odd samples do not matter."""
    d = np.hypot(ts["X.pole.x"] - ts["X.cart.x"], ts["X.pole.y"] - ts["X.cart.y"])
    d = d[np.isfinite(d)]
    return float(np.median(d)) if d.size else math.nan


def draw_track(ax, ts):
    y = np.nanmean(ts["X.cart.y"])
    y = 0.0 if not np.isfinite(y) else y
    ax.plot([-TRACK, TRACK], [y, y], color="0.55", linewidth=2.5, solid_capstyle="butt", zorder=1)
    for x in (-TRACK, TRACK):
        ax.plot([x, x], [y - 0.15, y + 0.15], color="0.3", linewidth=2, zorder=1)


def draw_path(ax, ts, label=None, color=None, snapshots=False):
    """Tip path; with snapshots, the pole every SNAPSHOT_DT, fading towards the start."""
    line, = ax.plot(ts["X.pole.x"], ts["X.pole.y"], linewidth=1.1, label=label, color=color, zorder=3)
    ax.plot(ts["X.pole.x"][0], ts["X.pole.y"][0], "o", color=line.get_color(), markersize=4, zorder=3)
    if snapshots:
        t = ts["t"]
        marks = np.arange(t[0], t[-1] + 1e-9, SNAPSHOT_DT)
        idx = np.unique(np.clip(np.searchsorted(t, marks), 0, len(t) - 1))
        for k, i in enumerate(idx):
            alpha = 0.12 + 0.68 * (k + 1) / len(idx)
            ax.plot([ts["X.cart.x"][i], ts["X.pole.x"][i]], [ts["X.cart.y"][i], ts["X.pole.y"][i]],
                    color="0.2", alpha=alpha, linewidth=0.9, zorder=2)
            ax.plot(ts["X.cart.x"][i], ts["X.cart.y"][i], "s", color="0.2", alpha=alpha,
                    markersize=3, zorder=2)
    return line


def path_axes(ax, paths):
    """Equal aspect around the motion; the whole ±TRACK only when the motion nearly reaches it."""
    xs = np.concatenate([np.concatenate([ts["X.pole.x"], ts["X.cart.x"]]) for ts in paths])
    xs = xs[np.isfinite(xs)]
    if xs.size:
        lo, hi = xs.min() - 0.5, xs.max() + 0.5
        if lo < -TRACK + 1.5 or hi > TRACK - 1.5:
            lo, hi = min(lo, -TRACK - 0.3), max(hi, TRACK + 0.3)
        else:
            ax.text(0.01, 0.02, f"track ends at ±{TRACK:g} m, outside the view", transform=ax.transAxes,
                    fontsize="small", color="0.35")
        ax.set_xlim(lo, hi)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("X.pole.x [m]")
    ax.set_ylabel("X.pole.y [m]")
    ax.grid(True, alpha=0.3)


def mark_upright(ax, case):
    t_up = case.get("time_to_upright")
    if isinstance(t_up, (int, float)):
        ax.axvline(t_up, color="tab:green", linestyle=":", linewidth=1, label=f"within band at {t_up:.2f} s")


def case_figure(case, ts, figures, band_deg):
    fig, (a, b, c) = plt.subplots(3, 1, figsize=(9, 11), gridspec_kw={"height_ratios": [1.6, 1, 1]})
    fig.suptitle(case_title(case))

    draw_track(a, ts)
    draw_path(a, ts, label="tip path", snapshots=True)
    path_axes(a, [ts])
    a.set_title(f"(a) tip path from the dot, track (grey) ±{TRACK:g} m, pole every {SNAPSHOT_DT:g} s (fainter: earlier)",
                fontsize="medium")

    b.plot(ts["t"], ts["X.pole.x"], label="tip X.pole.x", linewidth=1.1)
    b.plot(ts["t"], ts["q.x"], label="cart q.x", linewidth=1.1)
    mark_upright(b, case)
    b.set_ylabel("[m]")
    b.set_title("(b) horizontal motion", fontsize="medium")

    c.plot(ts["t"], ts["u.u1"], label="demanded u", linewidth=0.9, color="tab:orange")
    c.plot(ts["t"], ts["u_applied.u1"], label="applied u", linewidth=1.1, color="tab:blue")
    for s in (-1, 1):
        c.axhline(s * U_MAX, color="0.4", linestyle="--", linewidth=0.9)
    mark_upright(c, case)
    c.set_ylabel("force [N]")
    c.set_xlabel("t [s]")
    c.set_title(f"(c) force, limit ±{U_MAX:g} N dashed", fontsize="medium")
    for ax in (b, c):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small", loc="best")
    fig.tight_layout()
    return save(fig, figures, f"case_{case['name']}.png")


def group_figures(group, members, series, figures, band_deg):
    """Tip paths, X.pole.x and X.pole.y over t of the cases of a group, overlaid."""
    title = f"Group {GROUP_TITLES.get(group, group)}"
    names = {}

    fig, ax = plt.subplots(figsize=(9, 5))
    draw_track(ax, series[members[0]["name"]])
    for case in members:
        draw_path(ax, series[case["name"]], label=case_title(case))
    path_axes(ax, [series[c["name"]] for c in members])
    ax.legend(fontsize="small", loc="best")
    ax.set_title(f"{title}: tip paths")
    fig.tight_layout()
    names["path"] = save(fig, figures, f"group_{group}_path.png")

    for key, column in (("horizontal", "X.pole.x"), ("vertical", "X.pole.y")):
        fig, ax = plt.subplots(figsize=(9, 4.5))
        for case in members:
            ts = series[case["name"]]
            ax.plot(ts["t"], ts[column], label=case_title(case), linewidth=1.1)
        if key == "vertical":
            # tip height at the edge of the upright band, from the first case's geometry
            ts = series[members[0]["name"]]
            level = np.nanmean(ts["X.cart.y"]) + pole_length(ts) * math.cos(math.radians(band_deg))
            if np.isfinite(level):
                ax.axhline(level, color="0.4", linestyle="--", linewidth=0.9,
                           label=f"edge of the ±{band_deg:g}° band")
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"{column} [m]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small", loc="best")
        ax.set_title(f"{title}: {key} tip motion")
        fig.tight_layout()
        names[key] = save(fig, figures, f"group_{group}_{key}.png")
    return names


def threshold_value(text):
    """The number in a thesis threshold like "< 0.5", or None."""
    m = re.search(r"[-+]?\d*\.?\d+(?:[eE][-+]?\d+)?", str(text or ""))
    return float(m.group()) if m else None


def sweeps_figure(report, figures):
    sweeps = report.get("sweeps") or {}
    thresholds = report.get("thresholds") or {}
    thesis = report.get("thesis_thresholds") or {}
    panels = [("parameter_error", "error", "relative parameter error", "max_parameter_error"),
              ("sampling", "period", "sampling period [s]", "max_period")]
    if not any(sweeps.get(p[0]) for p in panels):
        return None
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (key, xkey, xlabel, tkey) in zip(axes, panels):
        points = [p for p in sweeps.get(key) or [] if isinstance(p, dict)]
        controllers = list(dict.fromkeys(p.get("controller", "?") for p in points))
        for k, controller in enumerate(controllers):
            color = colors[k % len(colors)]
            mine = sorted((p for p in points if p.get("controller", "?") == controller),
                          key=lambda p: number(p.get(xkey)))
            x = np.array([number(p.get(xkey)) for p in mine])
            ok = np.array([bool(p.get("success")) for p in mine])
            t = np.array([number(p.get("time_to_upright")) if p.get("success") else math.nan for p in mine])
            ax.plot(x, t, "o-", color=color, label=CONTROLLER_TITLES.get(controller, controller), linewidth=1.1)
            # failures along the top edge: they have no time to upright
            if (~ok).any():
                ax.plot(x[~ok], np.full((~ok).sum(), 0.96), "x", color=color, markersize=8,
                        transform=ax.get_xaxis_transform(), clip_on=False)
            limit = (thresholds.get(controller) or {}).get(tkey)
            if isinstance(limit, (int, float)):
                ax.axvline(limit, color=color, linestyle="--", linewidth=0.9, alpha=0.8)
        thesis_limit = threshold_value(thesis.get(tkey))
        if thesis_limit is not None:
            ax.axvline(thesis_limit, color="0.3", linestyle=":", linewidth=1.3,
                       label=f"thesis: {thesis.get(tkey)}")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("time to upright [s]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small", loc="best")
        ax.set_title(f"vs {xlabel.split(' [')[0]} (x at top: failed; dashed: our threshold)", fontsize="medium")
    fig.suptitle("Robustness sweeps")
    fig.tight_layout()
    return save(fig, figures, "sweeps.png")


def weights_figure(report, figures):
    weights = report.get("weights_design")
    if not weights or not weights.get("series"):
        return None
    x = np.array([number(v) for v in weights["x"]])
    fig, ax = plt.subplots(figsize=(8, 4.8))
    for label, ys in weights["series"].items():
        y = np.array([number(v) for v in ys])
        y[~(y > 0)] = np.nan  # a log axis cannot show zero weights
        ax.plot(x, y, label=label, linewidth=1.3)
    ax.set_yscale("log")
    ax.set_xlabel("h/l (tip height over pole length; -1 hanging, 1 upright)")
    ax.set_ylabel("weight")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small", loc="best")
    ax.set_title("Weights of the demanded accelerations (ours; thesis Fig. 6.5 is missing)")
    fig.tight_layout()
    return save(fig, figures, "weights.png")


def baseline_figure(report, cases, figures):
    base = [c for c in cases if "baseline" in case_groups(c)]
    if not base:
        return None
    controllers = list(dict.fromkeys(c.get("controller", "?") for c in base))
    starts = sorted(set(c.get("start", "?") for c in base))
    min_time = report.get("min_time")
    width = 0.8 / max(1, len(starts))
    fig, ax = plt.subplots(figsize=(9, 4.8))
    top = max([c["time_to_upright"] for c in base if isinstance(c.get("time_to_upright"), (int, float))] + [1.0])
    for j, start in enumerate(starts):
        for i, controller in enumerate(controllers):
            case = next((c for c in base if c.get("controller", "?") == controller and c.get("start", "?") == start), None)
            if case is None:
                continue
            x = i + (j - (len(starts) - 1) / 2) * width
            t_up = case.get("time_to_upright")
            if case.get("success") and isinstance(t_up, (int, float)):
                ax.bar(x, t_up, width * 0.9, color=f"C{j}", label=f"start {start}" if i == 0 else None)
                text = f"{t_up:.2f} s"
                ratio = case.get("ratio_to_min_time")
                if isinstance(ratio, (int, float)):
                    text += f"\n×{ratio:.2f}"
                ax.text(x, t_up, text, ha="center", va="bottom", fontsize="small")
            else:
                ax.bar(x, 0, width * 0.9, color=f"C{j}", label=f"start {start}" if i == 0 else None)
                ax.text(x, 0.02 * top, "not up", ha="center", va="bottom", fontsize="small", color="tab:red")
    if isinstance(min_time, (int, float)) and min_time > 0:
        ax.axhline(min_time, color="0.3", linestyle="--", linewidth=1,
                   label=f"minimum time {min_time:.2f} s (bang-bang, ±{U_MAX:g} N)")
        # right axis: the same bars read as multiples of the minimum time
        right = ax.secondary_yaxis("right", functions=(lambda t: t / min_time, lambda r: r * min_time))
        right.set_ylabel("× minimum time")
    ax.set_ylim(0, top * 1.3)
    ax.set_xticks(range(len(controllers)))
    ax.set_xticklabels([CONTROLLER_TITLES.get(c, c) for c in controllers])
    ax.set_ylabel(f"time to ±{report.get('upright_band_deg', 10):g}° [s]")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize="small", loc="upper left")
    ax.set_title("Swing-up time per controller")
    fig.tight_layout()
    return save(fig, figures, "baseline.png")


# ----------------------------------------------------------------------------------------------
# Report: a list of blocks rendered once as Markdown and once as HTML, so the two cannot drift.
#   ("h", level, text) ("p", text) ("list", [text]) ("table", header, rows) ("fig", file, caption)


def comparison_text(case):
    """The thesis' numbers beside ours: "tries: 3 / 6 (exact); ...", or "—" where none are stated."""
    return "; ".join(f"{c['quantity']}: {fmt(c['thesis'], 0)} / {fmt(c['ours'], 0)} ({c['tolerance']})"
                     for c in case.get("comparison") or []) or "—"


def summary_blocks(report, cases):
    band = report.get("upright_band_deg", 10)
    header = ["case", "thesis says", "ours", "success", f"time to ±{band:g}° [s]", "× min time", "swings",
              "falls", "peak |u| demanded / applied [N]", "track usage [m]", "thesis' numbers: thesis / ours (tolerance)",
              "agrees"]
    rows = []
    for case in cases:
        rows.append([f"{case['name']}: {case_title(case)}", case.get("thesis") or "—", case.get("ours") or "—",
                     yes_no(case.get("success")), fmt(case.get("time_to_upright")),
                     fmt(case.get("ratio_to_min_time")), fmt(case.get("swings")), fmt(case.get("falls")),
                     f"{fmt(case.get('max_abs_u_demanded'), 1)} / {fmt(case.get('max_abs_u_applied'), 1)}",
                     fmt(case.get("track_usage")), comparison_text(case), yes_no(case.get("agrees"))])
    blocks = [("h", 2, "Cases"), ("table", header, rows),
              ("p", "agrees: the case succeeds as the thesis' does, and every number the thesis states for it "
                    "is within its tolerance (tries exactly, the peak demanded force within 50 %).")]
    min_time = report.get("min_time")
    if isinstance(min_time, (int, float)):
        blocks.append(("p", f"× min time: time to the ±{band:g}° band over the bang-bang minimum-time "
                            f"swing-up under ±{U_MAX:g} N, {min_time:.2f} s. Swings: passes of the "
                            f"horizontal going up before staying up; falls: exits from the band after entering it."))
    method = report.get("min_time_method")
    if isinstance(method, dict) and method.get("description"):
        band_time = (method.get("band") or {}).get("time")
        blocks.append(("p", "Minimum time: " + method["description"] +
                       (f"; into the ±{band:g}° band (first entry) {band_time:.3f} s." if isinstance(band_time, (int, float)) else ".")))
    differ = [c for c in cases if c.get("agrees") is False]
    blocks.append(("h", 2, "Where we differ"))
    if differ:
        blocks.append(("list", [f"{c['name']} ({case_title(c)}): thesis: {c.get('thesis') or '—'}; ours: "
                                f"{c.get('ours') or '—'}. {c.get('note') or '(no note)'}" for c in differ]))
    else:
        blocks.append(("p", "No case disagrees with the thesis."))
    return blocks


def threshold_blocks(report):
    thresholds = report.get("thresholds") or {}
    thesis = report.get("thesis_thresholds") or {}
    if not thresholds and not thesis:
        return []
    rows = [[CONTROLLER_TITLES.get(c, c), fmt((v or {}).get("max_parameter_error")), fmt((v or {}).get("max_period"), 3)]
            for c, v in thresholds.items()]
    if thesis:
        rows.append(["thesis (hierarchical)", str(thesis.get("max_parameter_error", "—")),
                     str(thesis.get("max_period", "—"))])
    return [("h", 2, "Robustness thresholds"),
            ("p", "Largest parameter error and sampling period at which the swing-up still succeeds in the sweeps."),
            ("table", ["controller", "max parameter error", "max sampling period [s]"], rows)]


def robustness_rows(report):
    """The out-of-sample robustness table (report.json "robustness", not with --quick): per controller the
    rows A and B (model-error and period thresholds with their brackets, nominal time, the 20 noise
    seeds) and the 100 random starts. [] without it."""
    rob = report.get("robustness")
    if not isinstance(rob, dict) or not isinstance(rob.get("controllers"), dict):
        return []
    rows = []
    for c, r in rob["controllers"].items():
        name = CONTROLLER_TITLES.get(c, c)
        for s, v in (r.get("starts") or {}).items():
            errs = v.get("errors") or []
            worst = min(errs, key=lambda e: number(e.get("threshold")), default={})
            wd = next((e for e in errs if e.get("signs") == "m1-m2+l+"), {})
            per = v.get("period") or {}
            noise = v.get("noise") or {}
            band = noise.get("in_band_last_5s") or {}
            nominal = v.get("nominal") or {}
            rows.append([name, s, bracket(wd), f"{bracket(worst)} ({worst.get('signs', '—')})", bracket(per, 3),
                         fmt(nominal.get("time_to_upright")) if nominal.get("success") else "fails",
                         f"{round(100 * number(noise.get('success_rate')))} %",
                         f"{pct(band.get('median'))} ({pct(band.get('min'))}-{pct(band.get('max'))})", "", ""])
        rnd = r.get("random") or {}
        t = rnd.get("time_to_upright") or {}
        rows.append([name, f"{rnd.get('n', '?')} random", "", "", "", "", "", "",
                     f"{round(100 * number(rnd.get('success_rate')))} %",
                     f"{fmt(t.get('median'))} [{fmt(t.get('q1'))}, {fmt(t.get('q3'))}] ({fmt(t.get('min'))}-{fmt(t.get('max'))})"])
    return rows


ROBUSTNESS_HEADER = ["controller", "start", "model error, worst direction m1-m2+l+ [bracket]",
                     "model error, min over the 8 signs [bracket] (signs)", "sampling period [s] [bracket]",
                     "time to upright [s]", "noise: success (20 seeds)", "noise: % in ±10° last 5 s, median (min-max)",
                     "random starts: success", "random: time to upright [s], median [IQR] (min-max)"]


def bracket(t, digits=2):
    """A threshold with its bracket: "0.75 [0.75, 0.76)"; "≥ 0.95" when every grid point succeeded."""
    v, f = t.get("threshold"), t.get("failed_at")
    if not isinstance(v, (int, float)):
        return "—"
    d = digits + 2
    return f"{v:.{d}g}".rstrip("0").rstrip(".") + (f" [{v:.{d}g}, {f:.{d}g})" if isinstance(f, (int, float)) else " (all)")


def pct(v):
    return f"{100 * v:.0f}" if isinstance(v, (int, float)) else "—"


def sign_rows(report):
    rob = report.get("robustness") or {}
    rows = []
    for c, r in (rob.get("controllers") or {}).items():
        for s, v in (r.get("starts") or {}).items():
            rows.append([CONTROLLER_TITLES.get(c, c), s] + [bracket(e) for e in v.get("errors") or []])
    return rows


def sign_header(report):
    for r in ((report.get("robustness") or {}).get("controllers") or {}).values():
        for v in (r.get("starts") or {}).values():
            return ["controller", "start"] + [e.get("signs", "?") for e in v.get("errors") or []]
    return ["controller", "start"]


def noise_why(v):
    """Why seeds leave the band, from case 8's fusion experiment: excursions and falls at an end stop."""
    if not v:
        return ""
    f = v.get("failures") or {}
    return (f"case 8 from B, {v.get('name')}: {f.get('excursions', '?')} seeds with a brief excursion (to "
            f"{fmt(f.get('largest_excursion_deg'), 0)}°), {f.get('falls', '?')} with a fall ({f.get('falls_at_end_stop', '?')} "
            "at an end stop); the angle estimate's error rms "
            f"{fmt(number((v.get('median') or {}).get('angle_error')) * 180 / math.pi, 1)}°")


def item4_rows(report):
    """Issue 11 item 4's targets for ours, from the robustness table: measured value and met / not."""
    rob = (report.get("robustness") or {}).get("controllers") or {}
    ours, robust = rob.get("hierarchical"), rob.get("af_robust")
    if not ours:
        return []
    starts = ours.get("starts") or {}
    t_min = report.get("min_time")
    rows = []

    def row(target, values, met, why=""):
        rows.append([target, values, "yes" if met else "**no**", why if not met else ""])

    fus = {v.get("name"): v for v in (report.get("fusion") or {}).get("variants") or []}

    wd = [next((e["threshold"] for e in v.get("errors", []) if e.get("signs") == "m1-m2+l+"), 0) for v in starts.values()]
    mins = [v.get("min_error", 0) for v in starts.values()]
    row("model error ≥ 0.9 (worst direction m1-m2+l+, A and B)", " / ".join(f"{x:.4g}" for x in wd), min(wd) >= 0.9,
        "no weight set of the search tolerates much more in this direction, fast or slow (measured by "
        "python/cartpole_search.py: the trade-off figure below and docs/cartpole.md)")
    weakest = sorted({v.get("min_error_signs", "?") for v in starts.values()})
    row("model error ≥ 0.9 (every sign combination, A and B)", " / ".join(f"{x:.4g}" for x in mins), min(mins) >= 0.9,
        f"weakest {', '.join(weakest)}: a pole believed lighter (m2 (1 - e)) is swung up short of energy and caught at "
        "the force limit while the cart runs to the end stop; no weight set of the search passes it (measured by "
        "python/cartpole_search.py: the trade-off figure below and docs/cartpole.md)")
    per = [(v.get("period") or {}).get("threshold", 0) for v in starts.values()]
    row("sampling period ≥ 0.14 s (A and B)", " / ".join(f"{x:.4g}" for x in per), min(per) >= 0.14 - 1e-9)
    times = [(v.get("nominal") or {}).get("time_to_upright") for v in starts.values()]
    ok_t = all(isinstance(t, (int, float)) for t in times)
    lim = 1.35 if not isinstance(t_min, (int, float)) else min(1.35, 1.2 * t_min)
    row(f"swing-up from A and B ≤ {lim:.3f} s (1.35 s, 1.2 × the minimum time)",
        " / ".join(fmt(t) for t in times), ok_t and max(times) <= lim,
        "the weight search's faster sets tolerate less model error over all signs (measured by python/cartpole_search.py: "
        "the trade-off figure below and docs/cartpole.md)")
    band = [(v.get("noise") or {}).get("in_band_last_5s") or {} for v in starts.values()]
    row("case-7 noise: ≥ 99 % of the last 5 s in ±10° (every seed, A and B)",
        " / ".join(f"median {pct(b.get('median'))} %, min {pct(b.get('min'))} %" for b in band),
        all(isinstance(b.get("min"), (int, float)) and b["min"] >= 0.99 for b in band),
        noise_why(fus.get("p = 1")))
    if robust:
        rs = robust.get("starts") or {}
        ahead, behind = [], []

        def compare(name, ok):
            ahead.append(ok)
            if not ok:
                behind.append(name)
        for s in starts:
            o, r = starts[s], rs.get(s) or {}
            compare(f"min error {s}", o.get("min_error", 0) >= r.get("min_error", 0))
            compare(f"period {s}", (o.get("period") or {}).get("threshold", 0) >= (r.get("period") or {}).get("threshold", 0))
            compare(f"noise success {s}",
                    number((o.get("noise") or {}).get("success_rate")) >= number((r.get("noise") or {}).get("success_rate")))
        compare("random starts",
                number((ours.get("random") or {}).get("success_rate")) >= number((robust.get("random") or {}).get("success_rate")))
        row("ahead of (or level with) the robust baseline on every row (min error, period, noise success, random starts)",
            f"{sum(ahead)} of {len(ahead)} comparisons", all(ahead), "behind on: " + ", ".join(behind))
    return rows + fusion_item4_rows(report)


def robustness_blocks(report):
    rows = robustness_rows(report)
    if not rows:
        return []
    rob = report["robustness"]
    return [("h", 2, "Out-of-sample robustness"),
            ("p", (rob.get("description") or "") + ". The weight search (python/cartpole_search.py) tunes on a "
                  "disjoint set (docs/cartpole.md)."),
            ("table", ROBUSTNESS_HEADER, rows),
            ("p", "Model-error thresholds per sign combination of (m1, m2, l), [last success, first failure):"),
            ("table", sign_header(report), sign_rows(report)),
            ("h", 2, "Issue 11 item 4: the targets for ours"),
            ("table", ["target", "ours (A / B)", "met", "why not (measured)"], item4_rows(report))]


# ---- case 8's fusion experiment and the noise band (report.json "fusion", issue 11 item 4) ----

def fusion_rows(report):
    """Per fusion variant (report.json "fusion" "variants"): seeds keeping >= 99 % of the last 5 s in the
    band, the worst seed, the seeds that hit an end stop, and the medians over the seeds of the pole's rate
    and angle error and of the rate error's parts per cycle. [] without it."""
    rows = []
    for v in ((report.get("fusion") or {}).get("variants") or []):
        m = v.get("median") or {}
        deg = number(m.get("angle_error")) * 180 / math.pi
        f = v.get("failures") or {}
        rows.append([v.get("name", "?"), f"{v.get('kept_99', '?')} of {v.get('seeds', '?')}",
                     f"{f.get('excursions', '?')} (to {fmt(f.get('largest_excursion_deg'), 0)}°) / {f.get('falls', '?')} "
                     f"({f.get('falls_at_end_stop', '?')})",
                     f"{pct(v.get('in_band_worst'))} %", fmt(v.get("rms_deg_worst"), 1), str(v.get("seeds_hit_stop", "?")),
                     fmt(m.get("rate_error"), 3), fmt(deg, 1), fmt(m.get("noise_term"), 3),
                     fmt(m.get("prediction_term"), 3), fmt(m.get("inconsistency"), 3), fmt(m.get("state_error"), 3)])
    return rows


FUSION_HEADER = ["fusion", "seeds ≥ 99 % in ±10° (last 5 s)",
                 "the others: excursions ≤ 30° (largest) / falls (at an end stop)", "worst seed in band", "worst rms [°]", "seeds hitting an end stop",
                 "rate error [rad/s]", "angle error [°]", "per cycle: noise p n [rad/s]", "prediction dt (â − a)",
                 "of it: inconsistency", "of it: state error"]


def noise_band_rows(report):
    """The case-7 noise band per controller, starts A and B, seeds 1-20: how many seeds keep >= 99 % of
    the last 5 s within +-10 deg, and of the others how many hit an end stop and their worst fraction."""
    def row(name, start, runs):
        bad = [r for r in runs if number(r.get("in_band_last_5s")) < 0.99]
        kept = len(runs) - len(bad)
        worst = min((number(r.get("in_band_last_5s")) for r in bad), default=None)
        return [name, start, f"{kept} of {len(runs)}", f"{sum(bool(r.get('hit_stop')) for r in bad)} of {len(bad)}",
                f"{pct(worst)} %" if worst is not None else "—"]
    rows = []
    for c, r in (((report.get("robustness") or {}).get("controllers")) or {}).items():
        for s, v in (r.get("starts") or {}).items():
            rows.append(row(CONTROLLER_TITLES.get(c, c) + (" (p = 1)" if c == "hierarchical" else ""), s,
                            (v.get("noise") or {}).get("runs") or []))
    for s, v in (((report.get("fusion") or {}).get("steady_state_noise_band")) or {}).items():
        rows.append(row("hierarchical, steady-state fusion (option)", s, v.get("runs") or []))
    return rows


NOISE_BAND_HEADER = ["controller", "start", "seeds ≥ 99 % in ±10° (last 5 s)", "of the others: hit an end stop",
                     "worst seed in band"]


def fusion_item4_rows(report):
    """Item 4's fusion and noise-band rows: a fusion better than p = 1 (more seeds kept over 20 seeds of
    case 8), the thesis' p = 0.4 and the steady-state option; the band with the option from A and B."""
    fus = report.get("fusion") or {}
    vs = {v.get("name"): v for v in fus.get("variants") or []}
    rows = []
    if "p = 1" not in vs:
        return rows
    k1 = vs["p = 1"].get("kept_99", 0)
    for name, label in (("p = 0.4", "the thesis' (6.6), p = 0.4"), ("steady state", "steady-state gain (option)")):
        if name in vs:
            k = vs[name].get("kept_99", 0)
            m, m1 = vs[name].get("median") or {}, vs["p = 1"].get("median") or {}
            why = (f"it halves the rate error ({fmt(m.get('rate_error'), 2)} against {fmt(m1.get('rate_error'), 2)} rad/s) and "
                   f"the prediction's part is small ({fmt(m.get('prediction_term'), 3)} rad/s per cycle), but a fixed p passes "
                   "the noise below about 8 Hz unchanged" if k <= k1 else "")
            rows.append([f"case 8: {label} better than p = 1 over 20 seeds (seeds ≥ 99 % in band)",
                         f"{k} against {k1} of 20 (worst seed {pct(vs[name].get('in_band_worst'))} % against "
                         f"{pct(vs['p = 1'].get('in_band_worst'))} %)", "yes" if k > k1 else "**no**", why])
    band = fus.get("steady_state_noise_band") or {}
    if band:
        kept = [v.get("kept_99", 0) for v in band.values()]
        rows.append(["case-7 noise: ≥ 99 % of the last 5 s in ±10° (every seed, A and B), with the steady-state fusion",
                     " / ".join(f"{k} of {v.get('seeds', '?')} seeds" for k, v in zip(kept, band.values())),
                     "yes" if all(k == v.get("seeds") for k, v in zip(kept, band.values())) else "**no**",
                     noise_why(vs.get("steady state"))])
        quiet = [(v.get("without_noise") or {}) for v in band.values()]
        rows.append(["the steady-state fusion without noise: swing-up from A / B",
                     " / ".join(fmt(q.get("time_to_upright")) if q.get("success") else "fails" for q in quiet),
                     "(cost of the option)", "it trusts the prediction, which the swing-up's clipping and stops make wrong"])
    return rows


def fusion_blocks(report):
    rows = fusion_rows(report)
    if not rows:
        return []
    tun = (report.get("fusion") or {}).get("tuning") or {}
    seeds = tun.get("seeds") or ["?", "?"]
    sig = ", ".join(fmt(x, 3) for x in tun.get("sigma_a") or [])
    return [("h", 2, "Case 8's fusion over 20 seeds (issue 11 item 4)"),
            ("p", "Case 8 (start B, the noise (6.17)) over noise seeds 1-20 with the fusion p of (6.6) varied, "
                  "errors rms over t ≥ 5 s of the estimate (the prior at t_k) against the plant; the steady-state "
                  f"gain's sigma_a ({sig}: x, phi) is tuned on seeds {seeds[0]}-{seeds[-1]}."),
            ("table", FUSION_HEADER, rows),
            ("p", "The case-7 noise band (≥ 99 % of the last 5 s within ±10°), seeds 1-20:"),
            ("table", NOISE_BAND_HEADER, noise_band_rows(report))]


def fusion_figure(report, figures):
    vs = (report.get("fusion") or {}).get("variants") or []
    if not vs:
        return None
    names = [v.get("name", "?") for v in vs]
    med = [v.get("median") or {} for v in vs]
    x = np.arange(len(vs))
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
    w = 0.38
    axes[0].bar(x - w / 2, [number(m.get("rate_error")) for m in med], w, label="rate error [rad/s]")
    axes[0].bar(x + w / 2, [number(m.get("angle_error")) for m in med], w, label="angle error [rad]")
    axes[0].set_title("estimate's error, rms over t ≥ 5 s (median of the seeds)")
    parts = [("noise_term", "noise p n"), ("inconsistency", "prediction: inconsistency"), ("state_error", "prediction: state error")]
    for k, (key, label) in enumerate(parts):
        vals = [number(m.get(key)) for m in med]
        axes[1].bar(x + (k - 1) * 0.27, vals, 0.27, label=label)
    axes[1].set_title("rate error's parts per cycle [rad/s]")
    axes[2].bar(x - w / 2, [number(v.get("kept_99")) for v in vs], w, label="seeds ≥ 99 % in ±10°")
    axes[2].bar(x + w / 2, [number(v.get("seeds_hit_stop")) for v in vs], w, label="seeds hitting an end stop")
    axes[2].set_title("of 20 seeds")
    for ax in axes:
        ax.set_xticks(x)
        ax.set_xticklabels(names, rotation=25, ha="right", fontsize=8)
        ax.legend(fontsize=8)
        ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    return save(fig, figures, "fusion.png")


def benchmark_blocks(report):
    bench = report.get("cycle_benchmark")
    if not bench:
        return []
    total = bench.get("total_us")
    rows = []
    for node, us in (bench.get("nodes") or {}).items():
        share = f"{100 * us / total:.0f} %" if isinstance(us, (int, float)) and isinstance(total, (int, float)) and total > 0 else "—"
        rows.append([node, fmt(us), share])
    rows.append(["total", fmt(total), "100 %" if isinstance(total, (int, float)) else "—"])
    return [("h", 2, "Cycle benchmark"), ("p", "Time of one control cycle per node [µs]."),
            ("table", ["node", "time [µs]", "share"], rows)]


def case_numbers(cases):
    """name -> the thesis' case number: an integer "number" field, else a name "case<N>", else the
    position in report order unless another case claims that number (baselines come after the 10)."""
    numbers = {}
    for case in cases:
        m = re.fullmatch(r"case(\d+)", case["name"])
        if isinstance(case.get("number"), int) and not isinstance(case["number"], bool):
            numbers[case["name"]] = case["number"]
        elif m:
            numbers[case["name"]] = int(m.group(1))
    claimed = set(numbers.values())
    for position, case in enumerate(cases, 1):
        if case["name"] not in numbers and position not in claimed:
            numbers[case["name"]] = position
    return numbers


TRADEOFF_FIGURE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "figures",
                               "cartpole_tradeoff.png")


def tradeoff_figure(figures):
    """The stored trade-off curve of the weight search (a 10-minute search: not rerun here), copied
    beside the report's own figures; None if the repository's copy is missing."""
    if not os.path.exists(TRADEOFF_FIGURE):
        return None
    shutil.copyfile(TRADEOFF_FIGURE, os.path.join(figures, "cartpole_tradeoff.png"))
    return "cartpole_tradeoff.png"


def figure_blocks(report, cases, made):
    """Captions name the thesis figure each of ours corresponds to."""
    blocks = [("h", 2, "Figures")]
    numbers = case_numbers(cases)
    for case in cases:
        name = case["name"]
        n = numbers.get(name)
        fig = CASE_FIGURES.get(n)
        counterpart = f"thesis Fig. {fig}" if fig else "no thesis figure"
        label = f"Case {n}, {case_title(case)}" if n is not None and n <= 10 else case_title(case)
        if name in made["cases"]:
            blocks.append(("fig", made["cases"][name],
                           f"{label}: tip path, horizontal motion, force ({counterpart})."))
        else:
            blocks.append(("p", f"{label}: no figure ({made['missing'][name]})."))
    for group, files in made["groups"].items():
        numbers = GROUP_FIGURES.get(group, (None, None, None))
        for (key, what), fig in zip((("path", "tip paths"), ("horizontal", "horizontal tip motion X.pole.x"),
                                     ("vertical", "vertical tip motion X.pole.y")), numbers):
            counterpart = f"thesis Fig. {fig}" if fig else "no thesis figure"
            blocks.append(("fig", files[key], f"Group {GROUP_TITLES.get(group, group)}: {what} ({counterpart})."))
    captions = {"sweeps": "Success and time to upright vs parameter error and sampling period, thresholds "
                          "marked (the thesis states only the thresholds).",
                "weights": "Weights of the demanded accelerations over h/l (ours; thesis Fig. 6.5 is missing).",
                "baseline": "Time to upright per controller from starts A and B, and its ratio to the minimum "
                            "time (no thesis figure).",
                "tradeoff": "Issue 11 item 4's trade-off: time to upright from the hanging starts against the "
                            "model error tolerated (thesis direction and worst sign), over weight sets of the search "
                            "(python/cartpole_search.py --samples 500 --seed 1, then python/cartpole_tradeoff.py, "
                            "about 10 min; stored in docs/figures, not rerun by the report).",
                "fusion": "Case 8's fusion experiment over 20 noise seeds: the estimate's error, the rate error's parts "
                          "per cycle, and the seeds kept in the band and hitting an end stop (no thesis figure)."}
    for key, caption in captions.items():
        if made.get(key):
            blocks.append(("fig", made[key], caption))
    return blocks


# ----------------------------------------------------------------------------------------------


DOC_BEGIN = "<!-- results table: generated by `python3 python/report_cartpole.py DIR --doc-table FILE`; do not edit -->"
DOC_END = "<!-- end of the generated results table -->"


def doc_table(cases):
    """The thesis' cases as a Markdown table for docs/cartpole.md: what the thesis says, what ours
    does, the thesis' numbers beside ours, the verdict and the note that explains a difference."""
    lines = ["| case | thesis | ours | thesis' numbers: thesis / ours (tolerance) | agrees | note |", "|---|---|---|---|---|---|"]
    for c in cases:
        if not c.get("thesis"):
            continue
        verdict = {True: "yes", False: "**no**"}.get(c.get("agrees"), "—")
        lines.append("| " + " | ".join(md_cell(x) for x in [f"{c['name']} ({c.get('plant', 'native')})", c["thesis"],
                                                                 c.get("ours") or "—", comparison_text(c)]) +
                     f" | {verdict} | {md_cell(c.get('note') or '')} |")
    return "\n".join(lines)


ROB_BEGIN = "<!-- robustness table: generated by `python3 python/report_cartpole.py DIR --doc-table FILE`; do not edit -->"
ROB_END = "<!-- end of the generated robustness table -->"


def md_table(header, rows):
    return "\n".join(["| " + " | ".join(header) + " |", "|" + "---|" * len(header)] +
                      ["| " + " | ".join(md_cell(x) for x in r) + " |" for r in rows])


def robustness_doc(report):
    return "\n\n".join([md_table(ROBUSTNESS_HEADER, robustness_rows(report)),
                         "Model-error thresholds per sign combination, [last success, first failure):",
                         md_table(sign_header(report), sign_rows(report)),
                         "Issue 11 item 4, ours:", md_table(["target", "ours (A / B)", "met", "why not (measured)"], item4_rows(report))])


FUS_BEGIN = "<!-- fusion table: generated by `python3 python/report_cartpole.py DIR --doc-table FILE`; do not edit -->"
FUS_END = "<!-- end of the generated fusion table -->"


def fusion_doc(report):
    tun = (report.get("fusion") or {}).get("tuning") or {}
    seeds = tun.get("seeds") or ["?", "?"]
    gains = []
    for v in (report.get("fusion") or {}).get("variants") or []:
        for g in v.get("steady_state_gain") or []:
            gains.append([g.get("dof", "?"), fmt(g.get("sigma_a"), 3), f"{number(g.get('qq')):.4f}", f"{number(g.get('qv')):.4f}",
                          f"{number(g.get('vq')):.4f}", f"{number(g.get('vv')):.4f}"])
    return "\n\n".join([md_table(FUSION_HEADER, fusion_rows(report)),
                         f"The steady-state gain (sigma_a tuned on seeds {seeds[0]}-{seeds[-1]}; K_qq and K_vv take the place of "
                         "p_q and p_qdot of (6.6)):",
                         md_table(["dof", "sigma_a", "K_qq", "K_qv", "K_vq", "K_vv"], gains),
                         "The case-7 noise band, seeds 1-20:",
                         md_table(NOISE_BAND_HEADER, noise_band_rows(report))])


def write_doc_table(path, cases, report=None):
    """Replaces the text between DOC_BEGIN and DOC_END in `path` by doc_table(cases)."""
    try:
        text = open(path, encoding="utf-8").read()
    except OSError as e:
        fail(f"--doc-table {path}: {e.strerror}")
    begin, end = text.find(DOC_BEGIN), text.find(DOC_END)
    if begin < 0 or end < begin:
        fail(f"--doc-table {path}: the markers of the generated table are missing (a line '{DOC_BEGIN}' and, "
             f"after it, a line '{DOC_END}')")
    text = text[:begin + len(DOC_BEGIN)] + "\n" + doc_table(cases) + "\n" + text[end:]
    if report is not None and robustness_rows(report):
        begin, end = text.find(ROB_BEGIN), text.find(ROB_END)
        if begin < 0 or end < begin:
            fail(f"--doc-table {path}: the markers of the robustness table are missing ('{ROB_BEGIN}' and '{ROB_END}')")
        text = text[:begin + len(ROB_BEGIN)] + "\n" + robustness_doc(report) + "\n" + text[end:]
    if report is not None and fusion_rows(report):
        begin, end = text.find(FUS_BEGIN), text.find(FUS_END)
        if begin < 0 or end < begin:
            fail(f"--doc-table {path}: the markers of the fusion table are missing ('{FUS_BEGIN}' and '{FUS_END}')")
        text = text[:begin + len(FUS_BEGIN)] + "\n" + fusion_doc(report) + "\n" + text[end:]
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    print(f"{PROG}: wrote the results table into {path}")


def main(argv):
    args = argv[1:]
    doc = None
    if "--doc-table" in args:
        i = args.index("--doc-table")
        if i + 1 >= len(args):
            fail("--doc-table needs a file")
        doc = args[i + 1]
        del args[i:i + 2]
    if len(args) != 1 or args[0] in ("-h", "--help"):
        fail("usage: report_cartpole.py DIR [--doc-table FILE] (DIR: the --out directory of `dyadic report cartpole`; "
             "FILE: a Markdown file whose generated results table is rewritten, e.g. docs/cartpole.md)")
    out = args[0]
    report = report_common.load_report(PROG, out, "cartpole", check_report)
    cases = report["cases"]
    band = number(report.get("upright_band_deg", 10))
    band = 10.0 if not np.isfinite(band) else band
    figures = os.path.join(out, "figures")
    os.makedirs(figures, exist_ok=True)

    series, missing = {}, {}
    for case in cases:
        try:
            series[case["name"]] = read_timeseries(os.path.join(out, case["dir"], "timeseries.csv"))
        except ValueError as e:
            warn(f"case {case['name']}: {e}")
            missing[case["name"]] = str(e)

    made = {"cases": {}, "groups": {}, "missing": missing}
    for case in cases:
        if case["name"] in series:
            made["cases"][case["name"]] = case_figure(case, series[case["name"]], figures, band)
    for group, members in groups_in_order(cases).items():
        members = [c for c in members if c["name"] in series]
        if len(members) > 1:
            made["groups"][group] = group_figures(group, members, series, figures, band)
    made["sweeps"] = sweeps_figure(report, figures)
    made["weights"] = weights_figure(report, figures)
    made["baseline"] = baseline_figure(report, cases, figures)
    made["fusion"] = fusion_figure(report, figures)
    made["tradeoff"] = tradeoff_figure(figures)

    title = report.get("title") or "Cart-pole benchmark"
    blocks = [("p", "Produced by:"), ("code", report.get("command") or f"dyadic report cartpole --out {out}")]
    blocks += summary_blocks(report, cases) + threshold_blocks(report) + robustness_blocks(report) + fusion_blocks(report)
    blocks += benchmark_blocks(report)
    blocks += figure_blocks(report, cases, made)
    write_report(out, title, blocks)
    print(f"{PROG}: wrote {os.path.join(out, 'report.md')}, report.html and "
          f"{len(os.listdir(figures))} figures in {figures}")
    if doc:
        write_doc_table(doc, cases, report)


if __name__ == "__main__":
    main(sys.argv)
