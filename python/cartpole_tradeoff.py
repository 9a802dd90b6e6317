#!/usr/bin/python3
"""Swing-up time against tolerated model error over weight sets of the weight search (docs/cartpole.md).

Takes the JSON of python/cartpole_search.py, picks weight sets over the range of its tuning-set
times (per 0.02 s of the mean time to upright from the hanging starts, the one with the most
model-error runs up; the Pareto front of these first), at most --points of them, and measures each out of sample with
`dyadic robustness FILE --set report` (one thread): time to upright from A and B, the model-error
threshold in the worst direction of the thesis (m1-m2+l+) and the smallest over the 8 sign
combinations. Writes a PNG and the points as JSON, and prints a Markdown table.

  python3 python/cartpole_tradeoff.py build/search/search.json --png docs/figures/cartpole_tradeoff.png --json out/tradeoff.json
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cartpole_search  # noqa: E402


def tuning_point(sample):
    hanging = [r for r in sample['runs'] if r['kind'] == 'hanging']
    if not all(r['success'] for r in hanging):
        return None
    t = sum(r['time_to_upright'] for r in hanging) / len(hanging)
    return t, sum(r['success'] for r in sample['runs'] if r['kind'] == 'error')


def pareto(samples, n):
    """Per bin of 0.02 s of the mean tuning time the sample with the most model-error successes
    (then the best score), the bins' Pareto front first, filled up to n with the others in time order."""
    pts = [(tuning_point(s), s) for s in samples]
    pts = [(p, s) for p, s in pts if p is not None]
    bins = {}
    for p, s in pts:
        k = int(p[0] / 0.02)
        if k not in bins or (p[1], s['score']) > (bins[k][0][1], bins[k][1]['score']):
            bins[k] = (p, s)
    chosen = sorted(bins.values(), key=lambda x: x[0])
    front = [(p, s) for p, s in chosen if not any(q[0] <= p[0] and q[1] >= p[1] and q != p for q, _ in chosen)]
    rest = [x for x in chosen if x not in front]
    out = front[:n] + rest[:max(0, n - len(front))]
    return sorted(out, key=lambda x: x[0])


def measure(dyadic, work, w, i):
    path = os.path.join(work, f'set_{i}.yaml')
    with open(path, 'w') as f:
        f.write(cartpole_search.scenario_text(w))
    r = subprocess.run([dyadic, 'robustness', path, '--set', 'report', '--jobs', '1'], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f'cartpole_tradeoff.py: dyadic robustness failed: {r.stderr.strip()}')
    j = json.loads(r.stdout)
    out = {}
    for s, v in j['starts'].items():
        out[s] = {'time_to_upright': v['nominal']['time_to_upright'] if v['nominal']['success'] else None,
                  'worst_direction': next(e['threshold'] for e in v['errors'] if e['signs'] == 'm1-m2+l+'),
                  'min_error': v['min_error'], 'min_error_signs': v['min_error_signs'],
                  'period': v['period']['threshold'], 'noise_success': v['noise']['success_rate']}
    out['random_success'] = j['random']['success_rate']
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('search', help='the --json of python/cartpole_search.py')
    ap.add_argument('--points', type=int, default=8)
    ap.add_argument('--dyadic', default=os.path.join(cartpole_search.ROOT, 'build/apps/dyadic'))
    ap.add_argument('--png', required=True)
    ap.add_argument('--json')
    a = ap.parse_args()
    with open(a.search) as f:
        search = json.load(f)
    chosen = pareto(search['results'], a.points)
    default = search['results'][0]
    if all(s['sample'] != 1 for _, s in chosen):
        chosen.append((tuning_point(default), default))
    points = []
    with tempfile.TemporaryDirectory() as work:
        for i, (p, s) in enumerate(chosen):
            m = measure(a.dyadic, work, s['weights'], i)
            points.append({'sample': s['sample'], 'weights': s['weights'], 'tuning_score': s['score'],
                           'tuning_mean_time': p[0], 'tuning_error_successes': p[1], 'report': m})
            print(f"sample {s['sample']}: tuning {p[0]:.3f} s, {p[1]} error runs up; report A {m['A']['time_to_upright']} s "
                  f"worst direction {m['A']['worst_direction']:.4g} min {m['A']['min_error']:.4g}", flush=True)
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.6))
    for key, label, marker in (('worst_direction', 'worst direction of the thesis m1-m2+l+', 'o'),
                               ('min_error', 'smallest over the 8 sign combinations', 's')):
        xs, ys = [], []
        for q in points:
            for s in ('A', 'B'):
                if q['report'][s]['time_to_upright'] is not None:
                    xs.append(q['report'][s]['time_to_upright']), ys.append(q['report'][s][key])
        ax.plot(xs, ys, marker, label=label, alpha=0.8)
    for q in points:
        if q['sample'] == 1 and q['report']['A']['time_to_upright'] is not None:
            ax.annotate('defaults', (q['report']['A']['time_to_upright'], q['report']['A']['worst_direction']),
                        textcoords='offset points', xytext=(6, 4), fontsize='small')
    ax.axhline(0.9, color='0.4', linestyle=':', label='item 4: 0.9')
    ax.axvline(1.35, color='0.4', linestyle='--', label='item 4: 1.35 s')
    ax.set_xlabel('time to upright from A and B [s] (report set)')
    ax.set_ylabel('tolerated model error e (threshold)')
    ax.set_title('Weight sets of the search: swing-up time vs tolerated model error', fontsize='medium')
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize='small')
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(a.png)), exist_ok=True)
    fig.savefig(a.png, dpi=120)
    if a.json:
        with open(a.json, 'w') as f:
            json.dump(points, f, indent=1)
    print('| sample | tuning score | time A / B [s] | worst direction A / B | min over signs A / B | period A / B [s] | '
          'noise success A / B | random starts |')
    print('|---|---|---|---|---|---|---|---|')
    for q in sorted(points, key=lambda q: q['sample']):
        r = q['report']
        f2 = lambda k, d=4: ' / '.join('—' if r[s][k] is None else f'{r[s][k]:.{d}g}' for s in ('A', 'B'))
        print(f"| {q['sample']} | {q['tuning_score']:.2f} | {f2('time_to_upright', 3)} | {f2('worst_direction')} | "
              f"{f2('min_error')} | {f2('period')} | {f2('noise_success', 2)} | {r['random_success']:.2f} |")


if __name__ == '__main__':
    main()
