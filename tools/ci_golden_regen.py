#!/usr/bin/env python3
"""Checks a new run of suites/ci.toml at --scale 0.05 against tests/golden/ci-scale-0.05.json and
regenerates the golden only if every earlier row kept its statistic, dof, p-value, samples,
outcome and passed flag (only Holm thresholds may move when rows join the run) and the verdict.

    CI=true target/release/hatbox run suites/ci.toml --scale 0.05 --out /tmp/ci-new
    python3 tools/ci_golden_regen.py        # check only
    python3 tools/ci_golden_regen.py write "WHAT JOINED"  # check, then write the golden
"""
import json, sys
old = json.load(open('tests/golden/ci-scale-0.05.json'))
new = json.load(open('/tmp/ci-new/results.json'))
rows = {r['id']: r for r in new['checks']}
keys = ['statistic', 'dof', 'p_value', 'samples', 'outcome', 'passed']
def close(a, b):
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return a == b or abs(a - b) <= 1e-9 * max(abs(a), abs(b))
    return a == b
bad = []
moved = 0
for g in old['rows']:
    r = rows.get(g['id'])
    if r is None:
        bad.append(g['id'] + ': missing'); continue
    for k in keys:
        if not close(r.get(k), g.get(k)):
            bad.append(f"{g['id']} {k}: {r.get(k)} vs golden {g.get(k)}")
    if not close(r.get('threshold'), g.get('threshold')):
        moved += 1
print(f"{len(old['rows'])} earlier rows; {len(bad)} differences in statistic/dof/p_value/samples/outcome/passed; thresholds moved on {moved}")
print("verdict", new['verdict'], "golden", old['verdict'])
for b in bad[:20]: print(b)
if bad or new['verdict'] != old['verdict']:
    sys.exit(1)
# The golden's shape: every non-timing row, these keys, in run order.
shape = ['id', 'statistic', 'dof', 'p_value', 'threshold', 'samples', 'outcome', 'passed']
kept = [r for r in new['checks'] if r['kind'] != 'timing']
old_ids = {g['id'] for g in old['rows']}
# Sanity: the old golden holds exactly the non-timing rows of its run.
added = [r['id'] for r in kept if r['id'] not in old_ids]
print(f"new golden: {len(kept)} rows, {len(added)} of them new:", sorted({a.split('/')[0] for a in added}))
if len(sys.argv) > 1 and sys.argv[1] == 'write':
    why = sys.argv[2] if len(sys.argv) > 2 else "new checks"
    note = ("suites/ci.toml at --scale 0.05 (timing rows left out: they are measurements). Regenerated when "
            f"{why} ({len(added)} rows) joined the run: their rows join the run's Holm family, so thresholds moved "
            f"({moved} of the {len(old['rows'])} earlier rows); every statistic, dof, p-value, sample count, outcome and "
            f"passed flag of the {len(old['rows'])} earlier rows was checked unchanged (tools/ci_golden_regen.py, 1e-9 "
            "relative), and the verdict. tests/ci_suite.rs compares every run with it.")
    out = {'note': note, 'verdict': new['verdict'], 'rows': [{k: r.get(k) for k in shape} for r in kept]}
    with open('tests/golden/ci-scale-0.05.json', 'w') as f:
        json.dump(out, f, indent=1)
        f.write('\n')
    print('written')
