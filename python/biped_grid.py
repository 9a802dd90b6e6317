#!/usr/bin/env python3
"""The biped's walking over a grid of starting postures and demanded velocities (docs/biped.md).

Runs `dyadic simulate` on walk_0.5.yaml (or the scenario given by --scenario) with the initial
posture and the demanded velocity of each grid point changed, and the controller keys given
(`key=value`), and prints per point the time to the fall (the run's duration if it did not fall)
and the foot strikes, then the mean. Two grids, so that what is tuned on one is measured on the
other:

  tuning    3 postures (the scenario's, knees 0.2 / ankles -0.25, hips 0.1 / ankles -0.2) x
            0.3, 0.5, 0.7, 0.9 m/s
  holdout   2 postures (knees 0.15 / ankles -0.2 / hips 0.08, knees 0.05 / ankles -0.1) x
            0.2, 0.4, 0.6, 0.8, 1.0 m/s
  random    --runs N conditions drawn with --seed S (neither grid's points): the demanded velocity
            uniform in [0.1, 1.1] m/s (--velocities LO HI), the knees uniform in [0.03, 0.2] rad, the ankles at minus the
            knee minus [0.03, 0.1], the hips in [0, 0.1] (both legs alike); the share that walks
            comes with its 95 % (Wilson) interval, so that two variants can be told apart from noise;
            with --schedule K the demand of each run changes K times instead: it holds the drawn
            velocity for the first 6 s, then every (duration - 6) / K s ramps linearly over 4 s
            (at most a third of that interval) to a new velocity drawn from the same range and holds
            it (a smooth change of the demand, as the issue asks: `velocity: [[t, v], ...]`)

  python3 python/biped_grid.py --grid holdout --duration 12 knee_flex=0 release_force=0
  python3 python/biped_grid.py --grid random --runs 60 --duration 30 --plant mujoco
  python3 python/biped_grid.py --grid random --runs 40 --duration 40 --schedule 3 --velocities -0.5 1.0
Writes the results as JSON with --json FILE. Runs two simulations at a time.
"""
import argparse
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
GRIDS = {
    'tuning': ([0.3, 0.5, 0.7, 0.9],
               [{}, {'knee_r': 0.2, 'knee_l': 0.2, 'ankle_r': -0.25, 'ankle_l': -0.25},
                {'hip_r': 0.1, 'hip_l': 0.1, 'ankle_r': -0.2, 'ankle_l': -0.2}]),
    'holdout': ([0.2, 0.4, 0.6, 0.8, 1.0],
                [{'knee_r': 0.15, 'knee_l': 0.15, 'ankle_r': -0.2, 'ankle_l': -0.2, 'hip_r': 0.08, 'hip_l': 0.08},
                 {'knee_r': 0.05, 'knee_l': 0.05, 'ankle_r': -0.1, 'ankle_l': -0.1}]),
}
def random_points(runs, seed, velocities=(0.1, 1.1)):
    """(velocity, posture) pairs drawn from the ranges of the docstring, reproducible by seed."""
    rng = random.Random(seed)
    points = []
    for _ in range(runs):
        v = round(rng.uniform(*velocities), 3)
        knee = round(rng.uniform(0.03, 0.2), 3)
        ankle = round(-knee - rng.uniform(0.03, 0.1), 3)
        hip = round(rng.uniform(0.0, 0.1), 3)
        points.append((v, {'knee_r': knee, 'knee_l': knee, 'ankle_r': ankle, 'ankle_l': ankle, 'hip_r': hip, 'hip_l': hip}))
    return points


SCHEDULE_HOLD = 6.0  # [s] the first demand holds this long
SCHEDULE_RAMP = 4.0  # [s] each change ramps over this long (at most a third of the interval)


def random_schedules(points, changes, duration, seed, velocities):
    """Per random point a piecewise-linear demand [[t, v], ...]: its drawn velocity until
    SCHEDULE_HOLD, then `changes` ramps to new velocities from the same range, reproducible by seed
    (a stream of its own, so that the points themselves are those of random_points)."""
    rng = random.Random(f'schedule {seed}')
    every = (duration - SCHEDULE_HOLD) / changes
    ramp = min(SCHEDULE_RAMP, every / 3.0)
    out = []
    for v0, _ in points:
        knots, v, t = [[0.0, v0]], v0, SCHEDULE_HOLD
        for _ in range(changes):
            nv = round(rng.uniform(*velocities), 3)
            knots += [[round(t, 3), v], [round(t + ramp, 3), nv]]
            v, t = nv, t + every
        out.append(knots)
    return out


