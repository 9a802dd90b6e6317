#!/usr/bin/env python3
"""Push thresholds of a biped scenario by bisection (docs/biped.md, "Pushes").

Adds `disturbances: [{t: T, body: torso, impulse: [p, 0]}]` to the scenario (with --pulse D a
force pulse of the same p instead, `{force: [p / D, 0], duration: D}`: the pushes of `dyadic report
biped --compare` are pulses of 0.1 s at 5 s) and runs `dyadic simulate` for T + --after seconds
(at least to the pulse's end); a run survives if walk.fell is false. For each direction
(backward, p < 0, and forward, p > 0) it finds the threshold from below: pushes of --start,
2 --start, 4 --start ... until the first that falls, then halving between the last one survived
and it until the bracket is narrower than --tol. A walk is chaotic and the threshold is not
monotone (a larger push can be survived where a smaller one fell): the bracket is where the first
fall from below lies on this sequence of pushes, and every push tried is in the JSON.

  python3 python/biped_push.py examples/biped/cases/walk_0.5.yaml --t 3
  python3 python/biped_push.py examples/biped/cases/walk_0.5.yaml --t 5 --pulse 0.1   # as the report
  python3 python/biped_push.py examples/biped/cases/simbicon.yaml --t 10 --json out/push.json
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def disturbance(t, body, push, pulse):
    """The scenario's disturbances: block for a push of `push` N s at t, an impulse (pulse 0) or a
    force of push / pulse N for `pulse` s."""
    if pulse > 0:
        return f'\ndisturbances:\n  - {{t: {t}, body: {body}, force: [{push / pulse!r}, 0], duration: {pulse!r}}}\n'
    return f'\ndisturbances:\n  - {{t: {t}, body: {body}, impulse: [{push!r}, 0]}}\n'


def survives(dyadic, work, base_text, base_dir, t, after, impulse, body, pulse=0.0):
    text = re.sub(r'^duration: \S+', f'duration: {t + max(after, pulse)}', base_text, flags=re.M)
    text = re.sub(r'^model: (\S+)', lambda m: f'model: {os.path.join(base_dir, m.group(1))}', text, flags=re.M)
    text += disturbance(t, body, impulse, pulse)
    tag = f'push_{impulse:+.3f}'
    case = os.path.join(work, tag + '.yaml')
    with open(case, 'w') as f:
        f.write(text)
    out = os.path.join(work, tag)
    p = subprocess.run([dyadic, 'simulate', case, '--out', out, '--quiet'], capture_output=True, text=True)
    try:
        walk = json.load(open(os.path.join(out, 'summary.json')))['walk']
    except (OSError, ValueError, KeyError):
        sys.exit(f'biped_push: {tag}: no walk in summary.json ({p.stderr.strip()})')
    if walk['fell'] and walk['t_fall'] is not None and walk['t_fall'] < t:
        sys.exit(f'biped_push: the robot falls at {walk["t_fall"]} s, before the push at {t} s')
    return not walk['fell'], walk


def bisect(dyadic, work, base_text, base_dir, a, sign):
    """From below: pushes of --start, 2 --start, 4 --start ... until the first fall (or --max), then
    halving between the last one survived and the first that fell."""
    ok, bad, tried = 0.0, None, []
    p = a.start
    while p <= a.max + 1e-9:
        survived, _ = survives(dyadic, work, base_text, base_dir, a.t, a.after, sign * p, a.body, a.pulse)
        tried.append((sign * p, survived))
        print(f'  {sign * p:+8.2f} N s: {"survived" if survived else "fell"}', flush=True)
        if not survived:
            bad = p
            break
        ok, p = p, 2.0 * p
    if bad is None:
        return {'survived': sign * ok, 'fell': None, 'tried': tried}
    while bad - ok > a.tol:
        mid = 0.5 * (ok + bad)
        survived, _ = survives(dyadic, work, base_text, base_dir, a.t, a.after, sign * mid, a.body, a.pulse)
        tried.append((sign * mid, survived))
        print(f'  {sign * mid:+8.2f} N s: {"survived" if survived else "fell"}', flush=True)
        if survived:
            ok = mid
        else:
            bad = mid
    return {'survived': sign * ok, 'fell': sign * bad, 'tried': tried}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('scenario')
    ap.add_argument('--t', type=float, default=3.0, help='[s] the time of the push')
    ap.add_argument('--after', type=float, default=5.0, help='[s] how long the robot must stay up after it')
    ap.add_argument('--body', default='torso')
    ap.add_argument('--pulse', type=float, default=0.0, metavar='D',
                    help='[s] push with a force of p / D for D s instead of an impulse (the report: 0.1)')
    ap.add_argument('--start', type=float, default=10.0, help='[N s] the first push, doubled until one falls')
    ap.add_argument('--max', type=float, default=320.0, help='[N s] the largest push tried')
    ap.add_argument('--tol', type=float, default=2.0, help='[N s] the bracket width to stop at')
    ap.add_argument('--dyadic', default=os.path.join(ROOT, 'build/apps/dyadic'))
    ap.add_argument('--json', help='write the brackets to this file')
    a = ap.parse_args()
    if a.pulse < 0:
        ap.error('--pulse must be >= 0')
    base_text = open(a.scenario).read()
    base_dir = os.path.dirname(os.path.abspath(a.scenario))
    result = {'scenario': a.scenario, 't': a.t, 'after': a.after, 'body': a.body, 'pulse': a.pulse or None}
    with tempfile.TemporaryDirectory() as work:
        for name, sign in (('backward', -1.0), ('forward', 1.0)):
            print(f'{name}:', flush=True)
            r = bisect(a.dyadic, work, base_text, base_dir, a, sign)
            result[name] = r
            fell = 'none up to the maximum' if r['fell'] is None else f'{r["fell"]:+.1f}'
            print(f'{name}: survived {r["survived"]:+.1f} N s, fell {fell} N s', flush=True)
    if a.json:
        with open(a.json, 'w') as f:
            json.dump(result, f, indent=1)


if __name__ == '__main__':
    main()
