#!/usr/bin/python3
"""Figures and a report of the biped benchmark (thesis section 6.2.3).

    /usr/bin/python3 python/report_biped.py DIR

reads what `dyadic report biped --out DIR` wrote (DIR/report.json and, per case,
DIR/<case dir>/timeseries.csv) and writes

    DIR/figures/contacts_<name>.png   heel and ball of both feet on/off over t (contact switch columns)
    DIR/figures/velocity_<name>.png   torso horizontal velocity Xdot.torso.x and the demanded one (Figs. 6.30-6.32)
    DIR/figures/sticks_<name>.png     the robot every 0.02 s over a window (Fig. 6.29)
    DIR/figures/sweeps.png            with --full: each sweep's outcome over its parameter
    DIR/animations/<name>.html        the run as a self-contained page (inline SVG and JavaScript)
    DIR/report.md, DIR/report.html    the table (thesis vs ours), contact times, peak inputs, figures

The bodies are drawn from the X.<body>.x/y and R.<body>.a/b3 columns and report.json's "skeleton"
(each body's joint points in its own frame). Needs numpy and matplotlib (Debian: python3-numpy,
python3-matplotlib). Exit status 0 on success, 1 with one line on stderr if DIR/report.json is
missing or malformed. A case whose time series is missing or unreadable is reported (stderr and
report) and left without figures.
"""
import csv
import json
import math
import os
import sys

import report_common
from report_common import case_title, fmt, number, write_report, yes_no

PROG = "report_biped.py"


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

DPI = 130
STICK_DT = 0.02     # s between stick figures (Fig. 6.29)
STICK_WINDOW = 1.0  # s of stick figures
FRAME_DT = 0.04     # s between animation frames
TORSO = "torso"
# The contact rows of the phase diagram, top to bottom: hinge name -> label.
CONTACT_LABELS = {"heel_r": "right heel", "ball_r": "right ball", "heel_l": "left heel", "ball_l": "left ball"}


# ----------------------------------------------------------------------------------------------
# Input


def check_report(report):
    """After report_common.check_cases: the first violation of this report's own keys, or None."""
    for i, case in enumerate(report["cases"]):
        if case.get("walk") is not None and not isinstance(case["walk"], dict):
            return f'cases[{i}] "walk" is not an object'
    skeleton = report.get("skeleton")
    if skeleton is not None:
        if not isinstance(skeleton, dict) or not isinstance(skeleton.get("bodies"), list):
            return '"skeleton" needs a list "bodies"'
        for b in skeleton["bodies"]:
            if not isinstance(b, dict) or not isinstance(b.get("name"), str) or not isinstance(b.get("points"), list):
                return '"skeleton" bodies need a "name" and a list "points"'
    if report.get("sweeps") is not None and not isinstance(report["sweeps"], dict):
        return '"sweeps" is not an object'
    return None


def read_timeseries(path, bodies):
    """t, the bodies' X and R, Xdot.torso.x and every contact.* column as numpy arrays; raises
    ValueError with the reason."""
    try:
        with open(path, newline="") as f:
            reader = csv.reader(f)
            header = [h.strip() for h in next(reader, [])]
            rows = [row for row in reader if row]
    except OSError as e:
        raise ValueError(f"cannot read {path}: {e}")
    needed = ["t", f"Xdot.{TORSO}.x"] + [f"{q}.{b}.{c}" for b in bodies for q, c in
                                          (("X", "x"), ("X", "y"), ("R", "a"), ("R", "b3"))]
    missing = [c for c in needed if c not in header]
    if missing:
        raise ValueError(f"{path} lacks the columns {', '.join(missing[:6])}{' ...' if len(missing) > 6 else ''}")
    if not rows:
        raise ValueError(f"{path} has no samples")
    wanted = needed + [h for h in header if h.startswith("contact.")]
    index = {name: header.index(name) for name in wanted}
    return {name: np.array([number(row[i]) if i < len(row) else math.nan for row in rows])
            for name, i in index.items()}


# ----------------------------------------------------------------------------------------------
# Geometry


def body_points(skeleton, name):
    """A body's points in its frame as drawn: its joint points, a single point mirrored through
    the centre (the forearms' free ends)."""
    for b in skeleton.get("bodies", []):
        if b["name"] == name:
            pts = [(number(p[0]), number(p[1])) for p in b["points"]]
            if len(pts) == 1:
                pts = [pts[0], (-pts[0][0], -pts[0][1])]
            return pts
    return []


