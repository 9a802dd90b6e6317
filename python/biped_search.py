#!/usr/bin/env python3
"""A seeded random search over the biped controller's own options (docs/biped.md, "Tuning").

Samples `--samples` combinations of the keys below (uniform in each range, the defaults first),
scores each on the `search` grid of biped_grid.py (2 postures x 0.6, 0.8, 1.0 m/s) as the mean of
min(time to the fall, duration) / duration, and prints the best. Nothing here is measured on the
grids the report uses for generality (`tuning` and `holdout` of biped_grid.py, other postures):
run those on the winner afterwards.

  python3 python/biped_search.py --samples 40 --seed 1 --json out/search.json
"""
import argparse
import json
import os
import random
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import biped_grid  # noqa: E402

# key: (low, high, default) -- the options of ours (docs/scenario-format.md), none of the thesis'
# constants.
KEYS = {
    'lead': (0.5, 1.0, 0.8),
    'step_height': (0.08, 0.16, 0.14),
    'knee_flex': (0.5, 1.0, 0.8),
    'release_force': (2.0, 10.0, 5.0),
    'friction_margin': (0.6, 0.95, 0.8),
    'balance_gain': (2.0, 8.0, 5.0),
    'foot_level_k': (1.0, 30.0, 1.0),
}
VELOCITIES = [0.6, 0.8, 1.0]
POSTURES = biped_grid.GRIDS['tuning'][1][:2]


def score(dyadic, work, duration, keys):
    points = [(v, k, p) for k, p in enumerate(POSTURES) for v in VELOCITIES]
    with ThreadPoolExecutor(2) as ex:
        runs = list(ex.map(lambda x: biped_grid.run_point(dyadic, work, biped_grid.DEFAULT_SCENARIO, duration, *x, keys),
                           points))
    return sum(min(r['t_fall_or_end'], duration) / duration for r in runs) / len(runs), runs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--samples', type=int, default=40)
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--duration', type=float, default=12.0)
    ap.add_argument('--dyadic', default=os.path.join(biped_grid.ROOT, 'build/apps/dyadic'))
    ap.add_argument('--json')
    a = ap.parse_args()
    rng = random.Random(a.seed)
    results = []
    with tempfile.TemporaryDirectory() as work:
        for i in range(a.samples):
            combo = {k: (d if i == 0 else round(rng.uniform(lo, hi), 3)) for k, (lo, hi, d) in KEYS.items()}
            s, runs = score(a.dyadic, work, a.duration, list(combo.items()))
            results.append({'score': round(s, 4), 'keys': combo, 'runs': runs})
            best = max(results, key=lambda r: r['score'])
            print(f"{i + 1}/{a.samples} score {s:.3f} (best {best['score']:.3f}) " +
                  ' '.join(f'{k}={v}' for k, v in combo.items()) + ' | ' +
                  ' '.join(f"{r['t_fall_or_end']:.1f}" for r in runs), flush=True)
    best = max(results, key=lambda r: r['score'])
    print('best:', ' '.join(f'{k}={v}' for k, v in best['keys'].items()), f"score {best['score']}")
    if a.json:
        with open(a.json, 'w') as f:
            json.dump({'seed': a.seed, 'samples': a.samples, 'duration': a.duration, 'velocities': VELOCITIES,
                       'postures': POSTURES, 'results': results}, f, indent=1)


if __name__ == '__main__':
    main()
