"""python/cartpole_search.py: the same seed gives the same output (docs/cartpole.md, "Weight search").

    DYADIC_EXE=build/apps/dyadic /usr/bin/python3 -m unittest tests/python/test_cartpole_search.py
"""
import json
import os
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "python", "cartpole_search.py")
DYADIC = os.environ.get("DYADIC_EXE", os.path.join(ROOT, "build", "apps", "dyadic"))


def search(work, seed, name):
    path = os.path.join(work, name)
    r = subprocess.run(["/usr/bin/python3", SCRIPT, "--samples", "2", "--seed", str(seed), "--dyadic", DYADIC,
                        "--json", path, "--best", path + ".yaml"], capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(r.stderr)
    with open(path) as f:
        return json.load(f), r.stdout


class CartpoleSearch(unittest.TestCase):
    def test_same_seed_same_output(self):
        with tempfile.TemporaryDirectory() as work:
            a, out_a = search(work, 5, "a.json")
            b, out_b = search(work, 5, "b.json")
            c, _ = search(work, 6, "c.json")
        self.assertEqual(a, b)
        # The progress lines differ only in the elapsed seconds.
        strip = lambda s: [line.split("; ")[0] + line.split(" s)")[-1] for line in s.splitlines()]
        self.assertEqual(strip(out_a), strip(out_b))
        self.assertEqual(len(a["results"]), 2)
        first, second = a["results"]
        self.assertEqual(first["weights"], a["defaults"])  # sample 1: the controller's defaults
        self.assertNotEqual(second["weights"], first["weights"])  # sample 2: a step around the best
        self.assertNotEqual(c["results"][1]["weights"], second["weights"])  # another seed, another step
        self.assertEqual(len(first["runs"]), 37)  # the tuning set (cartpole_robustness.hpp)
        self.assertEqual(a["best"]["score"], max(first["score"], second["score"]))
        self.assertGreater(first["score"], 0)


if __name__ == "__main__":
    unittest.main()
