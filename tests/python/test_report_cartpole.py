"""python/report_cartpole.py on a synthetic `dyadic report cartpole --out DIR`.

    /usr/bin/python3 -m unittest tests/python/test_report_cartpole.py    (from the repository root)
"""
import csv
import json
import math
import os
import shutil
import struct
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "python", "report_cartpole.py")
PYTHON = "/usr/bin/python3"  # Debian's, with numpy and matplotlib
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
POLE = 0.5  # m, cart to tip


def write_timeseries(path, swing_time, amplitude, duration=3.0, dt=0.01):
    """An analytic swing-up: phi goes smoothly from hanging to upright while the cart oscillates."""
    header = ["t", "q.x", "q.phi", "qdot.x", "X.cart.x", "X.cart.y", "X.pole.x", "X.pole.y",
              "u.u1", "u_applied.u1", "energy"]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for k in range(int(duration / dt) + 1):
            t = k * dt
            s = min(t / swing_time, 1.0)
            phi = -math.pi / 2 + math.pi * (3 * s * s - 2 * s ** 3)
            x = amplitude * math.sin(2 * math.pi * t / swing_time) * math.exp(-t)
            u = 60 * math.cos(2 * math.pi * t / swing_time) * math.exp(-t)
            w.writerow([t, x, phi, 0.0, x, 0.0, x + POLE * math.cos(phi), POLE * math.sin(phi),
                        u, max(-20.0, min(20.0, u)), 1.0 + math.sin(phi)])


def case(name, title, controller, start, figure_group, thesis, success, t_up, agrees, note="", groups=None):
    c = {"name": name, "title": title, "controller": controller, "plant": "native", "start": start,
         "figure_group": figure_group, "dir": f"cases/{name}", "thesis": thesis, "success": success,
         "time_to_upright": t_up, "ratio_to_min_time": t_up / 1.12 if t_up else None, "swings": 2,
         "falls": 0, "max_abs_u_demanded": 53.2, "max_abs_u_applied": 20.0, "track_usage": 1.34,
         "ours": f"ours for {name}", "agrees": agrees, "note": note}
    if groups is not None:
        c["groups"] = groups
    return c


CASES = [
    case("nominal", "Nominal (Table 6.3), start A", "hierarchical", "A", "tuning", "tuned case", True, 1.53, True),
    # "groups" must win over figure_group: otherwise "tuning" would have one case and no group figures
    case("slow", "Slow tuning, start A", "hierarchical", "A", "noise", "needs three swings", False, None, None,
         groups=["tuning"]),
    case("case4", "Nominal, start B", "hierarchical", "B", "start", "up from B as well", True, 1.8, True,
         groups=["parameters", "baseline"]),
    case("af_fragile_b", "Astrom-Furuta fragile, start B", "af_fragile", "B", "baseline", "", True, 2.4, False,
         note="our energy pump overshoots once"),
]
CASES[1]["comparison"] = [{"quantity": "tries", "thesis": 3.0, "ours": 6.0, "tolerance": "exact", "agrees": False}]


def report_json():
    return {
        "title": "Cart-pole benchmark (thesis section 6.1)",
        "command": "dyadic report cartpole --out DIR",
        "min_time": 1.12,
        "min_time_method": {"description": "bang-bang (synthetic)", "band": {"time": 0.82}},
        "upright_band_deg": 10,
        "cases": CASES,
        "sweeps": {
            "parameter_error": [{"controller": c, "error": e, "success": e < lim, "time_to_upright": 1.5 + e if e < lim else None}
                                for c, lim in (("hierarchical", 0.45), ("af_fragile", 0.1)) for e in (0.0, 0.1, 0.2, 0.4, 0.5)],
            "sampling": [{"controller": c, "period": p, "success": p < lim, "time_to_upright": 1.5 + 5 * p if p < lim else None}
                         for c, lim in (("hierarchical", 0.06), ("af_fragile", 0.03)) for p in (0.01, 0.02, 0.04, 0.08)],
        },
        "thresholds": {"hierarchical": {"max_parameter_error": 0.4, "max_period": 0.04},
                       "af_fragile": {"max_parameter_error": 0.0, "max_period": 0.02},
                       "af_robust": {"max_parameter_error": None, "max_period": None}},
        "thesis_thresholds": {"max_parameter_error": "< 0.5", "max_period": "< 0.07"},
        "weights_design": {"x": [-1.0, -0.5, 0.0, 0.5, 1.0],
                           "series": {"cart Xddot1": [1, 1, 1, 10, 100], "pole omegadot": [100, 30, 10, 3, 1],
                                      "tip Xddot1": [0.01, 0.1, 1, 10, 100], "tip Xddot2": [1, 2, 4, 8, 16]}},
        "cycle_benchmark": {"total_us": 3.1, "nodes": {"update & extrapolation": 0.2, "coordination": 2.9}},
        "robustness": {"set": "report", "description": "synthetic report set", "duration": 20,
                       "controllers": {"hierarchical": robustness_part(0.7625, 0.14875, 1.39, 0.19, 0.61),
                                       "af_fragile": robustness_part(0.1, 0.05, 1.3, 0.06, 0.34),
                                       "af_robust": robustness_part(0.95, 0.10625, 1.65, 0.91, 1.0)}},
        "fusion": fusion_part(),
    }


