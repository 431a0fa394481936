#!/usr/bin/env python3
# Writes a copy of a simulated single-station dataset with gross errors, for
# the cost figures of docs/adjustment.md "Many captures":
#   scripts/inject-gross-errors.py IN.json OUT.json points|shift|swap
# points: 1 % of the points moved by 5-30 px (seeded); shift: captures 2, 7
# and 11 shifted by 3 px in x; swap: the joint readings of captures 3 and 9
# swapped. OUT must not be IN.
import json, random, sys, math, copy
KINDS = ('points', 'shift', 'swap')
if len(sys.argv) != 4 or sys.argv[3] not in KINDS:
    sys.exit('usage: inject-gross-errors.py IN.json OUT.json ' + '|'.join(KINDS))
src, out, kind = sys.argv[1], sys.argv[2], sys.argv[3]
if out == src:
    sys.exit('inject-gross-errors.py: the output would overwrite the input ' + src)
try:
    d = json.load(open(src))
    caps = d['stations'][0]['captures']
except (OSError, ValueError, KeyError, IndexError, TypeError) as e:
    sys.exit('inject-gross-errors.py: ' + src + ': expected a dataset with stations[0].captures (' + str(e) + ')')
if kind != 'points' and len(caps) < 12:
    sys.exit('inject-gross-errors.py: ' + src + ': ' + kind + ' needs at least 12 captures in stations[0], found ' + str(len(caps)))
rng = random.Random(7)
if kind == 'points':          # 1 % of the points moved 5-30 px
    for c in caps:
        for p in c['points']:
            if rng.random() < 0.01:
                a = rng.uniform(0, 2 * math.pi); r = rng.uniform(5, 30)
                p[1] += r * math.cos(a); p[2] += r * math.sin(a)
elif kind == 'shift':         # three captures shifted by 3 px
    for j in (2, 7, 11):
        for p in caps[j]['points']:
            p[1] += 3.0
elif kind == 'swap':          # two captures' joint readings swapped
    caps[3]['joints'], caps[9]['joints'] = caps[9]['joints'], caps[3]['joints']
json.dump(d, open(out, 'w'))
