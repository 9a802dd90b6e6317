"""python/report_biped.py on a synthetic `dyadic report biped --out DIR`.

    /usr/bin/python3 -m unittest tests/python/test_report_biped.py    (from the repository root)
"""
import csv
import json
import math
import os
import re
import shutil
import struct
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "python", "report_biped.py")
PYTHON = "/usr/bin/python3"  # Debian's, with numpy and matplotlib
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"

# Two bodies are enough for the figures: a torso (hip below, shoulder above) and a foot.
SKELETON = {"bodies": [{"name": "torso", "points": [[0.0, -0.32], [0.0, 0.18]]},
                       {"name": "foot_r", "points": [[-0.1, 0.0], [0.1, 0.0]]},
                       {"name": "forearm_1", "points": [[0.0, 0.15]]}]}
CONTACTS = ["ball_r.2.t2", "heel_r.2.t2"]


def write_timeseries(path, velocity, fall_at=None, duration=2.0, dt=0.01):
    """The torso moving at `velocity`, tipping over after fall_at; the heel on for the first half."""
    bodies = [b["name"] for b in SKELETON["bodies"]]
    header = ["t"] + [f"{q}.{b}.{c}" for b in bodies for q, c in (("X", "x"), ("X", "y"), ("R", "a"), ("R", "b3"))]
    header += ["Xdot.torso.x"] + [f"contact.{c}" for c in CONTACTS]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for k in range(int(duration / dt) + 1):
            t = k * dt
            tilt = 0.0 if fall_at is None or t < fall_at else min(1.5, 3 * (t - fall_at))
            row = [t]
            for b in bodies:
                y = {"torso": 1.2 * math.cos(tilt), "foot_r": 0.0, "forearm_1": 1.0}[b]
                row += [velocity * t, y, math.cos(tilt / 2), math.sin(tilt / 2)]
            row += [velocity, int(t < duration / 2), 1]
            w.writerow(row)


def case(name, thesis, fell, t_fall, agrees, ours, completed=True):
    return {"name": name, "title": f"Title of {name}", "plant": "native", "dir": f"cases/{name}",
            "thesis": thesis, "thesis_figures": "", "duration": 2.0, "demanded_velocity": [[0.0, 0.5]],
            "completed": completed,
            "ended": {"t": 1.7 if not completed else 2.0,
                      "reason": "native plant: integration failed at t = 1.7" if not completed else "duration reached"},
            "t_end": 1.7 if not completed else 2.0,
            # the walk metrics end at the fall
            "walk": {"fell": fell, "t_fall": t_fall, "fall_cause": "torso tilted" if fell else None,
                     "steps": 2 if fell else 3, "distance": 0.42 if fell else 1.0, "mean_velocity": None, "step_length": None, "step_frequency": None,
                     "cost_of_transport": 0.4, "max_penetration": 1e-9},
            # a fallen robot's inputs blew up after the fall
            "max_abs_u": {"u1": {"demanded": 1e9 if fell else 50.0, "applied": 1e9 if fell else 50.0},
                          "u2": {"demanded": 12.0, "applied": 12.0}},
            "contacts": {"ball_r.2.t2": {"hinge": "ball_r", "on": 2.0, "off": 0.0, "switches": 0},
                         "heel_r.2.t2": {"hinge": "heel_r", "on": 1.0, "off": 1.0, "switches": 1}},
            "before_fall": ({"t": t_fall, "distance": 0.42,
                             "max_abs_u": {"u1": {"demanded": 77.0, "applied": 77.0}, "u2": {"demanded": 5.0, "applied": 5.0}},
                             "contacts": {}} if fell else None),
            "ours": ours, "agrees": agrees, "error": None}


CASES = [
    case("walk_0.5", "tuned case, steady state after the second step", False, None, True, "walked 3 steps"),
    case("walk_1.2", "fails", True, 0.8, True, "fell at t = 0.80 s (torso tilted) after 2 steps", completed=False),
    case("stand", "", False, None, None, "stood 2 s without a step"),
]


def threshold(what, unit, nominal, passed, failed, limit, far=None):
    return {"what": what, "unit": unit, "nominal": nominal, "nominal_passes": True, "passed": passed, "failed": failed,
            "limit": limit, "tol": 0.01, "tried": [[nominal, True], [passed, True]] + ([[failed, False]] if failed else []),
            "farthest_walk": far}


