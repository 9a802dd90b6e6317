"""python/biped_grid.py: the random held-out conditions and the interval of the share that walks.

    /usr/bin/python3 -m unittest tests/python/test_biped_grid.py
"""
import os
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
