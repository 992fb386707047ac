#!/usr/bin/env python3
"""Accuracy of integration settings on the Corail, measured on its analyses (README, Performance).

Each setting is run N times with rtol and atol scaled by factors spread over 0.9..1.1 (a
perturbation that should not matter); its analyses are compared with the mean of four BDF runs
at rtol 0.9..1.1e-7, atol 1e-8 (the reference):
- band power: the PSD (psd.csv) summed over 0.5-10 Hz times the frequency step, per analysis
  channel; per run the worst relative difference over the channels;
- W_z (lateral and vertical) and N_MV at the floor points (comfort.csv): worst relative
  difference over points and runs;
- (Y/Q)_2m of every wheel (safety.csv): worst absolute difference.

Usage: corail_ensemble.py ENGINE WORKDIR SETTING...   with SETTING = integrator:rtol:atol:runs,
e.g. `corail_ensemble.py target/release/engine /tmp/ens bdf:1e-5:1e-6:4 gen-alpha:1e-3:1e-4:11`.
Runs two at a time (the wall times of `summary.json` are therefore not the benchmark figures;
those are measured one run at a time). Needs only the Python 3 standard library.
"""
import concurrent.futures as cf
import csv
import json
import os
import statistics
import subprocess
import sys

MODEL = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'models', 'corail.yaml')


def run(engine, out, integrator, rtol, atol):
    if not os.path.exists(os.path.join(out, 'comfort.csv')):
        subprocess.run([engine, 'run', MODEL, '--integrator', integrator, '--rtol', repr(rtol),
                        '--atol', repr(atol), '--out', out],
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    return metrics(out)


def metrics(out):
    rows = list(csv.reader(open(os.path.join(out, 'psd.csv'))))
    head, data = rows[0], [[float(x) for x in r] for r in rows[1:]]
    df = data[1][0] - data[0][0]
    band = {head[j]: sum(r[j] for r in data if 0.5 <= r[0] <= 10.0) * df for j in range(1, len(head))}
    comfort = {}
    for r in csv.DictReader(open(os.path.join(out, 'comfort.csv'))):
        comfort[r['point'] + ' Wz lateral'] = float(r['Wz lateral'])
        comfort[r['point'] + ' Wz vertical'] = float(r['Wz vertical'])
        comfort[r['point'] + ' N_MV'] = float(r['N_MV'])
    safety = {}
    for r in csv.DictReader(open(os.path.join(out, 'safety.csv'))):
        safety[r['axle'] + ' left'] = float(r['(Y/Q)_2m left'])
        safety[r['axle'] + ' right'] = float(r['(Y/Q)_2m right'])
    steps = json.load(open(os.path.join(out, 'summary.json')))['steps']
    return band, comfort, safety, steps


def ensemble(engine, workdir, integrator, rtol, atol, n):
    factors = [0.9 + 0.2 * k / (n - 1) for k in range(n)] if n > 1 else [1.0]
    def one(f):
        out = os.path.join(workdir, f'{integrator}_{rtol:g}_{atol:g}_{f:.4f}')
        return run(engine, out, integrator, rtol * f, atol * f)
    with cf.ThreadPoolExecutor(2) as ex:
        return list(ex.map(one, factors))


def mean(dicts):
    return {k: statistics.mean(d[k] for d in dicts) for k in dicts[0]}


def main():
    engine, workdir, settings = sys.argv[1], sys.argv[2], sys.argv[3:]
    os.makedirs(workdir, exist_ok=True)
    ref = ensemble(engine, workdir, 'bdf', 1e-7, 1e-8, 4)
    rb, rc, rs = mean([r[0] for r in ref]), mean([r[1] for r in ref]), mean([r[2] for r in ref])

    def compare(runs):
        band = [max(abs(b[k] / rb[k] - 1) for k in rb) for b, _, _, _ in runs]
        wz = max(abs(c[k] / rc[k] - 1) for _, c, _, _ in runs for k in rc if 'Wz' in k)
        nmv = max(abs(c[k] / rc[k] - 1) for _, c, _, _ in runs for k in rc if 'N_MV' in k)
        yq = max(abs(s[k] - rs[k]) for _, _, s, _ in runs for k in rs)
        return band, wz, nmv, yq

    band, *_ = compare(ref)
    print(f'reference (bdf 1e-7, 4 runs): band power spread {100 * max(band):.3f} %')
    print('| setting | runs | steps (median) | band power: median / worst run | W_z worst | N_MV worst | (Y/Q)_2m worst |')
    print('|---|---|---|---|---|---|---|')
    for spec in settings:
        integrator, rtol, atol, n = spec.split(':')
        runs = ensemble(engine, workdir, integrator, float(rtol), float(atol), int(n))
        band, wz, nmv, yq = compare(runs)
        steps = statistics.median(r[3] for r in runs)
        print(f'| {integrator} rtol {rtol}, atol {atol} | {n} | {steps:.0f} | '
              f'{100 * statistics.median(band):.1f} % / {100 * max(band):.1f} % | '
              f'{100 * wz:.2f} % | {100 * nmv:.2f} % | {yq:.4f} |')


if __name__ == '__main__':
    main()
