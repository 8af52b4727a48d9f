#!/usr/bin/env python3
"""Variants of sweep.py's generated problems that exercise one task template each (twenty-fifth session).

Each takes sweep.py's problems FIRST, FIRST+1, ... in turn, rewrites one part of the specification
and keeps the first COUNT that have such a part; every problem gets stop_at_first and a budget of
150,000 iterations (no time limit that counts), so iterations to the first solution can be compared
exactly between two builds (docs/benchmarks.md, "Nested templates").

    variants.py delayed OUT FIRST COUNT       a patrol G[0,X] F[0,Y] R becomes G[0,X] F[c,Y] R,
                                              c = 0.2, 0.4 or 0.6 of Y (delayed recurrence)
    variants.py stay-end OUT FIRST COUNT      of two or more parts, the reach F[a,b] R with the latest
                                              a becomes F[a,b] G(R) (reach and stay to the end)
    variants.py nested-reach OUT FIRST COUNT  one reach F[a,b] R becomes F[a1,b1] F[a2,b2] R with
                                              a1 + a2 = a, b1 + b2 = b (nested reach)
    variants.py until-seq OUT FIRST COUNT     of two reaches F[a1,b1] R1, F[a2,b2] R2, the specification
                                              becomes !R2 U[0,b1] (R1 & F[0,X] R2), X = max(b2 - a1, 10)
                                              (key, then door: an until whose goal is a sequence)
    variants.py until-seq3 OUT FIRST COUNT    of three reaches, !R2 U[0,b1] (R1 & F[0,X](R2 & F[0,Y] R3)),
                                              X as above, Y = max(b3 - a2, 10) (a longer sequence)
    variants.py sequence OUT FIRST COUNT      of two reaches, F[a1,b1](R1 & F[0,X] R2) with X as above
                                              replaces both (a sequence whose windows overlap)
    variants.py until-f OUT FIRST COUNT       a precedence (!D) U[0,X] (K) becomes (!D) U[0,X1] F[0,X-X1](K),
                                              X1 = 0.3-0.8 of X (an until whose goal is a reach)
    variants.py nested-or OUT FIRST COUNT     an either-or of two reaches F[a,b](R1) | F[c,d](R2) becomes
                                              F[a1,b1] F[a2,b2](R1 | R2), [a,b] split as in nested-reach
    variants.py response OUT FIRST COUNT      G[0,H](T -> F[0,4] R2) is added, T a disc of radius 0.8 at 0.4 of the
                                              way from the start to the first reach's region R1, R2 the
                                              second reach's region (a trigger to keep out of)
    variants.py response-easy OUT FIRST COUNT the same T, but G[0,H](T -> F[0,30] R1): R1 the region the
                                              robot is heading for anyway (a trigger that costs nothing)
    variants.py response-end OUT FIRST COUNT  the same T, but G[0,H](T -> F R2): R2 some time before the end
    variants.py half-plane OUT FIRST COUNT    one reach F[a,b](R) becomes F[a,b](x >= cx - r) (or x <=, y >=,
                                              y <=: towards the workspace edge nearest R's centre):
                                              a goal written as a half-plane (not for map workspaces)
    variants.py disc-stay OUT FIRST COUNT     after the first reach of a disc dist((x,y),c) <= r, a
                                              stay-within G[b+1,b+6](dist((x,y),c) <= r+1) is added
                                              (a timed stay-within of a disc)

    variants.py g-chain OUT FIRST COUNT       every G[a,b] becomes G[a1,b1] G[a2,b2], [a,b] split as in
                                              nested-reach, and every G( becomes G G( (a chain of G, the same
                                              formula in continuous time: stay-withins, keep-outs, patrols,
                                              reach-and-stays)
    variants.py end OUT FIRST COUNT           one reach F[a,b](R) becomes G F(R): end in R, after every
                                              other goal (a patrol to the end)
    variants.py settle OUT FIRST COUNT        one reach F[a,b](R) becomes F G(R): settle in R (end in R,
                                              after every other goal)
    variants.py patrol-end OUT FIRST COUNT    a patrol G[0,X] F[0,Y] R becomes G F[0,Y] R: visits at most Y
                                              apart until the end, and the end in R

Problem I is written to OUT/vI.json, with its maps.
"""