def wilson(k, n, z=1.96):
    """The 95 % Wilson score interval of a proportion k / n."""
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, c - h), min(1.0, c + h))


DEFAULT_SCENARIO = os.path.join(ROOT, 'examples/biped/cases/walk_0.5.yaml')


def scenario_text(base, duration, velocity, posture, keys):
    path = base
    text = open(path).read()
    model = os.path.join(ROOT, 'examples/biped/biped.yaml')
    text = re.sub(r'^model: .*$', f'model: {model}', text, flags=re.M)
    text = re.sub(r'^duration: \S+', f'duration: {duration}', text, flags=re.M)
    text, n = re.subn(r'^  velocity: \S+', f'  velocity: {velocity}', text, flags=re.M)
    if n != 1:
        sys.exit(f'biped_grid: {path} has no "  velocity:" line to replace')
    for dof, value in posture.items():
        text, n = re.subn(rf'^  {re.escape(dof)}: [^ #\n]+', f'  {dof}: {value}', text, flags=re.M)
        if n != 1:
            sys.exit(f'biped_grid: {path} has no initial value of {dof} to replace')
    return with_controller_keys(text, keys, path)


def parse_keys(ap, raw):
    """The command line's key=value arguments as (key, value) pairs (ap.error on any other)."""
    keys = []
    for kv in raw:
        if '=' not in kv:
            ap.error(f'"{kv}" is not key=value')
        keys.append(tuple(kv.split('=', 1)))
    return keys


def with_controller_keys(text, keys, path):
    """The scenario text with each controller key set: replaced where the file has it, else added after
    the controller's velocity line."""
    for key, value in keys:
        text, n = re.subn(rf'^  {re.escape(key)}: .*$', f'  {key}: {value}', text, flags=re.M)
        if n == 0:
            text, n = re.subn(r'^(  velocity: .*)$', lambda m: f'{m.group(1)}\n  {key}: {value}', text, count=1, flags=re.M)
            if n != 1:
                sys.exit(f'{path}: no "  velocity:" line of a controller to add {key} after')
    return text


