#!/usr/bin/python3
"""The biped's walking with a robot that differs from the controller's model, or noisy sensors.

Runs `dyadic simulate` on walk_0.5.yaml (or --scenario) N times. With --mass A every body's mass and
inertia of the *robot* (the plant's model) is multiplied by its own 1 + u, u uniform in [-A, A]
(drawn from --seed), while the controller keeps the nominal model (the scenario key
`controller_model`); with --uniform E every body by 1 + E (one run per value). With --noise S every
measured joint angle gets noise of standard deviation S [rad] and its rate 10 S [rad/s], the
measurement seed of run k being --seed + k. A run walks when it does not fall and takes at least 5
strikes (docs/biped.md). Prints one line per run and the count; --json writes every run.

  python3 python/biped_model_error.py --mass 0.2 --runs 40            # per-body robot masses +-20 %
  python3 python/biped_model_error.py --uniform -0.1 -0.05 0 0.05 0.1  # all masses x (1 + e)
  python3 python/biped_model_error.py --noise 0.01 --runs 30           # joint noise, 30 seeds
"""
import argparse
import concurrent.futures
import json
import os
import random
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from biped_grid import parse_keys, wilson, with_controller_keys  # noqa: E402

MASS = re.compile(r'mass:\s*([-+0-9.eE]+),\s*inertia:\s*([-+0-9.eE]+)')


def scaled_model(text, factors):
    """The model file's text with body k's mass and inertia times factors[k] (bodies in file order)."""
    it = iter(factors)

    def scale(m):
        f = next(it)
        return 'mass: %r, inertia: %r' % (float(m.group(1)) * f, float(m.group(2)) * f)
    return MASS.sub(scale, text)


def scenario_text(base_path, robot_model, nominal_model, duration, noise, seed, keys):
    text = open(base_path).read()
    if robot_model:
        text = re.sub(r'^model: .*$', 'model: %s\ncontroller_model: %s' % (robot_model, nominal_model), text, count=1, flags=re.M)
    else:
        text = re.sub(r'^model: .*$', 'model: %s' % nominal_model, text, count=1, flags=re.M)
    text = re.sub(r'^duration: .*$', 'duration: %g' % duration, text, count=1, flags=re.M)
    if noise > 0:
        dofs = re.search(r'^  dofs: \[([^\]]*)\]', text, flags=re.M)
        if not dofs:
            raise SystemExit('%s: no measurement dofs list to add the noise to' % base_path)
        names = [d.strip() for d in dofs.group(1).split(',')]
        block = '  noise: {%s}\n  seed: %d\n' % (', '.join('%s: {q: %g, qdot: %g}' % (d, noise, 10 * noise) for d in names), seed)
        text = text[:dofs.end()] + '\n' + block.rstrip('\n') + text[dofs.end():]
    return with_controller_keys(text, keys, base_path)


def run(dyadic, work, tag, text):
    case = os.path.join(work, tag + '.yaml')
    with open(case, 'w') as f:
        f.write(text)
    out = os.path.join(work, tag)
    subprocess.run([dyadic, 'simulate', case, '--out', out, '--quiet'], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    w = json.load(open(os.path.join(out, 'summary.json')))['walk']
    return {'tag': tag, 'fell': w['fell'], 't_fall': w.get('t_fall'), 'steps': w['steps'],
            'mean_velocity': w.get('mean_velocity'), 'walks': (not w['fell']) and w['steps'] >= 5}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('keys', nargs='*', help='controller keys, key=value')
    ap.add_argument('--scenario', default=os.path.join(ROOT, 'examples/biped/cases/walk_0.5.yaml'))
    ap.add_argument('--mass', type=float, default=0.0, help='per-body robot mass error amplitude A (uniform in [-A, A])')
    ap.add_argument('--uniform', type=float, nargs='+', help='robot masses x (1 + e) for each e (one run each)')
    ap.add_argument('--noise', type=float, default=0.0, help='[rad] sigma on every measured joint angle (10 sigma on its rate)')
    ap.add_argument('--runs', type=int, default=20)
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--duration', type=float, default=30.0, help='[s] per run')
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--dyadic', default=os.path.join(ROOT, 'build/apps/dyadic'))
    ap.add_argument('--json', help='write the results to this file')
    a = ap.parse_args()
    keys = parse_keys(ap, a.keys)
    base = os.path.abspath(a.scenario)
    m = re.search(r'^model: (.*)$', open(base).read(), flags=re.M)
    nominal = os.path.normpath(os.path.join(os.path.dirname(base), m.group(1).strip()))
    model_text = open(nominal).read()
    n_bodies = len(MASS.findall(model_text))
    work = tempfile.mkdtemp(prefix='dyadic_model_error_')
    rng = random.Random(a.seed)
    jobs = []
    cases = [('e%+.3f' % e, [1.0 + e] * n_bodies) for e in a.uniform] if a.uniform else \
        [('run%02d' % k, [1.0 + rng.uniform(-a.mass, a.mass) for _ in range(n_bodies)] if a.mass > 0 else None)
         for k in range(a.runs)]
    for k, (tag, factors) in enumerate(cases):
        robot = None
        if factors:
            robot = os.path.join(work, tag + '_robot.yaml')
            with open(robot, 'w') as f:
                f.write(scaled_model(model_text, factors))
        jobs.append((tag, scenario_text(base, robot, nominal, a.duration, a.noise, a.seed + k, keys)))
    with concurrent.futures.ThreadPoolExecutor(max(1, a.jobs)) as ex:
        results = list(ex.map(lambda j: run(a.dyadic, work, *j), jobs))
    for r in results:
        print('%-8s %s' % (r['tag'], 'walks, %d strikes' % r['steps'] if r['walks'] else
                           ('falls at %.2f s' % r['t_fall'] if r['fell'] else 'up, %d strikes' % r['steps'])))
    k, n = sum(r['walks'] for r in results), len(results)
    lo, hi = wilson(k, n)
    print('%d of %d runs walk (95 %% interval %.0f-%.0f %%)' % (k, n, 100 * lo, 100 * hi))
    if a.json:
        with open(a.json, 'w') as f:
            json.dump({'mass': a.mass, 'uniform': a.uniform, 'noise': a.noise, 'seed': a.seed, 'keys': a.keys,
                       'runs': results, 'walks': k}, f, indent=1)


if __name__ == '__main__':
    main()