def world_lines(ts, skeleton, k):
    """Per body the polyline of its points in the world at sample k: X + R p, R the planar spinor
    a + b3 e12 (angle 2 atan2(b3, a))."""
    lines = []
    for b in skeleton.get("bodies", []):
        name = b["name"]
        pts = body_points(skeleton, name)
        if len(pts) < 2:
            continue
        x, y = ts[f"X.{name}.x"][k], ts[f"X.{name}.y"][k]
        phi = 2.0 * math.atan2(ts[f"R.{name}.b3"][k], ts[f"R.{name}.a"][k])
        c, s = math.cos(phi), math.sin(phi)
        lines.append((name, [(x + c * px - s * py, y + s * px + c * py) for px, py in pts]))
    return lines


def joint_mismatch(ts, skeleton):
    """The largest distance between a joint as two bodies place it, at the first sample: a check that
    the skeleton and the spinor convention fit (0 up to rounding)."""
    worst = 0.0
    for k in (0, len(ts["t"]) // 2):
        ends = {}
        for name, pts in world_lines(ts, skeleton, k):
            ends[name] = pts
        pairs = [("torso", "thigh_r", 0, -1), ("thigh_r", "shank_r", 0, -1), ("torso", "thigh_l", 0, -1)]
        for a, b, ia, ib in pairs:
            if a in ends and b in ends:
                pa, pb = ends[a][ia], ends[b][ib]
                worst = max(worst, math.hypot(pa[0] - pb[0], pa[1] - pb[1]))
    return worst


def body_color(name):
    if name.endswith("_r") or name.endswith("_1"):
        return "tab:blue"
    if name.endswith("_l") or name.endswith("_2"):
        return "tab:orange"
    return "0.2"


# ----------------------------------------------------------------------------------------------
# Figures


def save(fig, figures, name):
    fig.savefig(os.path.join(figures, name), dpi=DPI)
    plt.close(fig)
    return name


def t_fall(case):
    w = case.get("walk") or {}
    return w.get("t_fall") if isinstance(w.get("t_fall"), (int, float)) else None


def mark_events(ax, case):
    tf = t_fall(case)
    if tf is not None:
        ax.axvline(tf, color="tab:red", linestyle="--", linewidth=1, label=f"fell at {tf:.2f} s")
    ended = case.get("ended") or {}
    if case.get("completed") is False and isinstance(ended.get("t"), (int, float)):
        ax.axvline(ended["t"], color="0.3", linestyle=":", linewidth=1.2, label=f"run ended at {ended['t']:.2f} s")


def contacts_figure(case, ts, figures):
    cols = [c for c in ts if c.startswith("contact.")]
    rows = []
    for hinge, label in CONTACT_LABELS.items():
        col = next((c for c in cols if c[len("contact."):].startswith(hinge + ".")), None)
        if col:
            rows.append((label, col))
    for c in cols:  # contacts of other names, after the four
        if c not in [r[1] for r in rows]:
            rows.append((c[len("contact."):], c))
    if not rows:
        return None
    t = ts["t"]
    dt = np.diff(t, append=t[-1] + (t[-1] - t[-2] if len(t) > 1 else 0.01))
    fig, ax = plt.subplots(figsize=(10, 0.55 * len(rows) + 1.6))
    for i, (label, col) in enumerate(rows):
        on = ts[col] > 0.5
        y = len(rows) - 1 - i
        spans = [(t[k], dt[k]) for k in np.nonzero(on)[0]]
        ax.broken_barh(spans, (y - 0.35, 0.7), color="tab:green" if "heel" in label else "tab:olive", linewidth=0)
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels([r[0] for r in reversed(rows)])
    ax.set_xlim(t[0], t[-1] if t[-1] > t[0] else t[0] + 1)
    ax.set_xlabel("t [s]")
    mark_events(ax, case)
    ax.grid(True, axis="x", alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize="small", loc="upper right")
    ax.set_title(f"{case_title(case)}: contact phases (bar: the switch is on)", fontsize="medium")
    fig.tight_layout()
    return save(fig, figures, f"contacts_{case['name']}.png")


def demanded(points, t):
    """The piecewise-linear demanded velocity at the times t (constant outside the points)."""
    pts = [(number(p[0]), number(p[1])) for p in points or [] if isinstance(p, list) and len(p) == 2]
    if not pts:
        return None
    return np.interp(t, [p[0] for p in pts], [p[1] for p in pts])


def velocity_figure(case, ts, figures):
    t = ts["t"]
    fig, ax = plt.subplots(figsize=(10, 4.2))
    ax.plot(t, ts[f"Xdot.{TORSO}.x"], linewidth=1.0, label="torso Xdot.torso.x")
    d = demanded(case.get("demanded_velocity"), t)
    if d is not None:
        ax.plot(t, d, color="0.3", linestyle="--", linewidth=1.1, label="demanded")
    mark_events(ax, case)
    # After a fall the velocities are no gait and may be huge: the view ends there.
    tf = t_fall(case)
    finite = np.isfinite(ts[f"Xdot.{TORSO}.x"])
    shown = finite & (t <= (tf + 0.3 if tf is not None else math.inf))
    if shown.any():
        v = ts[f"Xdot.{TORSO}.x"][shown]
        lo, hi = min(v.min(), 0.0 if d is None else d.min()), max(v.max(), 0.0 if d is None else d.max())
        pad = 0.1 * (hi - lo) + 0.05
        ax.set_ylim(lo - pad, hi + pad)
        if tf is not None:
            ax.set_xlim(t[0], min(t[-1], tf + 0.3) if t[-1] > t[0] else t[0] + 1)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("horizontal velocity [m/s]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="best")
    ax.set_title(f"{case_title(case)}: torso horizontal velocity", fontsize="medium")
    fig.tight_layout()
    return save(fig, figures, f"velocity_{case['name']}.png")


def stick_window(case, t):
    """[t0, t1] of the stick figures: the last second up to the fall (after it the plant's state
    can be far off the ground), else one second from the steady state (5 s) or the end."""
    tf = t_fall(case)
    if tf is not None:
        t1 = min(t[-1], tf)
        return max(t[0], t1 - STICK_WINDOW), t1
    t0 = max(t[0], min(5.0, t[-1] - STICK_WINDOW))
    return t0, min(t[-1], t0 + STICK_WINDOW)


def sticks_figure(case, ts, skeleton, figures):
    t = ts["t"]
    t0, t1 = stick_window(case, t)
    marks = np.arange(t0, t1 + 1e-9, STICK_DT)
    idx = np.unique(np.clip(np.searchsorted(t, marks - 1e-9), 0, len(t) - 1))
    fig, ax = plt.subplots(figsize=(11, 4.8))
    cmap = plt.get_cmap("viridis")
    xs = []
    for n, k in enumerate(idx):
        color = cmap(n / max(1, len(idx) - 1))
        for name, pts in world_lines(ts, skeleton, k):
            p = np.array(pts)
            if not np.isfinite(p).all() or p[:, 1].min() < -0.5 or p[:, 1].max() > 3.0:
                continue  # not a pose: a state the plant reached while failing
            ax.plot(p[:, 0], p[:, 1], color=color, linewidth=1.0, alpha=0.75, solid_capstyle="round")
            xs.extend(p[:, 0])
    xs = np.array(xs) if xs else np.array([0.0])
    ax.axhline(0.0, color="0.4", linewidth=1.5)
    ax.set_xlim(xs.min() - 0.3, xs.max() + 0.3)
    ax.set_ylim(-0.1, 2.0)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(t[idx[0]], t[idx[-1]]))
    fig.colorbar(sm, ax=ax, label="t [s]", fraction=0.03, pad=0.02)
    ax.set_title(f"{case_title(case)}: the robot every {STICK_DT:g} s, t = {t[idx[0]]:.2f} .. {t[idx[-1]]:.2f} s",
                 fontsize="medium")
    fig.tight_layout()
    return save(fig, figures, f"sticks_{case['name']}.png")


SWEEP_TITLES = {"velocity": ("demanded velocity [m/s]", "velocity"),
                "mass_error": ("controller's mass error e (masses × (1 + e))", "error"),
                "sampling": ("sampling period [s]", "period"),
                "noise": ("sigma of the joint angles [rad] (rates 10 sigma)", "sigma")}


def sweeps_figure(report, figures):
    sweeps = report.get("sweeps") or {}
    keys = [k for k in SWEEP_TITLES if isinstance(sweeps.get(k), list) and sweeps[k]]
    if not keys:
        return None
    fig, axes = plt.subplots(1, len(keys), figsize=(4.2 * len(keys), 4), squeeze=False)
    for ax, key in zip(axes[0], keys):
        label, field = SWEEP_TITLES[key]
        pts = [p for p in sweeps[key] if isinstance(p, dict)]
        x = np.array([number(p.get(field)) for p in pts])
        end = np.array([number((p.get("walk") or {}).get("t_fall")) if (p.get("walk") or {}).get("fell")
                        else number(p.get("t_end")) for p in pts])
        fell = np.array([bool((p.get("walk") or {}).get("fell")) for p in pts])
        ax.plot(x, end, color="0.6", linewidth=0.8)
        ax.plot(x[fell], end[fell], "x", color="tab:red", label="fell at t")
        ax.plot(x[~fell], end[~fell], "o", color="tab:green", label="up until the end")
        ax.set_xlabel(label)
        ax.set_ylim(bottom=0)
        ax.set_ylabel("t [s]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small", loc="best")
    fig.suptitle("Sweeps of walk_0.5: when the robot fell (or the run's end)")
    fig.tight_layout()
    return save(fig, figures, "sweeps.png")


# ----------------------------------------------------------------------------------------------
# Animation: a self-contained HTML page (inline SVG and JavaScript, no external URL)

ANIMATION = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>body {{ font-family: sans-serif; margin: 1em; }} svg {{ border: 1px solid #ccc; background: #fcfcfc; }}</style>
</head><body>
<h2>{title}</h2>
<p>{note}</p>
<svg id="view" width="900" height="450" viewBox="0 0 900 450"></svg>
<p><button id="play">pause</button> <input id="slider" type="range" min="0" max="0" value="0" style="width:600px">
<span id="time"></span></p>
<script>
const D = {data};
const svg = document.getElementById("view"), slider = document.getElementById("slider");
const NS = "http://www.w3.org/2000/svg", S = 200, W = 900, H = 450, GY = 400;
slider.max = D.t.length - 1;
const ground = document.createElementNS(NS, "line");
ground.setAttribute("y1", GY); ground.setAttribute("y2", GY); ground.setAttribute("x1", 0); ground.setAttribute("x2", W);
ground.setAttribute("stroke", "#777"); ground.setAttribute("stroke-width", 2); svg.appendChild(ground);
const ticks = [];
for (let i = 0; i < 12; i++) {{ const l = document.createElementNS(NS, "line"); l.setAttribute("y1", GY); l.setAttribute("y2", GY + 8);
  l.setAttribute("stroke", "#777"); svg.appendChild(l); ticks.push(l); }}
const lines = D.bodies.map((b, i) => {{ const p = document.createElementNS(NS, "polyline"); p.setAttribute("fill", "none");
  p.setAttribute("stroke", D.colors[i]); p.setAttribute("stroke-width", 5); p.setAttribute("stroke-linecap", "round");
  svg.appendChild(p); return p; }});
const label = document.createElementNS(NS, "text"); label.setAttribute("x", 10); label.setAttribute("y", 24); svg.appendChild(label);
function draw(k) {{
  const cx = D.cx[k];
  lines.forEach((p, i) => {{ const c = D.frames[k][i]; let s = "";
    for (let j = 0; j < c.length; j += 2) s += (W / 2 + S * (c[j] - cx)).toFixed(1) + "," + (GY - S * c[j + 1]).toFixed(1) + " ";
    p.setAttribute("points", s); }});
  const x0 = Math.floor(cx - W / 2 / S);
  ticks.forEach((l, i) => {{ const x = W / 2 + S * (x0 + i * 0.5 - cx); l.setAttribute("x1", x); l.setAttribute("x2", x); }});
  let text = "t = " + D.t[k].toFixed(2) + " s   torso x = " + cx.toFixed(2) + " m";
  if (D.t_fall !== null && D.t[k] >= D.t_fall) text += "   (fell at " + D.t_fall.toFixed(2) + " s)";
  label.textContent = text; document.getElementById("time").textContent = D.t[k].toFixed(2) + " s";
  slider.value = k;
}}
let k = 0, playing = true;
slider.oninput = () => {{ k = +slider.value; draw(k); }};
document.getElementById("play").onclick = (e) => {{ playing = !playing; e.target.textContent = playing ? "pause" : "play"; }};
setInterval(() => {{ if (!playing) return; k = (k + 1) % D.t.length; draw(k); }}, 1000 * D.dt);
draw(0);
</script></body></html>
"""


def animation(case, ts, skeleton, out):
    t = ts["t"]
    marks = np.arange(t[0], t[-1] + 1e-9, FRAME_DT)
    idx = np.unique(np.clip(np.searchsorted(t, marks - 1e-9), 0, len(t) - 1))
    names = [b["name"] for b in skeleton.get("bodies", []) if len(body_points(skeleton, b["name"])) >= 2]
    frames, cx = [], []
    for k in idx:
        lines = dict(world_lines(ts, skeleton, k))
        frame = []
        for n in names:
            pts = lines.get(n, [])
            frame.append([round(v, 3) if math.isfinite(v) else 0.0 for p in pts for v in p])
        frames.append(frame)
        x = ts[f"X.{TORSO}.x"][k]
        cx.append(round(float(x), 3) if math.isfinite(x) else 0.0)
    data = {"t": [round(float(t[k]), 3) for k in idx], "dt": FRAME_DT, "bodies": names,
            "colors": [{"tab:blue": "#1f77b4", "tab:orange": "#ff7f0e"}.get(body_color(n), "#333") for n in names],
            "frames": frames, "cx": cx, "t_fall": t_fall(case)}
    note = (f"{case.get('ours') or ''}. Right leg and arm blue, left orange; the view follows the torso "
            f"(ticks every 0.5 m). Frames every {FRAME_DT:g} s, in real time.")
    import html as _html
    page = ANIMATION.format(title=_html.escape(case_title(case)), note=_html.escape(note),
                            data=json.dumps(data, separators=(",", ":")))
    os.makedirs(os.path.join(out, "animations"), exist_ok=True)
    name = f"animations/{case['name']}.html"
    with open(os.path.join(out, name), "w") as f:
        f.write(page)
    return name


# ----------------------------------------------------------------------------------------------
# Report


def peak_u(case, before_fall=True):
    """The largest applied |u| over the actuators (up to the fall if the robot fell)."""
    src = (case.get("before_fall") or {}) if before_fall and case.get("before_fall") else case
    peaks = src.get("max_abs_u") or {}
    values = [number((v or {}).get("applied")) for v in peaks.values()]
    values = [v for v in values if math.isfinite(v)]
    return max(values) if values else None


def gait(w):
    """Mean velocity, step length, step frequency, cost of transport; "—" for a robot that fell (they
    would measure the fall)."""
    if w.get("fell"):
        return ["— (fell)"] * 4
    return [fmt(w.get(k)) for k in ("mean_velocity", "step_length", "step_frequency", "cost_of_transport")]


def summary_blocks(report, cases):
    header = ["case", "thesis says", "ours", "agrees", "fell at [s]", "steps", "distance [m]", "mean velocity [m/s]",
              "step length [m]", "step frequency [1/s]", "cost of transport", "max penetration [m]",
              "peak |u| [N m]", "run"]
    rows = []
    for case in cases:
        w = case.get("walk") or {}
        fell = bool(w.get("fell"))
        # A fallen robot's steps and distance are counted up to the fall (after it, no gait).
        steps = f"{fmt(w.get('steps'))} (to the fall)" if fell else fmt(w.get("steps"))
        distance = f"{fmt(w.get('distance'))} (to the fall)" if fell else fmt(w.get("distance"))
        ended = case.get("ended") or {}
        if case.get("error"):
            run = f"error: {case['error']}"
        elif case.get("completed"):
            run = f"completed, {fmt(case.get('t_end'), 1)} s"
        else:
            run = f"ended at {fmt(ended.get('t'))} s: {ended.get('reason') or '—'}"
        rows.append([f"{case['name']}: {case_title(case)} ({case.get('plant', '?')})",
                     case.get("thesis") or "not in the thesis", case.get("ours") or "—", yes_no(case.get("agrees")),
                     f"{fmt(w.get('t_fall'))} ({w.get('fall_cause')})" if fell else "no",
                     steps, distance, *gait(w),
                     f"{w['max_penetration']:.1e}" if isinstance(w.get("max_penetration"), float) else fmt(w.get("max_penetration")),
                     fmt(peak_u(case), 1), run])
    blocks = [("h", 2, "Cases"), ("table", header, rows),
              ("p", "Fell: the torso centre below 0.6 of its start height, the torso turned more than 45°, or a body "
                    "other than a foot on the ground (docs/scenario-format.md, walk). Steps: foot strikes (a foot down "
                    "again within 0.1 s bounced: no new strike); for a robot that fell, the strikes and the distance "
                    "the torso travelled up to the fall. Mean velocity, step length and frequency are measured after 5 s (null "
                    "before; not shown for a robot that fell). Peak |u|: the largest applied joint torque, up to the fall for a robot that fell. "
                    "Run: completed, or where and why the plant ended it (after a fall the native plant's "
                    "integration may fail: a result, not an error).")]
    differ = [c for c in cases if c.get("agrees") is False]
    blocks.append(("h", 2, "Where we differ"))
    if differ:
        blocks.append(("list", [f"{c['name']}: thesis: {c.get('thesis')}; ours: {c.get('ours')}" for c in differ]))
    else:
        blocks.append(("p", "No case with a thesis statement disagrees with it."))
    return blocks


def contact_blocks(cases):
    names = []
    for case in cases:
        for dof, v in (case.get("contacts") or {}).items():
            label = CONTACT_LABELS.get((v or {}).get("hinge"), dof)
            if label not in names:
                names.append(label)
    if not names:
        return []
    rows = []
    for case in cases:
        cells = {}
        for dof, v in (case.get("contacts") or {}).items():
            v = v or {}
            cells[CONTACT_LABELS.get(v.get("hinge"), dof)] = (f"{fmt(v.get('on'))} / {fmt(v.get('off'))} "
                                                               f"({fmt(v.get('switches'))})")
        rows.append([case["name"]] + [cells.get(n, "—") for n in names])
    return [("h", 2, "Contacts"),
            ("p", "Time each contact switch was on / off over the run [s], and how often it changed."),
            ("table", ["case"] + names, rows)]


def input_blocks(cases):
    actuators = []
    for case in cases:
        for a in (case.get("max_abs_u") or {}):
            if a not in actuators:
                actuators.append(a)
    if not actuators:
        return []
    rows = []
    for case in cases:
        src = case.get("before_fall") or case
        peaks = src.get("max_abs_u") or {}
        rows.append([case["name"] + (" (to the fall)" if case.get("before_fall") else "")] +
                    [fmt((peaks.get(a) or {}).get("applied"), 1) for a in actuators])
    return [("h", 2, "Peak inputs"),
            ("p", "Largest applied |u| per actuator [N m] (u1-u3 right hip, knee, ankle; u4-u6 left; u7-u10 the "
                  "arms), up to the fall for a robot that fell."),
            ("table", ["case"] + actuators, rows)]


# The value of each sweep's parameter that walk_0.5 itself has (the thresholds are read from it).
SWEEP_NOMINAL = {"velocity": 0.5, "mass_error": 0.0, "sampling": 0.01, "noise": 0.0}


def walked(point):
    """A sweep run that went to its end without a fall."""
    w = point.get("walk") or {}
    return not w.get("fell") and point.get("completed", True) is not False


def sweep_threshold(pts, field, nominal):
    """The contiguous range of values around the nominal one that walked, and the values that
    bracket it (the first that fell on either side; None at the sweep's end): (lo, hi, below, above),
    or None if the nominal value is not in the sweep or did not walk."""
    pts = sorted((p for p in pts if isinstance(p.get(field), (int, float))), key=lambda p: p[field])
    at = [i for i, p in enumerate(pts) if abs(p[field] - nominal) < 1e-12]
    if not at or not walked(pts[at[0]]):
        return None
    lo = hi = at[0]
    while lo > 0 and walked(pts[lo - 1]):
        lo -= 1
    while hi + 1 < len(pts) and walked(pts[hi + 1]):
        hi += 1
    below = pts[lo - 1][field] if lo > 0 else None
    above = pts[hi + 1][field] if hi + 1 < len(pts) else None
    return pts[lo][field], pts[hi][field], below, above


def sweep_blocks(report):
    sweeps = report.get("sweeps") or {}
    blocks, summary = [], []
    for key, (label, field) in SWEEP_TITLES.items():
        pts = [p for p in sweeps.get(key) or [] if isinstance(p, dict)]
        if not pts:
            continue
        rows = [[fmt(p.get(field), 3), p.get("ours") or "—"] for p in pts]
        blocks += [("h", 3, f"Sweep: {label}"), ("table", [field, "ours"], rows)]
        th = sweep_threshold(pts, field, SWEEP_NOMINAL[key])
        if th is None:
            summary.append([label, "the nominal value " + fmt(SWEEP_NOMINAL[key], 3) + " does not walk", "—", "—"])
        else:
            lo, hi, below, above = th
            summary.append([label, f"{fmt(lo, 3)} .. {fmt(hi, 3)}",
                            "—" if below is None else fmt(below, 3) + " falls",
                            "—" if above is None else fmt(above, 3) + " falls"])
    if blocks:
        blocks = [("h", 2, "Sweeps of walk_0.5 (--full)"),
                  ("p", "Thresholds: the values around walk_0.5's own (velocity 0.5 m/s, mass error 0, period "
                        "0.01 s, noise 0) over which every run walked to its end without a fall, and the first "
                        "value that fell on either side (— : the sweep's end walked)."),
                  ("table", ["sweep", "walks over", "below", "above"], summary)] + blocks
    return blocks


def num(x):
    """Four significant digits, or '—'."""
    return f"{x:.4g}" if isinstance(x, (int, float)) and not isinstance(x, bool) else "—"


def bracket(row):
    """A threshold row's result: the last value that passed and the first failure."""
    unit = row.get("unit") or ""
    if not row.get("nominal_passes"):
        return f"the nominal {num(row.get('nominal'))} {unit} fails"
    passed, failed = row.get("passed"), row.get("failed")
    if failed is None:
        return f"{num(row.get('limit'))} {unit} (the limit: no failure)"
    return f"{num(passed)} {unit} (fails at {num(failed)})"


def comparison_blocks(report):
    """--compare: ours and the SIMBICON baseline side by side, and a plain statement wherever ours
    is worse (judged on the bracket's passed end, in each row's direction)."""
    comp = report.get("comparison")
    if not isinstance(comp, dict) or not isinstance(comp.get("columns"), list) or len(comp["columns"]) != 2:
        return []
    ours, base = comp["columns"]
    rows, worse = [], []

    def nominal(col):
        n = col.get("nominal") or {}
        return (f"{'walks' if n.get('walks') else 'falls'}, {fmt(n.get('mean_velocity'), 2)} m/s, "
                f"{n.get('steps')} strikes")
    rows.append(["nominal run (30 s)", nominal(ours), nominal(base)])
    cot = [c.get("nominal", {}).get("cost_of_transport") for c in (ours, base)]
    rows.append(["cost of transport", fmt(cot[0], 2), fmt(cot[1], 2)])
    if all(isinstance(x, (int, float)) for x in cot) and cot[0] > cot[1]:
        worse.append(f"cost of transport {fmt(cot[0], 2)} against {fmt(cot[1], 2)}")
    rows.append(["sampling period of the nominal run [s]", fmt(ours.get("sampling_period"), 3), fmt(base.get("sampling_period"), 3)])

    def by_what(col):
        return {r.get("what"): r for r in col.get("thresholds") or [] if isinstance(r, dict)}
    to, tb = by_what(ours), by_what(base)
    # Velocity range: ours by the demanded velocity, SIMBICON by its lean; both as mean velocities.
    def speed(col_rows, up, down):
        lo, hi = col_rows.get(down) or {}, col_rows.get(up) or {}
        v = [(r.get("farthest_walk") or {}).get("mean_velocity") for r in (lo, hi)]
        return f"{fmt(v[0], 2)} .. {fmt(v[1], 2)} m/s", v
    so, vo = speed(to, "demanded velocity up", "demanded velocity down")
    sb, vb = speed(tb, "torso lean up", "torso lean down")
    rows.append(["mean velocities walked (30 s)", so + f" (demanded: {bracket(to.get('demanded velocity down', {}))} down, "
                 f"{bracket(to.get('demanded velocity up', {}))} up)",
                 sb + f" (torso lean {bracket(tb.get('torso lean down', {}))} down, {bracket(tb.get('torso lean up', {}))} up)"])
    if all(isinstance(x, (int, float)) for x in vo + vb):
        if vo[1] - vo[0] < vb[1] - vb[0]:
            worse.append(f"velocity range {so} against {sb}")
        if vo[1] < vb[1]:
            worse.append(f"top speed {fmt(vo[1], 2)} m/s against {fmt(vb[1], 2)}")
    def reach(r):  # how far from the nominal value the threshold lies
        return abs(r["passed"] - r["nominal"]) if r.get("failed") is not None else abs(r["limit"] - r["nominal"])
    for what in ("push backward", "push forward", "sampling period", "robot's masses up", "robot's masses down", "joint noise"):
        a, b = to.get(what), tb.get(what)
        if a is None or b is None:
            continue
        rows.append([what, bracket(a), bracket(b)])
        if a.get("nominal_passes") and b.get("nominal_passes"):
            if reach(a) < reach(b):
                worse.append(f"{what}: {bracket(a)} against {bracket(b)}")
    fused = to.get("joint noise, with the fusion")
    if fused is not None:
        rows.append(["joint noise, ours with its `fusion:` option (the noise's steady-state gain)", bracket(fused), "—"])
        b = tb.get("joint noise")
        if b is not None and fused.get("nominal_passes") and b.get("nominal_passes"):
            if reach(fused) < reach(b):
                worse.append(f"joint noise with the fusion: {bracket(fused)} against {bracket(b)}")
    def long_run(col):
        r = col.get("long_run")
        if not isinstance(r, dict):
            return "—"
        return (f"{r.get('steps')} strikes in {fmt(r.get('duration'), 0)} s"
                + (f", fell at {fmt(r.get('t_fall'), 1)} s" if r.get("fell") else ", no fall"))
    rows.append(["run to 1000 strikes", long_run(ours), long_run(base)])
    def terrain(col, key):
        r = (col.get("terrain") or {}).get(key)
        if not isinstance(r, dict):
            return None, "—"
        ok = not r.get("fell") and (r.get("distance") or 0) > 3.0  # past the terrain at x = 2 m
        text = (f"fell at {fmt(r.get('t_fall'), 2)} s" if r.get("fell") else "no fall") + \
            f", {fmt(r.get('distance'), 1)} m in {fmt(r.get('duration'), 0)} s"
        return ok, text
    for key, label in (("step_up_3cm", "step up 3 cm"), ("step_down_3cm", "step down 3 cm"),
                       ("slope_up_5pct", "slope up 5 %"), ("slope_down_5pct", "slope down 5 %")):
        (a_ok, a), (b_ok, b) = terrain(ours, key), terrain(base, key)
        if a == "—" and b == "—":
            continue
        rows.append([label, a, b])
        if b_ok and not a_ok:
            worse.append(f"{label}: {a} against {b}")
    lo, lb = ours.get("long_run") or {}, base.get("long_run") or {}
    if lo and lb and (lo.get("steps") or 0) < min(1000, lb.get("steps") or 0):
        worse.append(f"the long run: {long_run(ours)} against {long_run(base)}")
    blocks = [("h", 2, "Ours beside the SIMBICON baseline (--compare)"),
              ("p", f"Both on the native plant, the same robot and start; ours = walk_0.5 (100 Hz), SIMBICON = simbicon "
                    f"(1 kHz, full state). A run walks: {comp.get('walks')}. Pushes: {comp.get('push')}. Model error: "
                    f"{comp.get('model_error')}. Noise: {comp.get('noise')}. Every threshold is a bisection from the "
                    "nominal value (the last value that walked, and the first failure on the sequence of trials; every "
                    "trial is in report.json)."),
              ("table", ["", ours.get("name") or "ours", base.get("name") or "SIMBICON"], rows)]
    blocks.append(("p", "Where ours is worse: " + ("; ".join(worse) + "." if worse else "nowhere in this table.")))
    return blocks


def figure_blocks(cases, made):
    blocks = [("h", 2, "Figures")]
    for case in cases:
        name = case["name"]
        blocks.append(("h", 3, f"{name}: {case_title(case)}"))
        if name not in made["cases"]:
            blocks.append(("p", f"No figures ({made['missing'].get(name, 'no time series')})."))
            continue
        files = made["cases"][name]
        figs = case.get("thesis_figures")
        if files.get("contacts"):
            blocks.append(("fig", files["contacts"], f"{name}: contact phases of heel and ball of both feet."))
        blocks.append(("fig", files["velocity"], f"{name}: torso horizontal velocity and the demanded one "
                                                 f"(as thesis Figs. 6.30-6.32{'; ' + figs if figs else ''})."))
        blocks.append(("fig", files["sticks"], f"{name}: stick figures every {STICK_DT:g} s (as thesis Fig. 6.29)."))
        blocks.append(("link", files["animation"], f"{name}: animation of the run (HTML)"))
    if made.get("sweeps"):
        blocks.append(("fig", made["sweeps"], "Sweeps of walk_0.5: the time of the fall, or the run's end, per value."))
    return blocks


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        fail("usage: report_biped.py DIR (the --out directory of `dyadic report biped`)")
    out = argv[1]
    report = report_common.load_report(PROG, out, "biped", check_report)
    cases = report["cases"]
    skeleton = report.get("skeleton") or {"bodies": []}
    bodies = [b["name"] for b in skeleton["bodies"]] or [TORSO]
    figures = os.path.join(out, "figures")
    os.makedirs(figures, exist_ok=True)

    made = {"cases": {}, "missing": {}}
    for case in cases:
        path = os.path.join(out, case["dir"], "timeseries.csv")
        try:
            ts = read_timeseries(path, bodies)
        except ValueError as e:
            warn(f"case {case['name']}: {e}")
            made["missing"][case["name"]] = str(e)
            continue
        gap = joint_mismatch(ts, skeleton)
        if gap > 0.01:
            warn(f"case {case['name']}: the skeleton's joints are {gap:.3f} m apart (drawn as they are)")
        made["cases"][case["name"]] = {
            "contacts": contacts_figure(case, ts, figures),
            "velocity": velocity_figure(case, ts, figures),
            "sticks": sticks_figure(case, ts, skeleton, figures),
            "animation": animation(case, ts, skeleton, out),
        }
    made["sweeps"] = sweeps_figure(report, figures)

    title = report.get("title") or "Biped benchmark"
    blocks = [("p", "Produced by:"), ("code", report.get("command") or f"dyadic report biped --out {out}")]
    if report.get("quick"):
        blocks.append(("p", f"Quick mode: every run cut to {fmt(report.get('quick_duration'), 1)} s (for tests)."))
    blocks += summary_blocks(report, cases) + contact_blocks(cases) + input_blocks(cases) + sweep_blocks(report)
    blocks += comparison_blocks(report)
    blocks += figure_blocks(cases, made)
    write_report(out, title, blocks)
    print(f"{PROG}: wrote {os.path.join(out, 'report.md')}, report.html, {len(os.listdir(figures))} figures in "
          f"{figures} and the animations in {os.path.join(out, 'animations')}")


if __name__ == "__main__":
    main(sys.argv)
