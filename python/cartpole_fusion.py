#!/usr/bin/env python3
"""Case 8's sensor fusion over noise seeds (docs/cartpole.md, "Case 8 over 20 seeds").

Runs examples/cartpole/cases/case8.yaml (start B, the noise (6.17)) for each noise seed with the
fusion p of (6.6) replaced by each variant — p = 1 (no fusion, case 7's), p = 0.4 on all (case 8's),
0.4 on the positions only, 0.4 on the rates only — and prints per variant the seeds that keep the
pole within +-10 deg of upright for >= 99 % of the last 5 s, the median and worst fraction in the
band and the median and worst rms angle from upright over the last 5 s.

  /usr/bin/python3 python/cartpole_fusion.py --seeds 20 --json out/fusion.json
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VARIANTS = {'p = 1': '1', 'p = 0.4': '0.4', 'positions 0.4, rates 1': '{q: 0.4, qdot: 1}',
            'positions 1, rates 0.4': '{q: 1, qdot: 0.4}'}


def last_five_seconds(path, duration):
    rows = list(csv.reader(open(path)))
    t_col, phi_col = rows[0].index('t'), rows[0].index('q.phi')
    # The pole's angle from upright (phi = pi/2), wrapped to (-pi, pi].
    return [abs(math.remainder(float(r[phi_col]) - math.pi / 2, 2 * math.pi)) for r in rows[1:]
            if float(r[t_col]) >= duration - 5.0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--seeds', type=int, default=20)
    ap.add_argument('--dyadic', default=os.path.join(ROOT, 'build/apps/dyadic'))
    ap.add_argument('--json', help='write every run\'s numbers to this file')
    a = ap.parse_args()
    base = open(os.path.join(ROOT, 'examples/cartpole/cases/case8.yaml')).read()
    base = re.sub(r'^model: .*', f'model: {os.path.join(ROOT, "examples/cartpole/cartpole.yaml")}', base, flags=re.M)
    duration = float(re.search(r'^duration: (\S+)', base, flags=re.M).group(1))
    result = {}
    with tempfile.TemporaryDirectory() as work:
        for name, p in VARIANTS.items():
            runs = []
            for seed in range(1, a.seeds + 1):
                text = re.sub(r'^  seed: .*', f'  seed: {seed}', base, flags=re.M)
                text, n = re.subn(r'^  fusion: .*', f'  fusion: {p}', text, flags=re.M)
                if n != 1:
                    sys.exit('cartpole_fusion: case8.yaml has no "  fusion:" line to replace')
                case, out = os.path.join(work, 'case.yaml'), os.path.join(work, f'out_{seed}')
                open(case, 'w').write(text)
                r = subprocess.run([a.dyadic, 'simulate', case, '--out', out, '--quiet'], capture_output=True, text=True)
                if r.returncode != 0:
                    sys.exit(f'cartpole_fusion: {name}, seed {seed}: {r.stderr.strip()}')
                angles = last_five_seconds(os.path.join(out, 'timeseries.csv'), duration)
                band = sum(x < math.radians(10) for x in angles) / len(angles)
                rms = math.degrees(math.sqrt(sum(x * x for x in angles) / len(angles)))
                runs.append({'seed': seed, 'in_band': band, 'rms_deg': rms})
            bands = sorted(r['in_band'] for r in runs)
            rmss = sorted(r['rms_deg'] for r in runs)
            kept = sum(b >= 0.99 for b in bands)
            print(f'{name:24s} >= 99 % in band: {kept}/{len(runs)}  in band median {100 * bands[len(bands) // 2]:.0f} %, '
                  f'worst {100 * bands[0]:.0f} %  rms median {rmss[len(rmss) // 2]:.1f} deg, worst {rmss[-1]:.1f} deg', flush=True)
            result[name] = {'fusion': p, 'kept': kept, 'runs': runs}
    if a.json:
        with open(a.json, 'w') as f:
            json.dump(result, f, indent=1)


if __name__ == '__main__':
    main()