import argparse
import json
import os
import random
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweep  # noqa: E402

NUM = r"([0-9.e+-]+)"


def reaches(chunks):
    """(index, match) of the parts that are plain reaches F[a,b](R)."""
    out = []
    for k, c in enumerate(chunks):
        m = re.match(r"^F\[" + NUM + "," + NUM + r"\]\((.*)\)$", c)
        if m and " G[" not in c and "|" not in c and "F[" not in m.group(3) and "U" not in c and "->" not in c:
            out.append((k, m))
    return out


def delayed(p, i):
    m = re.search(r"G\[0," + NUM + r"\] F\[0," + NUM + r"\]", p["spec"])
    if not m:
        return None
    c = round(float(m.group(2)) * random.Random(i).choice([0.2, 0.4, 0.6]), 2)
    return p["spec"].replace(m.group(0), f"G[0,{m.group(1)}] F[{c},{m.group(2)}]", 1)


def stay_end(p, i):
    chunks = re.split(r" & (?=F\[)", p["spec"])
    rs = reaches(chunks)
    if len(chunks) < 2 or not rs:
        return None
    k, m = max(rs, key=lambda km: (float(km[1].group(1)), km[0]))
    chunks[k] = f"F[{m.group(1)},{m.group(2)}] G({m.group(3)})"
    return " & ".join(chunks)


def nested_reach(p, i):
    chunks = re.split(r" & (?=F\[)", p["spec"])
    rs = reaches(chunks)
    if not rs:
        return None
    R = random.Random(i)
    k, m = R.choice(rs)
    a, b = float(m.group(1)), float(m.group(2))
    a1 = round(a * R.uniform(0, 1), 3)
    b1 = round(R.uniform(0.2, 0.8) * (b - a) + a1, 3) if b > a else a1
    a2, b2 = round(a - a1, 3), round(b - b1, 3)
    if b2 < a2:
        return None
    chunks[k] = f"F[{a1},{b1}] F[{a2},{b2}]({m.group(3)})"
    return " & ".join(chunks)


def until_seq(p, i):
    rs = reaches(re.split(r" & (?=F\[)", p["spec"]))
    if len(rs) < 2:
        return None
    (_, m1), (_, m2) = rs[0], rs[1]
    a1, b1, b2 = float(m1.group(1)), float(m1.group(2)), float(m2.group(2))
    x = max(b2 - a1, 10.0)
    return f"(!({m2.group(3)})) U[0,{b1:.3g}] (({m1.group(3)}) & F[0,{x:.3g}]({m2.group(3)}))"


def sequence(p, i):
    chunks = re.split(r" & (?=F\[)", p["spec"])
    rs = reaches(chunks)
    if len(rs) < 2:
        return None
    (k1, m1), (k2, m2) = rs[0], rs[1]
    a1, b1, b2 = float(m1.group(1)), float(m1.group(2)), float(m2.group(2))
    x = max(b2 - a1, 10.0)
    chunks[k1] = f"F[{a1:.3g},{b1:.3g}](({m1.group(3)}) & F[0,{x:.3g}]({m2.group(3)}))"
    del chunks[k2]
    return " & ".join(chunks)


def until_seq3(p, i):
    rs = reaches(re.split(r" & (?=F\[)", p["spec"]))
    if len(rs) < 3:
        return None
    (_, m1), (_, m2), (_, m3) = rs[0], rs[1], rs[2]
    a1, b1, a2, b2, b3 = (float(m1.group(1)), float(m1.group(2)), float(m2.group(1)), float(m2.group(2)),
                          float(m3.group(2)))
    x, y = max(b2 - a1, 10.0), max(b3 - a2, 10.0)
    return (f"(!({m2.group(3)})) U[0,{b1:.3g}] (({m1.group(3)}) & "
            f"F[0,{x:.3g}](({m2.group(3)}) & F[0,{y:.3g}]({m3.group(3)})))")