def fusion_part():
    """Case 8's fusion experiment (cartpole_fusion.hpp) and ours with the steady-state gain on the noise runs."""
    def variant(name, kept, worst, gain=None, falls=0):
        return {"name": name, "seeds": 20, "kept_99": kept, "in_band_worst": worst, "rms_deg_worst": 7.5,
                "seeds_hit_stop": 4, "steady_state_gain": gain,
                "failures": {"excursions": 20 - kept - falls, "largest_excursion_deg": 14.0, "falls": falls,
                             "falls_at_end_stop": falls},
                "median": {"rate_error": 0.32, "angle_error": 0.3, "noise_term": 0.31, "prediction_term": 0.044,
                           "inconsistency": 0.012, "state_error": 0.044}}
    gain = [{"dof": "phi", "sigma_a": 4.3, "qq": 0.0099, "qv": 0.0087, "vq": 0.0087, "vv": 0.13}]
    runs = [{"seed": k, "in_band_last_5s": 0.74 if k == 11 else (0.9 if k == 9 else 1.0), "hit_stop": k == 11}
            for k in range(1, 21)]
    band = {"seeds": 20, "kept_99": 18, "runs": runs, "without_noise": {"success": True, "time_to_upright": 2.78}}
    return {"tuning": {"seeds": [1001, 1020], "sigma_a": [0.44, 4.3]},
            "variants": [variant("p = 1", 14, 0.88), variant("p = 0.4", 14, 0.52, falls=1),
                         variant("steady state", 18, 0.74, gain)],
            "steady_state_noise_band": {"A": band, "B": band}}


SIGNS = [f"m1{a}m2{b}l{c}" for a in "+-" for b in "+-" for c in "+-"]


def robustness_part(error, period, t_nominal, in_band_min, random_rate):
    """One controller's report set (cartpole_robustness.hpp): thresholds per sign, noise, random starts."""
    def start(x):
        errors = [{"signs": s, "threshold": error if s != "m1-m2-l-" else error / 2, "failed_at": error + 0.00625,
                   "tried": [[error, True], [error + 0.00625, False]]} for s in SIGNS]
        return {"start": {"x": x, "phi": -1.57, "xdot": 0, "phidot": 0}, "errors": errors, "min_error": error / 2,
                "min_error_signs": "m1-m2-l-", "period": {"threshold": period, "failed_at": None, "tried": []},
                "nominal": {"success": True, "time_to_upright": t_nominal},
                "noise": {"seeds": [1, 20], "success_rate": 0.6,
                          "in_band_last_5s": {"n": 20, "median": 1.0, "q1": 0.95, "q3": 1.0, "min": in_band_min, "max": 1.0},
                          "runs": []}}
    return {"starts": {"A": start(1.0), "B": start(0.0)},
            "random": {"seed": 1, "n": 100, "success_rate": random_rate, "hit_stop": 3, "runs": [],
                       "time_to_upright": {"n": 61, "median": 1.85, "q1": 0.33, "q3": 3.65, "min": 0.0, "max": 6.38}}}


def run(directory):
    return subprocess.run([PYTHON, SCRIPT, directory], capture_output=True, text=True, timeout=300)


class ReportCartpoleTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="report_cartpole_")
        for i, c in enumerate(CASES):
            os.makedirs(os.path.join(cls.dir, c["dir"]))
            write_timeseries(os.path.join(cls.dir, c["dir"], "timeseries.csv"), 1.0 + 0.3 * i, 0.5 + 0.2 * i)
        with open(os.path.join(cls.dir, "report.json"), "w") as f:
            json.dump(report_json(), f)
        cls.result = run(cls.dir)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def test_exit_code(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)

    def test_reports_name_cases_and_thesis(self):
        for name in ("report.md", "report.html"):
            with open(os.path.join(self.dir, name)) as f:
                text = f.read()
            for c in CASES:
                self.assertIn(c["name"], text, name)
                self.assertIn(c["ours"], text, name)
                if c["thesis"]:
                    self.assertIn(c["thesis"], text, name)
            self.assertIn("our energy pump overshoots once", text, name)  # where we differ
            self.assertIn("tries: 3 / 6 (exact)", text, name)  # the thesis' numbers beside ours
            self.assertIn("Minimum time: bang-bang (synthetic); into the ±10° band (first entry) 0.820 s.", text, name)
            self.assertIn("Fig. 6.6", text, name)
            self.assertIn("Fig. 6.9", text, name)
            # "case4" is case 4 by its name although third in report order; the baseline case after
            # it has no thesis figure
            self.assertIn("Case 4, Nominal, start B: tip path, horizontal motion, force (thesis Fig. 6.12)", text, name)
            self.assertIn("Astrom-Furuta fragile, start B: tip path, horizontal motion, force (no thesis figure)",
                          text, name)
            self.assertIn("update &", text, name)  # cycle benchmark (escaped as &amp; in HTML)
        with open(os.path.join(self.dir, "report.html")) as f:
            page = f.read()
        self.assertTrue(page.startswith("<!DOCTYPE html>"))
        self.assertIn('<img src="figures/case_nominal.png"', page)
        self.assertIn("<table>", page)
        with open(os.path.join(self.dir, "report.md")) as f:
            self.assertIn("](figures/group_tuning_path.png)", f.read())

    def test_robustness_table_and_item4_targets(self):
        with open(os.path.join(self.dir, "report.md")) as f:
            text = f.read()
        self.assertIn("## Out-of-sample robustness", text)
        # ours from A: worst direction with its bracket, the minimum over the signs and which, period, noise
        self.assertIn("| hierarchical | A | 0.7625 [0.7625, 0.7687) | 0.3812 [0.3812, 0.7687) (m1-m2-l-) | "
                      "0.14875 (all) | 1.39 | 60 % | 100 (19-100) |  |  |", text)
        self.assertIn("| Astrom-Furuta (robust) | 100 random |  |  |  |  |  |  | 100 % | 1.85 [0.33, 3.65] (0.00-6.38) |", text)
        self.assertIn("| controller | start | m1+m2+l+ | m1+m2+l- |", text)
        # item 4: 0.7625 < 0.9 not met, 0.14875 >= 0.14 met, 1.39 s > 1.2 x 1.12 s not met
        self.assertIn("| model error ≥ 0.9 (worst direction m1-m2+l+, A and B) | 0.7625 / 0.7625 | **no** |", text)
        self.assertIn("the trade-off figure below", text)  # the why-not points to the stored curve
        self.assertIn("](figures/cartpole_tradeoff.png)", text)
        self.assertIn("| sampling period ≥ 0.14 s (A and B) | 0.1487 / 0.1487 | yes |", text)
        self.assertIn("| swing-up from A and B ≤ 1.344 s (1.35 s, 1.2 × the minimum time) | 1.39 / 1.39 | **no** |", text)
        self.assertIn("4 of 7 comparisons | **no** |", text)
        # case 8's fusion: the thesis' p = 0.4 keeps no more seeds than p = 1, the steady-state gain more
        self.assertIn("| case 8: the thesis' (6.6), p = 0.4 better than p = 1 over 20 seeds (seeds ≥ 99 % in band) | "
                      "14 against 14 of 20 (worst seed 52 % against 88 %) | **no** |", text)
        self.assertIn("| case 8: steady-state gain (option) better than p = 1 over 20 seeds (seeds ≥ 99 % in band) | "
                      "18 against 14 of 20 (worst seed 74 % against 88 %) | yes |", text)
        self.assertIn("with the steady-state fusion | 18 of 20 seeds / 18 of 20 seeds | **no** |", text)
        self.assertIn("## Case 8's fusion over 20 seeds (issue 11 item 4)", text)
        self.assertIn("| p = 0.4 | 14 of 20 | 5 (to 14°) / 1 (1) | 52 % |", text)
        self.assertIn("| hierarchical, steady-state fusion (option) | A | 18 of 20 | 1 of 2 | 74 % |", text)

    def test_doc_table_is_written_between_its_markers(self):
        # --doc-table rewrites only the generated block of a Markdown file (docs/cartpole.md's
        # results table): the thesis' cases with the numbers beside ours; text around it stays.
        doc = os.path.join(self.dir, "doc.md")
        with open(doc, "w") as f:
            f.write(f"before\n<!-- results table: generated by `python3 python/report_cartpole.py DIR --doc-table FILE`; do not edit -->\n"
                    f"old table\n<!-- end of the generated results table -->\n"
                    f"<!-- robustness table: generated by `python3 python/report_cartpole.py DIR --doc-table FILE`; do not edit -->\n"
                    f"old robustness\n<!-- end of the generated robustness table -->\n"
                    f"<!-- fusion table: generated by `python3 python/report_cartpole.py DIR --doc-table FILE`; do not edit -->\n"
                    f"old fusion\n<!-- end of the generated fusion table -->\nafter\n")
        result = subprocess.run([PYTHON, SCRIPT, self.dir, "--doc-table", doc], capture_output=True, text=True, timeout=300)
        self.assertEqual(result.returncode, 0, result.stderr)
        text = open(doc).read()
        self.assertTrue(text.startswith("before\n"), text)
        self.assertTrue(text.endswith("after\n"), text)
        self.assertNotIn("old table", text)
        self.assertNotIn("old robustness", text)
        self.assertNotIn("old fusion", text)
        self.assertIn("| phi | 4.300 | 0.0099 | 0.0087 | 0.0087 | 0.1300 |", text)  # the steady-state gain
        self.assertIn("| hierarchical | B | 0.7625 [0.7625, 0.7687) |", text)
        self.assertIn("| slow (native) | needs three swings | ours for slow | tries: 3 / 6 (exact) | — |", text)
        self.assertNotIn("af_fragile_b", text)  # the baseline is not a thesis case
        with open(doc, "w") as f:
            f.write("no markers\n")
        result = subprocess.run([PYTHON, SCRIPT, self.dir, "--doc-table", doc], capture_output=True, text=True, timeout=300)
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("markers of the generated table are missing", result.stderr)

    def test_figures(self):
        expected = [f"case_{c['name']}.png" for c in CASES]
        expected += [f"group_{g}_{k}.png" for g in ("tuning", "baseline") for k in ("path", "horizontal", "vertical")]
        expected += ["sweeps.png", "weights.png", "baseline.png", "cartpole_tradeoff.png"]
        for name in expected:
            path = os.path.join(self.dir, "figures", name)
            self.assertTrue(os.path.isfile(path), name)
            with open(path, "rb") as f:
                head = f.read(24)
            self.assertEqual(head[:8], PNG_MAGIC, name)
            width, height = struct.unpack(">II", head[16:24])  # IHDR
            self.assertGreater(min(width, height), 300, name)
            self.assertGreater(os.path.getsize(path), 10000, name)
        # a group of one case gets no group figures
        for g in ("parameters", "start", "noise"):
            self.assertFalse(os.path.exists(os.path.join(self.dir, "figures", f"group_{g}_path.png")), g)


class ReportCartpoleErrorTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="report_cartpole_err_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def assert_fails(self, fragment):
        result = run(self.dir)
        self.assertNotEqual(result.returncode, 0)
        lines = result.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, result.stderr)
        self.assertIn(fragment, lines[0])

    def test_missing_report_json(self):
        self.assert_fails("report.json is missing")

    def test_invalid_json(self):
        with open(os.path.join(self.dir, "report.json"), "w") as f:
            f.write("{not json")
        self.assert_fails("not valid JSON")

    def test_no_cases(self):
        with open(os.path.join(self.dir, "report.json"), "w") as f:
            json.dump({"title": "x", "cases": []}, f)
        self.assert_fails("malformed")

    def test_missing_timeseries_is_reported_not_fatal(self):
        report = report_json()
        report["cases"] = CASES[:1]
        with open(os.path.join(self.dir, "report.json"), "w") as f:
            json.dump(report, f)
        result = run(self.dir)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("timeseries.csv", result.stderr)
        with open(os.path.join(self.dir, "report.md")) as f:
            self.assertIn("no figure", f.read())


if __name__ == "__main__":
    unittest.main()