COMPARISON = {
    "walks": "no fall in 30 s and at least 5 strikes", "push": "a force for 0.1 s", "model_error": "masses x (1 + e)",
    "noise": "sigma", "columns": [
        {"name": "ours", "sampling_period": 0.01,
         "nominal": {"walks": True, "steps": 25, "mean_velocity": 0.52, "cost_of_transport": 0.46},
         "thresholds": [threshold("demanded velocity up", "m/s", 0.5, 0.65, 0.675, 2.0, {"mean_velocity": 0.67}),
                        threshold("demanded velocity down", "m/s", 0.5, 0.075, 0.05, -0.5, {"mean_velocity": 0.08}),
                        threshold("push backward", "N s", 0.0, -85.0, -87.5, -400.0),
                        threshold("push forward", "N s", 0.0, 42.5, 45.0, 400.0),
                        threshold("joint noise", "rad", 0.0, 0.0035, 0.004, 0.1),
                        threshold("joint noise, with the fusion", "rad", 0.0, 0.0065, 0.007, 0.1)],
         "long_run": {"duration": 1380, "steps": 1104, "fell": False, "t_fall": None},
         "terrain": {"slope_up_5pct": {"fell": False, "t_fall": None, "distance": 2.4, "duration": 30, "steps": 4},
                     "step_up_3cm": {"fell": False, "t_fall": None, "distance": 13.2, "duration": 30, "steps": 20}}},
        {"name": "simbicon", "sampling_period": 0.001,
         "nominal": {"walks": True, "steps": 82, "mean_velocity": 0.9, "cost_of_transport": 0.62},
         "thresholds": [threshold("torso lean up", "rad", 0.0, 0.125, 0.13125, 0.5, {"mean_velocity": 1.12}),
                        threshold("torso lean down", "rad", 0.0, -0.08125, -0.0875, -0.5, {"mean_velocity": 0.79}),
                        threshold("push backward", "N s", 0.0, -120.0, -122.5, -400.0),
                        threshold("push forward", "N s", 0.0, 35.0, 37.5, 400.0),
                        threshold("joint noise", "rad", 0.0, 0.0175, 0.018, 0.1)],
         "long_run": {"duration": 410, "steps": 1123, "fell": False, "t_fall": None},
         "terrain": {"slope_up_5pct": {"fell": False, "t_fall": None, "distance": 23.0, "duration": 30, "steps": 90},
                     "step_up_3cm": {"fell": True, "t_fall": 3.83, "distance": 2.7, "duration": 30, "steps": 5}}}]}


class ReportBipedTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="report_biped_")
        for c in CASES:
            os.makedirs(os.path.join(cls.dir, c["dir"]))
            write_timeseries(os.path.join(cls.dir, c["dir"], "timeseries.csv"), 0.5,
                             c["walk"]["t_fall"] if c["walk"]["fell"] else None)
        report = {"title": "Biped benchmark (thesis section 6.2.3)", "command": "dyadic report biped --out DIR",
                  "quick": False, "cases": CASES, "skeleton": SKELETON,
                  "sweeps": {"velocity": [{"velocity": v, "t_end": 2.0, "ours": f"ours at {v}",
                                           "walk": {"fell": v > 1 or v < 0.2, "t_fall": 1.0 if v > 1 or v < 0.2 else None}}
                                          for v in (0.1, 0.3, 0.5, 1.0, 1.5)],
                             "sampling": [{"period": T, "t_end": 2.0, "ours": f"ours at {T}",
                                           "walk": {"fell": T != 0.02, "t_fall": None if T == 0.02 else 1.0}}
                                          for T in (0.01, 0.02)]},
                  "comparison": COMPARISON}
        with open(os.path.join(cls.dir, "report.json"), "w") as f:
            json.dump(report, f)
        cls.result = subprocess.run([PYTHON, SCRIPT, cls.dir], capture_output=True, text=True, timeout=300)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def test_exit_code(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertNotIn("skeleton's joints", self.result.stderr)  # the hip is where the torso puts it

    def test_reports(self):
        for name in ("report.md", "report.html"):
            with open(os.path.join(self.dir, name)) as f:
                text = f.read()
            for c in CASES:
                self.assertIn(c["name"], text, name)
                self.assertIn(c["ours"], text, name)
                if c["thesis"]:
                    self.assertIn(c["thesis"], text, name)
            self.assertIn("not in the thesis", text, name)
            self.assertIn("0.80 (torso tilted)", text, name)           # fell at
            self.assertIn("2 (to the fall)", text, name)               # strikes up to the fall
            self.assertIn("ended at 1.70 s: native plant: integration failed", text, name)
            self.assertIn("77.0", text, name)                          # peak |u| up to the fall ...
            self.assertNotIn("1000000000.0", text, name)               # ... not after it
            self.assertIn("1.00 / 1.00 (1)", text, name)               # heel on / off (switches)
            self.assertIn("ours at 1.5", text, name)                   # the sweep
            self.assertIn("0.300 .. 1.000", text, name)                # its threshold: 0.3 to 1.0 walk
            self.assertIn("0.100 falls", text, name)                   # bracketed by 0.1 ...
            self.assertIn("1.500 falls", text, name)                   # ... and 1.5
            self.assertIn("the nominal value 0.010 does not walk", text, name)
            self.assertIn("Fig. 6.29", text, name)
            # --compare: both columns, the brackets, and where ours is worse (backward push only).
            self.assertIn("Ours beside the SIMBICON baseline", text, name)
            self.assertIn("-85 N s (fails at -87.5)", text, name)
            self.assertIn("0.08 .. 0.67 m/s", text, name)               # ours' velocities walked
            self.assertIn("1104 strikes in 1380 s, no fall", text, name)
            worse = text[text.index("Where ours is worse"):].split("\n")[0]
            self.assertIn("push backward", worse, name)
            self.assertIn("top speed 0.67 m/s against 1.12", worse, name)
            self.assertNotIn("velocity range", worse, name)            # ours' range is the wider
            self.assertNotIn("push forward", worse, name)              # ours survives more forward
            self.assertNotIn("cost of transport", worse, name)         # and costs less
            self.assertIn("slope up 5 %: no fall, 2.4 m in 30 s", worse, name)  # stopped at the slope's foot
            self.assertNotIn("step up", worse, name)                   # SIMBICON trips there
            self.assertIn("fell at 3.83 s, 2.7 m in 30 s", text, name)
            # The fusion's noise row: ours only, and worse than SIMBICON's noise threshold too.
            self.assertIn("joint noise, ours with its `fusion:` option", text.replace("<code>fusion:</code>", "`fusion:`"), name)
            self.assertIn("joint noise with the fusion:", worse, name)
        with open(os.path.join(self.dir, "report.html")) as f:
            page = f.read()
        self.assertIn('<img src="figures/sticks_walk_0.5.png"', page)
        self.assertIn('href="animations/walk_1.2.html"', page)

    def test_figures(self):
        expected = [f"{kind}_{c['name']}.png" for c in CASES for kind in ("contacts", "velocity", "sticks")]
        expected.append("sweeps.png")
        for name in expected:
            path = os.path.join(self.dir, "figures", name)
            self.assertTrue(os.path.isfile(path), name)
            with open(path, "rb") as f:
                head = f.read(24)
            self.assertEqual(head[:8], PNG_MAGIC, name)
            width, height = struct.unpack(">II", head[16:24])
            self.assertGreater(min(width, height), 300, name)

    def test_animation_is_self_contained(self):
        with open(os.path.join(self.dir, "animations", "walk_1.2.html")) as f:
            page = f.read()
        self.assertTrue(page.startswith("<!DOCTYPE html>"))
        self.assertNotRegex(page, r"(src|href)\s*=\s*[\"']?https?:")
        data = json.loads(re.search(r"const D = (\{.*?\});\n", page).group(1))
        self.assertEqual(data["bodies"], ["torso", "foot_r", "forearm_1"])
        self.assertEqual(len(data["frames"]), len(data["t"]))
        self.assertAlmostEqual(data["t"][1] - data["t"][0], 0.04, places=6)
        # frame 0: the torso upright at x = 0, from the hip (y 1.2 - 0.32) to the shoulder (1.2 + 0.18)
        self.assertEqual(data["frames"][0][0], [0.0, 0.88, 0.0, 1.38])
        # the forearm's single joint point is mirrored through its centre
        self.assertEqual(data["frames"][0][2], [0.0, 1.15, 0.0, 0.85])
        self.assertEqual(data["t_fall"], 0.8)


class ReportBipedErrorTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="report_biped_err_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def run_script(self):
        return subprocess.run([PYTHON, SCRIPT, self.dir], capture_output=True, text=True, timeout=120)

    def test_missing_report_json_is_one_line(self):
        r = self.run_script()
        self.assertEqual(r.returncode, 1)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertIn("report.json is missing", r.stderr)

    def test_missing_timeseries_is_reported_not_fatal(self):
        with open(os.path.join(self.dir, "report.json"), "w") as f:
            json.dump({"cases": CASES[:1], "skeleton": SKELETON}, f)
        r = self.run_script()
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("timeseries.csv", r.stderr)
        with open(os.path.join(self.dir, "report.md")) as f:
            self.assertIn("No figures", f.read())


if __name__ == "__main__":
    unittest.main()