def until_f(p, i):
    m = re.search(r"U\[0," + NUM + r"\] \(", p["spec"])
    if not m:
        return None
    x = float(m.group(1))
    x1 = round(x * random.Random(i).uniform(0.3, 0.8), 3)
    # The until's right operand: from the "(" after U[...] to its matching ")".
    start = m.end() - 1
    depth = 0
    for k in range(start, len(p["spec"])):
        depth += {"(": 1, ")": -1}.get(p["spec"][k], 0)
        if depth == 0:
            break
    operand = p["spec"][start:k + 1]
    return p["spec"][:m.start()] + f"U[0,{x1:.6g}] F[0,{x - x1:.6g}]{operand}" + p["spec"][k + 1:]


def split_window(a, b, R):
    """a = a1 + a2, b = b1 + b2 with a1 <= b1, a2 <= b2 (None if it fails)."""
    a1 = round(a * R.uniform(0, 1), 3)
    b1 = round(R.uniform(0.2, 0.8) * (b - a) + a1, 3) if b > a else a1
    a2, b2 = max(0.0, round(a - a1, 3)), round(b - b1, 3)  # max: no "-0.0"
    return None if b2 < a2 else (a1, b1, a2, b2)


def nested_or(p, i):
    m = re.search(r"\(F\[" + NUM + "," + NUM + r"\]\((.*?)\) \| F\[" + NUM + "," + NUM + r"\]\((.*?)\)\)( &|$)",
                  p["spec"])
    if not m:
        return None
    w = split_window(float(m.group(1)), float(m.group(2)), random.Random(i))
    if w is None:
        return None
    return (p["spec"][:m.start()] + f"F[{w[0]},{w[1]}] F[{w[2]},{w[3]}](({m.group(3)}) | ({m.group(6)}))" +
            m.group(7) + p["spec"][m.end():])


def centre(region):
    """The centre of a region as sweep.py writes it (disc, square or box), or None."""
    v = [float(x) for x in re.findall(r"-?[0-9]+\.?[0-9]*(?:e[+-]?[0-9]+)?", region)]
    if region.startswith("(x >=") or region.startswith("x >="):
        return ((v[0] + v[1]) / 2, (v[2] + v[3]) / 2) if len(v) >= 4 else None
    return (v[0], v[1]) if len(v) >= 2 else None


def response(p, i, easy=False, to_end=False):
    rs = reaches(re.split(r" & (?=F\[)", p["spec"]))
    if len(rs) < 2:
        return None
    c = centre(rs[0][1].group(3))
    if c is None:
        return None
    x0, y0 = p["start"][0], p["start"][1]
    t = (x0 + 0.4 * (c[0] - x0), y0 + 0.4 * (c[1] - y0))
    if (t[0] - x0) ** 2 + (t[1] - y0) ** 2 < 1.5 ** 2:  # the start would be in (or next to) T
        return None
    h = max(float(m.group(2)) for _, m in rs)
    then = f"F[0,30]({rs[0][1].group(3)})" if easy else f"F[0,4]({rs[1][1].group(3)})"
    if to_end:
        then = f"F({rs[1][1].group(3)})"
    return p["spec"] + f" & G[0,{h:.3g}](dist((x,y),({t[0]:.3g},{t[1]:.3g})) <= 0.8 -> {then})"


