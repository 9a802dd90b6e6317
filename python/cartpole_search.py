#!/usr/bin/python3
"""A seeded random search over the cart-pole controller's demand weights (docs/cartpole.md, "Weight search").

Log-normal steps around the best weight set so far over the values of docs/cartpole.md's weight
table (the shape, i.e. the breakpoints over h / l, stays): every candidate is written into a
scenario file (examples/cartpole/cases/nominal.yaml with `weights:` and `u_weight:`) and scored by
`dyadic robustness FILE --set tuning` on the TUNING set of conditions
(src/dyadic/report/cartpole_robustness.hpp), which the report's robustness table does not use.
Sample 1 is the default weights. The same seed gives the same output.

  python3 python/cartpole_search.py --samples 400 --seed 1 --json out/search.json --best out/best.yaml

then, out of sample: `build/apps/dyadic robustness out/best.yaml --set report --jobs 2`.
"""
import argparse
import json
import math
import os
import random
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The values of docs/cartpole.md's table, the defaults of CartpoleControllerOptions::default_laws().
DEFAULTS = {
    'cart_low': 1.2e-4,     # cart Xddot_1 (6.10) up to h/l = 0.5
    'cart_up': 2.2e-4,      # ... upright
    'rot': 8.2e-2,          # pole omegadot (6.11)
    'rot_dip': 2.0e-3,      # ... at the horizontal
    'tip_x': 6.2e-6,        # tip Xddot_21 (6.12)
    'tip_y_low': 7.2e-3,    # tip Xddot_22 (6.13) below the horizontal
    'tip_y_high': 2.1e-3,   # ... from h/l = 0.5
    'u': 1.6e-6,            # D0 of u
}


def g(v):
    return f'{v:.4g}'


def scenario_text(w):
    """The nominal scenario with the weights w (the shape of docs/cartpole.md)."""
    model = os.path.join(ROOT, 'examples', 'cartpole', 'cartpole.yaml')
    return f"""name: search
version: 1
model: {model}
duration: 20
sampling_period: 0.01
initial: {{x: 1.0, phi: -pi/2}}
measurement: {{dofs: [x, phi]}}
controller:
  type: cartpole_hierarchical
  delay: 1
  u_weight: {g(w['u'])}
  weights:
    cart: {{scale: 1, points: [[-1, {g(w['cart_low'])}], [0.5, {g(w['cart_low'])}], [1, {g(w['cart_up'])}]]}}
    rotation: {{scale: 1, points: [[-1, {g(w['rot'])}], [-0.2, {g(w['rot'])}], [0, {g(w['rot_dip'])}], [0.2, {g(w['rot'])}], [1, {g(w['rot'])}]]}}
    tip_x: {{scale: 1, points: [[0, {g(w['tip_x'])}]]}}
    tip_y: {{scale: 1, points: [[-1, {g(w['tip_y_low'])}], [0, {g(w['tip_y_low'])}], [0.5, {g(w['tip_y_high'])}], [1, {g(w['tip_y_high'])}]]}}
"""


def score(dyadic, work, w, i):
    path = os.path.join(work, f'candidate_{i}.yaml')
    with open(path, 'w') as f:
        f.write(scenario_text(w))
    r = subprocess.run([dyadic, 'robustness', path, '--set', 'tuning', '--jobs', '1'], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f'cartpole_search.py: dyadic robustness failed: {r.stderr.strip()}')
    return json.loads(r.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--samples', type=int, default=400)
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--sigma', type=float, default=0.3, help='log-normal step (std of the log of the factor)')
    ap.add_argument('--dyadic', default=os.path.join(ROOT, 'build/apps/dyadic'))
    ap.add_argument('--json', help='every sample: weights, score, runs')
    ap.add_argument('--best', help='write the best weight set as a scenario file')
    a = ap.parse_args()
    rng = random.Random(a.seed)
    best, best_score, samples = None, -math.inf, []
    t0 = time.monotonic()
    with tempfile.TemporaryDirectory() as work:
        for i in range(a.samples):
            if best is None:
                w = dict(DEFAULTS)
            else:  # a log-normal step around the best so far, rounded as the scenario file writes it
                w = {k: float(g(v * math.exp(a.sigma * rng.gauss(0.0, 1.0)))) for k, v in best.items()}
            r = score(a.dyadic, work, w, i)
            s = r['score']
            samples.append({'sample': i + 1, 'weights': w, 'score': s, 'runs': r['runs']})
            better = s > best_score
            if better:
                best, best_score = w, s
                if a.best:  # kept up to date, so that a search stopped early leaves its best
                    with open(a.best, 'w') as f:
                        f.write(f'# python/cartpole_search.py --seed {a.seed}: sample {i + 1}, score {s:.4f}\n')
                        f.write(scenario_text(best))
            fails = ' '.join(f"{x['kind'][0]}" for x in r['runs'] if x['kind'] != 'noise' and not x['success'])
            print(f"{i + 1}/{a.samples} score {s:.3f} / {r['max_score']:g}{' *' if better else '  '} "
                  f"(best {best_score:.3f}; {time.monotonic() - t0:.0f} s) failed: {fails or '-'}"
                  + (' | ' + ' '.join(f'{k}={g(v)}' for k, v in w.items()) if better else ''), flush=True)
    print('best: ' + ' '.join(f'{k}={g(v)}' for k, v in best.items()) + f' score {best_score:.4f}')
    if a.json:
        with open(a.json, 'w') as f:
            json.dump({'seed': a.seed, 'samples': a.samples, 'sigma': a.sigma, 'defaults': DEFAULTS,
                       'best': {'weights': best, 'score': best_score}, 'results': samples}, f, indent=1)


if __name__ == '__main__':
    main()
