"""Means, standard errors and paired differences of the ensemble of scripts/converged-defaults.sh
(d1: defaults, d0: old defaults, r: reference; docs/performance.md)."""
import json, glob, os, sys, statistics as st, re
d = sys.argv[1]  # the folder of scripts/converged-defaults.sh
rows = {}
for f in sorted(glob.glob(d + '/out_*/summary.json')):
    name = f.split('/')[-2][4:]
    cfg, seed = name.rsplit('_s', 1)
    j = json.load(open(f))
    t = open(d + f'/time_{name}.txt').read().split()
    cpu = sum(float(x) for x in t) if t else float('nan')
    fin = j['final']
    rows.setdefault(cfg, {})[int(seed)] = (fin['nu'], j.get('steps') or j.get('run', {}).get('steps'), cpu, j.get('solver', {}).get('sweeps_mean') if isinstance(j.get('solver'), dict) else None, j['status'])
for cfg, r in rows.items():
    nus = [v[0] for v in r.values()]
    cpus = [v[2] for v in r.values()]
    se = st.stdev(nus) / len(nus) ** 0.5 if len(nus) > 1 else float('nan')
    print(f"{cfg}: n={len(nus)} nu={st.mean(nus):.4f} sd={st.stdev(nus) if len(nus)>1 else 0:.4f} se={se:.4f} cpu_mean={st.mean(cpus):.1f}s statuses={set(v[4] for v in r.values())}")
cfgs = list(rows)
for a in cfgs:
    for b in cfgs:
        if a < b:
            common = sorted(set(rows[a]) & set(rows[b]))
            if len(common) > 1:
                dif = [rows[a][s][0] - rows[b][s][0] for s in common]
                print(f"  {a}-{b}: n={len(common)} mean diff={st.mean(dif):+.4f} se={st.stdev(dif)/len(dif)**0.5:.4f}")
