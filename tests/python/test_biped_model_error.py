"""python/biped_model_error.py: the robot's scaled model, and the scenario it writes (robot model,
the controller's nominal model, joint noise, controller keys) as `dyadic simulate` reads it.

    DYADIC_EXE=build/apps/dyadic /usr/bin/python3 -m unittest tests/python/test_biped_model_error.py
"""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DYADIC = os.environ.get("DYADIC_EXE", os.path.join(ROOT, "build", "apps", "dyadic"))
sys.path.insert(0, os.path.join(ROOT, "python"))  # the scripts under test
import biped_model_error as me  # noqa: E402
MODEL = os.path.join(ROOT, "examples", "biped", "biped.yaml")
BASE = os.path.join(ROOT, "examples", "biped", "cases", "walk_0.5.yaml")


def masses(text):
    return [(float(m), float(i)) for m, i in me.MASS.findall(text)]


class ScaledModel(unittest.TestCase):
    def test_each_body_is_scaled_by_its_own_factor(self):
        text = open(MODEL).read()
        nominal = masses(text)
        self.assertEqual(len(nominal), 11)
        factors = [1.0 + 0.01 * k for k in range(len(nominal))]
        for (m0, i0), (m1, i1), f in zip(nominal, masses(me.scaled_model(text, factors)), factors):
            self.assertAlmostEqual(m1, m0 * f, places=12)
            self.assertAlmostEqual(i1, i0 * f, places=12)


class Scenario(unittest.TestCase):
    def run_case(self, robot_factors, noise):
        work = tempfile.mkdtemp()
        robot = os.path.join(work, "robot.yaml")
        with open(robot, "w") as f:
            f.write(me.scaled_model(open(MODEL).read(), robot_factors))
        text = me.scenario_text(BASE, robot, MODEL, 0.05, noise, 7, [("heel_down_forward", "false")])
        self.assertIn("model: %s\ncontroller_model: %s\n" % (robot, MODEL), text)
        self.assertIn("  heel_down_forward: false\n", text)
        case = os.path.join(work, "case.yaml")
        with open(case, "w") as f:
            f.write(text)
        out = os.path.join(work, "out")
        subprocess.run([DYADIC, "simulate", case, "--out", out, "--quiet"], check=True, stdout=subprocess.DEVNULL)
        return text, list(csv.DictReader(open(os.path.join(out, "timeseries.csv"))))

    def test_noise_reaches_every_measured_joint_and_only_with_a_sigma(self):
        text, rows = self.run_case([0.9] * 11, 0.01)
        self.assertIn("  seed: 7\n", text)
        for d in ["hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l", "shoulder_1", "elbow_1", "shoulder_2", "elbow_2"]:
            self.assertIn("%s: {q: 0.01, qdot: 0.1}" % d, text)
            err = [float(r["y.q." + d]) - float(r["q." + d]) for r in rows]
            self.assertGreater(max(abs(e) for e in err), 1e-4, d)
        _, rows = self.run_case([0.9] * 11, 0.0)
        self.assertEqual([r["y.q.knee_r"] for r in rows], [r["q.knee_r"] for r in rows])

    def test_the_controller_keeps_the_nominal_model_while_the_robot_differs(self):
        # The first u is computed from the same measurement: equal only if the controller's model is
        # the nominal one for both (its gravity load scales with the masses); the robots then move
        # differently under it.
        _, light = self.run_case([0.8] * 11, 0.0)
        _, same = self.run_case([1.0] * 11, 0.0)
        self.assertEqual(light[0]["u.u1"], same[0]["u.u1"])
        moved = lambda rows: abs(float(rows[4]["X.torso.y"]) - float(rows[0]["X.torso.y"])) + abs(float(rows[4]["X.torso.x"]) - float(rows[0]["X.torso.x"]))
        self.assertNotEqual(moved(light), moved(same))


if __name__ == "__main__":
    unittest.main()