def run_point(dyadic, work, base, duration, plant, velocity, k, posture, keys):
    tag = f'{velocity}_{k}' if not isinstance(velocity, list) else f'schedule_{k}'
    case = os.path.join(work, tag + '.yaml')
    with open(case, 'w') as f:
        f.write(scenario_text(base, duration, velocity, posture, keys))
    out = os.path.join(work, tag)
    cmd = [dyadic, 'simulate', case, '--out', out, '--quiet'] + (['--plant', plant] if plant else [])
    p = subprocess.run(cmd, capture_output=True, text=True)
    try:
        summary = json.load(open(os.path.join(out, 'summary.json')))
    except (OSError, ValueError):
        sys.exit(f'biped_grid: {tag}: no summary.json ({p.stderr.strip()})')
    walk = summary.get('walk', {})
    end = summary['ended']['t'] if summary.get('ended') else summary['duration']
    t = walk['t_fall'] if walk.get('t_fall') is not None else end
    return {'velocity': velocity, 'posture': k, 'initial': posture, 't_fall_or_end': round(min(t, end), 2),
            'fell': bool(walk.get('fell')), 'steps': walk.get('steps'), 'mean_velocity': walk.get('mean_velocity')}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('keys', nargs='*', help='controller keys, key=value')
    ap.add_argument('--grid', choices=sorted(GRIDS) + ['random'], default='tuning')
    ap.add_argument('--scenario', default=DEFAULT_SCENARIO,
                    help='the biped scenario whose posture, velocity and controller keys are varied (default: walk_0.5.yaml)')
    ap.add_argument('--duration', type=float, default=12.0, help='[s] per run')
    ap.add_argument('--runs', type=int, default=40, help='--grid random: how many conditions')
    ap.add_argument('--seed', type=int, default=1, help='--grid random: the seed of the draws')
    ap.add_argument('--velocities', type=float, nargs=2, default=[0.1, 1.1], metavar=('LO', 'HI'),
                    help='--grid random: the range of the demanded velocity [m/s] (e.g. -0.5 -0.1 backwards)')
    ap.add_argument('--schedule', type=int, default=0, metavar='K',
                    help='--grid random: each run\'s demand changes K times (smooth ramps, see above)')
    ap.add_argument('--plant', choices=['native', 'mujoco'], help="the plant (default: the scenario's)")
    ap.add_argument('--dyadic', default=os.path.join(ROOT, 'build/apps/dyadic'))
    ap.add_argument('--json', help='write the results to this file')
    a = ap.parse_args()
    keys = parse_keys(ap, a.keys)
    if a.runs < 1:
        ap.error('--runs must be >= 1')
    if a.schedule < 0 or (a.schedule and a.grid != 'random'):
        ap.error('--schedule K needs --grid random and K >= 0')
    if a.schedule and a.duration <= SCHEDULE_HOLD:
        ap.error(f'--schedule needs a --duration above {SCHEDULE_HOLD} s')
    if a.grid == 'random':
        drawn = random_points(a.runs, a.seed, a.velocities)
        demands = random_schedules(drawn, a.schedule, a.duration, a.seed, a.velocities) if a.schedule else [v for v, _ in drawn]
        points = [(d, k, p) for k, (d, (_, p)) in enumerate(zip(demands, drawn))]
    else:
        velocities, postures = GRIDS[a.grid]
        points = [(v, k, p) for k, p in enumerate(postures) for v in velocities]
    with tempfile.TemporaryDirectory() as work, ThreadPoolExecutor(2) as ex:
        results = list(ex.map(lambda x: run_point(a.dyadic, work, a.scenario, a.duration, a.plant, *x, keys), points))
    drawn = f' ({a.runs} runs, seed {a.seed}{f", {a.schedule} changes of the demand" if a.schedule else ""})' if a.grid == 'random' else ''
    print(f'grid {a.grid}{drawn}, scenario '
          f'{os.path.relpath(a.scenario, ROOT)}, plant {a.plant or "of the scenario"}, {a.duration} s, keys {dict(keys) or "(defaults)"}')
    if a.grid == 'random':
        print('knee   ankle  hip   | ' + ('demanded velocities [m/s]         ' if a.schedule else 'velocity ') +
              '| time to the fall or the end [s] / strikes')
        for r in results:
            i = r['initial']
            v = r['velocity']
            demand = f'{v:8.3f}' if not isinstance(v, list) else ' -> '.join(f'{x:5.2f}' for x in [v[0][1]] + [k[1] for k in v[2::2]])
            print(f"{i['knee_r']:5.3f} {i['ankle_r']:6.3f} {i['hip_r']:5.3f} | {demand} | "
                  f"{r['t_fall_or_end']:5.1f}/{r['steps'] or 0:<3d}{' fell' if r['fell'] else ''}")
    else:
        print('posture | ' + ' '.join(f'{v:>9}' for v in velocities) + '   (time to the fall or the end [s] / strikes)')
        for k in range(len(postures)):
            row = [r for r in results if r['posture'] == k]
            print(f'{k:7d} | ' + ' '.join(f"{r['t_fall_or_end']:5.1f}/{r['steps'] or 0:<3d}" for r in row))
    falls = sorted(r['t_fall_or_end'] for r in results if r['fell'])
    median = lambda x: None if not x else round(x[len(x) // 2] if len(x) % 2 else 0.5 * (x[len(x) // 2 - 1] + x[len(x) // 2]), 2)
    all_runs = sorted(r['t_fall_or_end'] for r in results)
    no_step = sum(1 for r in results if not r['steps'])
    walked = len(results) - len(falls)
    lo, hi = wilson(walked, len(results))
    print(f'{walked} of {len(results)} runs did not fall (95 % interval {100 * lo:.0f}-{100 * hi:.0f} %); {no_step} took no step; '
          f'median time to the fall or the end {median(all_runs)} s (of the falls: {median(falls)} s); '
          f'mean strikes {sum(r["steps"] or 0 for r in results) / len(results):.1f}')
    if a.json:
        with open(a.json, 'w') as f:
            json.dump({'grid': a.grid, 'runs_drawn': a.runs if a.grid == 'random' else None, 'seed': a.seed if a.grid == 'random' else None, 'plant': a.plant, 'scenario': os.path.relpath(a.scenario, ROOT), 'duration': a.duration, 'keys': dict(keys), 'runs': results}, f, indent=1)


if __name__ == '__main__':
    main()
