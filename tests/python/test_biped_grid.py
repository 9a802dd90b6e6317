"""python/biped_grid.py: the random held-out conditions and the interval of the share that walks.

    /usr/bin/python3 -m unittest tests/python/test_biped_grid.py
"""
import os
import subprocess
import sys
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))  # the scripts under test
import biped_grid as grid  # noqa: E402


class RandomPoints(unittest.TestCase):
    def test_same_seed_same_points_other_seed_other_points(self):
        self.assertEqual(grid.random_points(20, 3), grid.random_points(20, 3))
        self.assertNotEqual(grid.random_points(20, 3), grid.random_points(20, 4))

    def test_points_lie_in_the_documented_ranges_and_are_not_the_grids(self):
        fixed = {v for v in grid.GRIDS["tuning"][0] + grid.GRIDS["holdout"][0]}
        for v, p in grid.random_points(200, 1):
            self.assertTrue(0.1 <= v <= 1.1)
            self.assertTrue(0.03 <= p["knee_r"] <= 0.2)
            self.assertTrue(-p["knee_r"] - 0.1 - 1e-3 <= p["ankle_r"] <= -p["knee_r"] - 0.03 + 1e-3)
            self.assertTrue(0.0 <= p["hip_r"] <= 0.1)
            self.assertEqual((p["knee_r"], p["ankle_r"], p["hip_r"]), (p["knee_l"], p["ankle_l"], p["hip_l"]))
        self.assertLess(sum(v in fixed for v, _ in grid.random_points(200, 1)), 5)


class RandomSchedules(unittest.TestCase):
    def test_each_run_holds_its_drawn_velocity_then_ramps_to_new_ones(self):
        points = grid.random_points(30, 2, (-0.5, 1.0))
        schedules = grid.random_schedules(points, 3, 40.0, 2, (-0.5, 1.0))
        self.assertEqual(schedules, grid.random_schedules(points, 3, 40.0, 2, (-0.5, 1.0)))
        self.assertNotEqual(schedules, grid.random_schedules(points, 3, 40.0, 3, (-0.5, 1.0)))
        self.assertEqual(points, grid.random_points(30, 2, (-0.5, 1.0)))  # the points are not disturbed
        every = (40.0 - grid.SCHEDULE_HOLD) / 3
        for (v0, _), knots in zip(points, schedules):
            self.assertEqual(len(knots), 1 + 2 * 3)
            self.assertEqual(knots[0], [0.0, v0])
            self.assertEqual(knots[1], [grid.SCHEDULE_HOLD, v0])
            times = [t for t, _ in knots]
            self.assertEqual(times, sorted(times))
            for k in range(3):
                start, end = knots[1 + 2 * k], knots[2 + 2 * k]
                self.assertAlmostEqual(end[0] - start[0], min(grid.SCHEDULE_RAMP, every / 3), places=2)  # a smooth ramp
                self.assertAlmostEqual(start[0], grid.SCHEDULE_HOLD + k * every, places=2)
                self.assertTrue(-0.5 <= end[1] <= 1.0)
                self.assertEqual(start[1], knots[2 * k][1])  # holds the last demand until the next ramp
            self.assertLess(times[-1], 40.0)

    def test_schedule_needs_the_random_grid(self):
        p = subprocess.run([sys.executable, os.path.join(ROOT, "python/biped_grid.py"), "--grid", "tuning", "--schedule", "2"],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 2)
        self.assertIn("--schedule K needs --grid random", p.stderr)


class Wilson(unittest.TestCase):
    def test_bounds_are_the_roots_of_the_score_equation(self):
        # Wilson's bounds are the p0 with (k/n - p0)^2 = z^2 p0 (1 - p0) / n (z = 1.96).
        for k, n in [(34, 40), (9, 10), (1, 12), (50, 60)]:
            for p0 in grid.wilson(k, n):
                self.assertAlmostEqual((k / n - p0) ** 2, 1.96 ** 2 * p0 * (1 - p0) / n, places=12)
        self.assertEqual(grid.wilson(0, 10)[0], 0.0)
        self.assertEqual(grid.wilson(10, 10)[1], 1.0)
        self.assertLess(grid.wilson(10, 10)[0], 1.0)  # all walked: still not certain

    def test_narrows_with_more_runs(self):
        w = lambda k, n: grid.wilson(k, n)[1] - grid.wilson(k, n)[0]
        self.assertLess(w(85, 100), w(17, 20))


if __name__ == "__main__":
    unittest.main()