def half_plane(p, i):
    ws = p["workspace"]
    if "x" not in ws:
        return None
    chunks = re.split(r" & (?=F\[)", p["spec"])
    rs = reaches(chunks)
    if not rs:
        return None
    k, m = random.Random(i).choice(rs)
    c = centre(m.group(3))
    if c is None:
        return None
    (x0, x1), (y0, y1) = ws["x"], ws["y"]
    r = 0.8
    side = min([(x1 - c[0], f"x >= {c[0] - r:.3g}"), (c[0] - x0, f"x <= {c[0] + r:.3g}"),
                (y1 - c[1], f"y >= {c[1] - r:.3g}"), (c[1] - y0, f"y <= {c[1] + r:.3g}")])[1]
    chunks[k] = f"F[{m.group(1)},{m.group(2)}]({side})"
    return " & ".join(chunks)


def disc_stay(p, i):
    chunks = re.split(r" & (?=F\[)", p["spec"])
    for k, m in reaches(chunks):
        d = re.match(r"^dist\(\(x,y\),\(" + NUM + "," + NUM + r"\)\) <= " + NUM + "$", m.group(3))
        if d:
            b, r = float(m.group(2)), float(d.group(3))
            chunks.insert(k + 1, f"G[{b + 1:.3g},{b + 6:.3g}](dist((x,y),({d.group(1)},{d.group(2)})) <= {r + 1:.3g})")
            return " & ".join(chunks)
    return None


def g_chain(p, i):
    if "G" not in p["spec"]:
        return None
    R = random.Random(i)

    def split(m):
        w = split_window(float(m.group(1)), float(m.group(2)), R)
        return m.group(0) if w is None else f"G[{w[0]},{w[1]}] G[{w[2]},{w[3]}]"

    spec = re.sub(r"G\[" + NUM + "," + NUM + r"\]", split, p["spec"])
    return re.sub(r"\bG\(", "G G(", spec)


def to_the_end(p, i, ops):
    """One reach F[a,b](R), the same for every `ops`, becomes `ops`(R): G F (end) or F G (settle)."""
    chunks = re.split(r" & (?=F\[)", p["spec"])
    rs = reaches(chunks)
    if not rs:
        return None
    k, m = random.Random(i).choice(rs)
    chunks[k] = f"{ops}({m.group(3)})"
    return " & ".join(chunks)


def patrol_end(p, i):
    m = re.search(r"G\[0," + NUM + r"\] F\[0," + NUM + r"\]", p["spec"])
    if not m:
        return None
    return p["spec"].replace(m.group(0), f"G F[0,{m.group(2)}]", 1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("kind", choices=["delayed", "stay-end", "nested-reach", "until-seq", "until-seq3", "sequence",
                                         "until-f", "nested-or", "response", "response-easy", "response-end", "half-plane",
                                         "disc-stay", "g-chain", "end", "settle", "patrol-end"])
    ap.add_argument("out")
    ap.add_argument("first", type=int)
    ap.add_argument("count", type=int)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rewrite = {"delayed": delayed, "stay-end": stay_end, "nested-reach": nested_reach, "until-seq": until_seq,
               "until-seq3": until_seq3, "sequence": sequence,
               "until-f": until_f, "nested-or": nested_or,
               "response": response, "response-easy": lambda p, i: response(p, i, True),
               "response-end": lambda p, i: response(p, i, to_end=True),
               "half-plane": half_plane, "disc-stay": disc_stay, "g-chain": g_chain,
               "end": lambda p, i: to_the_end(p, i, "G F"), "settle": lambda p, i: to_the_end(p, i, "F G"),
               "patrol-end": patrol_end}[a.kind]
    n, i = 0, a.first
    while n < a.count and i < a.first + 100 * max(a.count, 1):
        p = sweep.make(i, a.out, False)
        spec = rewrite(p, i) if p is not None else None
        if spec is not None:
            p["spec"], p["name"] = spec, f"{a.kind}-{i}"
            p["planner"] = {"stop_at_first": True, "max_iterations": 150000, "time_limit": 600}
            with open(os.path.join(a.out, f"v{i}.json"), "w") as fh:
                json.dump(p, fh, indent=1)
            n += 1
        i += 1
    print(f"{n} problems in {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
