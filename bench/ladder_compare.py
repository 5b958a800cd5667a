#!/usr/bin/env python3
"""Compares a speed-ladder ranking (rank ... --ladder ... --json) with a reference one, e.g.
the adaptive per-decision budget against the fixed one (docs/mcts.md, "Per-decision
budgets"): the share of K spent, separated pairs of the reference that the other run
reverses, and areas outside the reference's 95 % CI. Groups are the ladder order split
where separated_from_next is true. Usage: ladder_compare.py REFERENCE.json OTHER.json"""
import json, sys
def load(p):
    d = json.load(open(p))
    l = d['ladder']
    groups, cur = [], []
    for name, sep in zip(l['order'], l['separated_from_next'] + [True]):
        cur.append(name)
        if sep: groups.append(cur); cur = []
    auc = {c['name']: (c['auc'], c['auc_ci95']) for c in l['candidates']}
    return groups, auc, d['planning']['fraction_of_fixed']
def gidx(groups):
    return {n: i for i, g in enumerate(groups) for n in g}
fixed, cand = sys.argv[1], sys.argv[2]
fg, fa, _ = load(fixed); cg, ca, frac = load(cand)
fi, ci = gidx(fg), gidx(cg)
rev = [(a, b) for a in fi for b in fi if fi[a] < fi[b] and ci.get(b, 99) < ci.get(a, 99)]
out = [n for n in ca if n in fa and not (fa[n][1][0] - 1e-9 <= ca[n][0] <= fa[n][1][1] + 1e-9)]
fmt = lambda gs, a: ' > '.join('{' + ', '.join(f'{n} {a[n][0]:.3f}' for n in g) + '}' for g in gs)
print(f"share of K {frac:.3f}; reversed separated pairs: {rev or 'none'}; areas outside the reference CI: {out or 'none'}")
print('  reference: ' + fmt(fg, fa))
print('  other    : ' + fmt(cg, ca))
