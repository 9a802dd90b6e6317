"""python/biped_push.py: the push it writes (an impulse, or with --pulse a force of the same N s) as
`dyadic simulate` reads and applies it, and a push survived and one that falls.

    DYADIC_EXE=build/apps/dyadic /usr/bin/python3 -m unittest tests/python/test_biped_push.py
"""
import json
import os
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DYADIC = os.environ.get("DYADIC_EXE", os.path.join(ROOT, "build", "apps", "dyadic"))
sys.path.insert(0, os.path.join(ROOT, "python"))  # the scripts under test
import biped_push as bp  # noqa: E402
CASES = os.path.join(ROOT, "examples", "biped", "cases")
STAND = os.path.join(CASES, "stand.yaml")


class Push(unittest.TestCase):
    def run_push(self, push, pulse, t=1.0, after=1.0):
        work = tempfile.mkdtemp()
        survived, walk = bp.survives(DYADIC, work, open(STAND).read(), CASES, t, after, push, "torso", pulse)
        summary = os.path.join(work, "push_%+.3f" % push, "summary.json")
        return survived, walk, json.load(open(summary))

    def test_a_pulse_is_a_force_of_the_same_newton_seconds(self):
        _, _, s = self.run_push(-30.0, 0.1)
        self.assertEqual(len(s["disturbances"]), 1)
        d = s["disturbances"][0]
        self.assertEqual(d["body"], "torso")
        self.assertAlmostEqual(d["t"], 1.0)
        self.assertAlmostEqual(d["duration"], 0.1)
        self.assertAlmostEqual(d["force"][0] * d["duration"], -30.0, places=9)
        self.assertNotIn("impulse", d)
        self.assertAlmostEqual(s["duration"], 2.0)  # t + after

    def test_without_pulse_it_is_an_impulse(self):
        _, _, s = self.run_push(25.0, 0.0)
        d = s["disturbances"][0]
        self.assertAlmostEqual(d["impulse"][0], 25.0)
        self.assertNotIn("force", d)

    def test_the_run_lasts_at_least_to_the_pulses_end(self):
        self.assertIn("duration: 0.3", bp.disturbance(1.0, "torso", 3.0, 0.3))
        _, _, s = self.run_push(-5.0, 0.5, after=0.2)
        self.assertAlmostEqual(s["duration"], 1.5)

    def test_a_small_push_is_survived_and_a_huge_one_falls(self):
        survived, walk, _ = self.run_push(-10.0, 0.1, after=2.0)
        self.assertTrue(survived, walk)
        survived, walk, _ = self.run_push(-400.0, 0.1, after=2.0)
        self.assertFalse(survived, walk)
        self.assertGreater(walk["t_fall"], 1.0)  # after the push


if __name__ == "__main__":
    unittest.main()
