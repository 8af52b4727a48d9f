#!/usr/bin/env python3
"""Generated problems: random workspaces, maps, robots and specification shapes, planned by lgsst-plan.

The generator behind the sweeps in docs/benchmarks.md (eighteenth session onwards): problem number I
is always the same problem (its own random stream, seeded from I). A problem has a 5-30 m workspace
with 0-10 boxes, discs and polygons, or (one in five) a ROS map_server PGM map; one of the four robot
models; and a conjunction of 1-4 parts drawn from reach, either-or, reach-and-stay, until, patrol,
keep-out, timed keep-out, stay-within, implication and speed bounds, with goals written in the four
spellings of a disc or square the fragment reads. With --nested (twenty-fifth session) the
specification is instead a conjunction of 1-3 random formula trees of depth 1-3 over F, G, U (with
bounded, unbounded, [a,inf] and [a,a] windows), !, &, | and ->, whose leaves are discs, boxes,
half-planes, speed bounds and the constants; the robots are the four models on a 6-20 m workspace
with 0-4 boxes and discs. Problem I of one generator is unrelated to problem I of the other.

    sweep.py generate OUT FIRST COUNT [--det] [--nested]      write OUT/pI.json (and the maps they load)
    sweep.py check PLAN OUT FIRST COUNT [--det] [--nested] [--validate V] [--stl-eval E]
        plan each problem with its own planner block and report anomalies: a crash, a hang, an exit
        status that disagrees with "satisfied", a run well over its time limit, a robustness or cost
        that is not a number as FORMATS.md writes them, a result that V
        (e.g. ../shared/tools/validate.py) rejects, a robustness that lgsst-stl-eval E does not
        reproduce from the result's samples, and with --det (max_iterations instead of a time limit)
        a second run whose result differs
    sweep.py first PLAN OUT FIRST COUNT [--nested] [--time-limit 2] [--seeds 1,2] [--algorithm lg-sst-stl]
        one CSV line per problem: the first-solution time per seed ("-" = not satisfied), tagged g
        when a guided job of the portfolio won and u when its unguided job did
        (docs/bench/turn-room-nineteenth.csv was made with this at 2 s, seeds 1,2, problems 5000-5199)

Exit status of check: 0 no anomaly, 1 some anomaly (each printed), 2 usage.
"""

import argparse
import json
import math
import os
import random
import subprocess
import sys
import time


def f(v):
    return f"{v:.3g}"


def make(i, out, det=False):
    """Problem number i, or None when its draws leave no free start or no part; maps go into `out`."""
    R = random.Random(1000003 * i + 17)
    W, H = R.uniform(5, 30), R.uniform(5, 25)
    model = R.choice(["ackermann", "ackermann", "unicycle", "second-order-car", "double-integrator",
                      "double-integrator"])
    rad = R.choice([0, 0, 0.1, 0.25])
    robot = {"model": model, "radius": rad}
    if model in ("ackermann", "second-order-car"):
        robot["wheelbase"] = R.choice([0.3, 0.4, 0.8])
        robot["speed"] = R.choice([[0, 1.5], [0, 1], [-0.5, 2]])
        robot["steering"] = R.choice([[-0.5, 0.5], [-0.3, 0.6]])
    if model == "unicycle":
        robot["speed"] = R.choice([[0, 1.5], [0.2, 1]])
        robot["turn_rate"] = [-1, 1]
    if model == "double-integrator":
        robot["velocity"] = R.choice([[-1, 1], [-1.5, 1.5], [-0.5, 1]])
        robot["acceleration"] = R.choice([[-1, 1], [-2, 2]])
    if model == "second-order-car":
        robot["acceleration"] = [-1, 1]
        robot["steering_rate"] = [-1, 1]

    obstacles = []
    usemap = R.random() < 0.2
    for _ in range(R.randint(0, 10)):
        k = R.choice(["box", "circle", "polygon"])
        cx, cy = R.uniform(0, W), R.uniform(0, H)
        s = R.uniform(0.2, min(W, H) / 6)
        if k == "box":
            obstacles.append({"type": "box", "min": [cx, cy], "max": [cx + s, cy + R.uniform(0.2, s * 2)]})
        elif k == "circle":
            obstacles.append({"type": "circle", "center": [cx, cy], "radius": s / 2})
        else:
            n = R.randint(3, 6)
            pts = [[cx + s * math.cos(2 * math.pi * j / n + R.uniform(-.3, .3)) * R.uniform(.5, 1),
                    cy + s * math.sin(2 * math.pi * j / n + R.uniform(-.3, .3)) * R.uniform(.5, 1)]
                   for j in range(n)]
            obstacles.append({"type": "polygon", "points": pts})

    ws = {}
    if usemap:
        res = R.choice([0.05, 0.1, 0.2])
        w, h = int(W / res), int(H / res)
        img = bytearray([254] * (w * h))
        for _ in range(R.randint(0, 8)):
            x0, y0 = R.randrange(w), R.randrange(h)
            bw, bh = R.randint(1, max(1, w // 8)), R.randint(1, max(1, h // 8))
            v = R.choice([0, 0, 100, 205])  # occupied, occupied, between the thresholds, free-ish
            for yy in range(y0, min(h, y0 + bh)):
                for xx in range(x0, min(w, x0 + bw)):
                    img[yy * w + xx] = v
        name = f"map{i}"
        with open(os.path.join(out, f"{name}.pgm"), "wb") as fh:
            fh.write(f"P5\n{w} {h}\n255\n".encode())
            fh.write(bytes(img))
        ox, oy = R.choice([(0, 0), (-2.5, 1.0)])
        with open(os.path.join(out, f"{name}.yaml"), "w") as fh:
            fh.write(f"image: {name}.pgm\nresolution: {res}\norigin: [{ox}, {oy}, 0.0]\nnegate: 0\n"
                     "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
        ws["map"] = f"{name}.yaml"
        x0, x1, y0, y1 = ox, ox + w * res, oy, oy + h * res
        obstacles = [] if R.random() < 0.6 else obstacles[:2]

        def pix_free(px, py):
            # Only fully free pixels (254) around the point count; row 0 of the image is the top.
            cx, cy = int((px - ox) / res), int((py - oy) / res)
            r = int(rad / res) + 2
            for yy in range(cy - r, cy + r + 1):
                for xx in range(cx - r, cx + r + 1):
                    if not (0 <= xx < w and 0 <= yy < h):
                        return False
                    if img[(h - 1 - yy) * w + xx] != 254:
                        return False
            return True
    else:
        ws["x"], ws["y"] = [0, W], [0, H]
        x0, x1, y0, y1 = 0, W, 0, H

        def pix_free(px, py):
            return True
    if obstacles:
        ws["obstacles"] = obstacles

    def free(px, py, m=0.0):
        # Conservative (polygons by their bounding boxes): starts and goals keep off every shape.
        if not (x0 + rad + m < px < x1 - rad - m and y0 + rad + m < py < y1 - rad - m):
            return False
        if not pix_free(px, py):
            return False
        for o in obstacles:
            if o["type"] == "box":
                dx = max(o["min"][0] - px, 0, px - o["max"][0])
                dy = max(o["min"][1] - py, 0, py - o["max"][1])
                if math.hypot(dx, dy) <= rad + m:
                    return False
            elif o["type"] == "circle":
                if math.hypot(px - o["center"][0], py - o["center"][1]) <= o["radius"] + rad + m:
                    return False
            else:
                xs = [p[0] for p in o["points"]]
                ys = [p[1] for p in o["points"]]
                if min(xs) - rad - m <= px <= max(xs) + rad + m and min(ys) - rad - m <= py <= max(ys) + rad + m:
                    return False
        return True

    def pt(m=0.3):
        for _ in range(2000):
            p = (R.uniform(x0, x1), R.uniform(y0, y1))
            if free(*p, m):
                return p
        return None

    s = pt(0.2)
    if s is None:
        return None
    start = [s[0], s[1]]
    if model in ("ackermann", "unicycle"):
        start.append(R.uniform(-4, 4))
    if model == "second-order-car":
        start += [R.uniform(-3, 3), 0.0, 0.0]
    if model == "double-integrator":
        start += [0.0, 0.0]
    vmax = 1.2

    def reach_time(p):  # a rough time to get there from the start
        return math.hypot(p[0] - s[0], p[1] - s[1]) / vmax * 1.5 + 2

    def circ(p, r):
        return f"dist((x,y),({f(p[0])},{f(p[1])})) <= {f(r)}"

    def boxpred(p, r):
        return f"(x >= {f(p[0]-r)} & x <= {f(p[0]+r)} & y >= {f(p[1]-r)} & y <= {f(p[1]+r)})"

    def region(p, r):
        return R.choice([circ(p, r), boxpred(p, r),
                         f"sqrt((x - {f(p[0])})*(x - {f(p[0])}) + (y - {f(p[1])})*(y - {f(p[1])})) <= {f(r)}",
                         f"max(abs(x - {f(p[0])}), abs(y - {f(p[1])})) <= {f(r)}"])

    parts = []
    t = 0.0
    for _ in range(R.randint(1, 4)):
        shape = R.choice(["reach", "reach", "reach", "or", "stay", "until", "patrol", "keepout", "timedkeep",
                          "within", "imp", "speed"])
        g = pt(0.4)
        if g is None:
            continue
        r = R.uniform(0.3, 0.8)
        a = R.uniform(0, t + 3)
        b = a + reach_time(g) + R.uniform(2, 15)
        if shape == "reach":
            parts.append(f"F[{f(a)},{f(b)}]({region(g, r)})")
            t = max(t, a)
        elif shape == "or":
            g2 = pt(0.4) or g
            parts.append(f"(F[{f(a)},{f(b)}]({region(g, r)}) | F[{f(a)},{f(b + 5)}]({region(g2, r)}))")
        elif shape == "stay":
            parts.append(f"F[{f(a)},{f(b)}] G[0,{f(R.uniform(0.5, 4))}]({region(g, r + 0.3)})")
        elif shape == "until":
            d = pt(0.4) or g
            parts.append(f"(!({region(d, r)}) U[0,{f(b + 10)}] ({region(g, r)}))")
        elif shape == "patrol":
            parts.append(f"G[0,{f(R.uniform(3, 15))}] F[0,{f(reach_time(g) * 2 + 10)}]({region(g, r + 0.5)})")
        elif shape == "keepout":
            parts.append(f"G(!({region(g, R.uniform(0.3, 1.5))}))")
        elif shape == "timedkeep":
            parts.append(f"G[{f(R.uniform(0, 5))},{f(R.uniform(5, 20))}](!({region(g, R.uniform(0.3, 1.5))}))")
        elif shape == "within":
            parts.append(f"G(x >= {f(x0 + 0.1)} & y <= {f(y1 - 0.05)})")
        elif shape == "imp":
            parts.append(f"(F[0,{f(b)}]({region(g, r)}) -> F[0,{f(b + 5)}]({region(g, r * 2)}))")
        elif shape == "speed":
            if model == "double-integrator":
                parts.append(f"G(abs(vx) <= {f(R.uniform(0.3, 1))})")
            elif model == "second-order-car":
                parts.append(f"G(v <= {f(R.uniform(0.5, 1.5))})")
            else:
                parts.append(f"F[{f(a)},{f(b)}]({region(g, r)})")
    if not parts:
        return None
    planner = {"algorithm": R.choice(["lg-sst-stl", "lg-sst-stl", "sst-stl"]), "seed": R.randint(0, 99),
               "time_limit": R.choice([1.0, 2.0, 3.0])}
    if R.random() < 0.3:
        planner["stop_at_first"] = True
    if det:
        planner["max_iterations"] = R.choice([5000, 20000])
        planner["time_limit"] = 120
    return {"name": f"sweep-{i}", "workspace": ws, "robot": robot, "start": start, "spec": " & ".join(parts),
            "planner": planner}


def make_nested(i, out, det=False):
    """Problem number i of the nested generator: formula trees of any shape, or None (no free start)."""
    R = random.Random(7919 * i + 5)  # its own stream: problem i is not sweep-i
    W, H = R.uniform(6, 20), R.uniform(6, 16)
    model = R.choice(["ackermann", "unicycle", "double-integrator", "second-order-car", "ackermann"])
    rad = R.choice([0, 0, 0.15])
    robot = {"model": model, "radius": rad}
    if model in ("ackermann", "second-order-car"):
        robot["wheelbase"] = 0.4; robot["speed"] = [0, 1.5]; robot["steering"] = [-0.5, 0.5]
    if model == "unicycle":
        robot["speed"] = [0, 1.5]; robot["turn_rate"] = [-1, 1]
    if model == "double-integrator":
        robot["velocity"] = [-1, 1]; robot["acceleration"] = [-1, 1]
    if model == "second-order-car":
        robot["acceleration"] = [-1, 1]; robot["steering_rate"] = [-1, 1]
    obs = []
    for _ in range(R.randint(0, 4)):
        cx, cy, s = R.uniform(0, W), R.uniform(0, H), R.uniform(0.3, 2)
        if R.random() < 0.5:
            obs.append({"type": "box", "min": [cx, cy], "max": [cx + s, cy + s]})
        else:
            obs.append({"type": "circle", "center": [cx, cy], "radius": s / 2})
    def free(px, py, m):
        if not (rad + m < px < W - rad - m and rad + m < py < H - rad - m): return False
        for o in obs:
            if o["type"] == "box":
                dx = max(o["min"][0] - px, 0, px - o["max"][0]); dy = max(o["min"][1] - py, 0, py - o["max"][1])
                if math.hypot(dx, dy) <= rad + m: return False
            elif math.hypot(px - o["center"][0], py - o["center"][1]) <= o["radius"] + rad + m: return False
        return True
    def pt(m=0.3):
        for _ in range(1000):
            p = (R.uniform(0, W), R.uniform(0, H))
            if free(*p, m): return p
        return (W / 2, H / 2)
    s = pt(0.3)
    if not free(*s, 0.05): return None
    start = [s[0], s[1]]
    if model in ("ackermann", "unicycle"): start.append(R.uniform(-3, 3))
    if model == "second-order-car": start += [R.uniform(-3, 3), 0.0, 0.0]
    if model == "double-integrator": start += [0.0, 0.0]
    def window():
        k = R.random()
        if k < 0.1: return ""
        a = R.choice([0, 0, R.uniform(0, 10)])
        if k < 0.15: return f"[{f(a)},inf]"
        if k < 0.2: return f"[{f(a)},{f(a)}]"
        return f"[{f(a)},{f(a + R.uniform(0.5, 25))}]"
    def atom():
        k = R.random()
        g = pt(0.2); r = R.uniform(0.3, 1.5)
        if k < 0.45: return f"dist((x,y),({f(g[0])},{f(g[1])})) <= {f(r)}"
        if k < 0.65: return f"(x >= {f(g[0]-r)} & x <= {f(g[0]+r)} & y >= {f(g[1]-r)} & y <= {f(g[1]+r)})"
        if k < 0.8: return R.choice([f"x >= {f(g[0])}", f"x <= {f(g[0])}", f"y >= {f(g[1])}", f"y < {f(g[1])}"])
        if k < 0.9:
            if model == "double-integrator": return f"abs(vx) + abs(vy) <= {f(R.uniform(0.2, 1.5))}"
            if model == "second-order-car": return f"v <= {f(R.uniform(0.2, 1.5))}"
            return f"min(x - {f(g[0])}, y - {f(g[1])}) >= 0"
        if k < 0.95: return f"max(abs(x - {f(g[0])}), abs(y - {f(g[1])})) <= {f(r)}"
        return R.choice(["true", "false"])
    def phi(d):
        if d == 0: return atom()
        k = R.random()
        if k < 0.22: return f"F{window()}({phi(d - 1)})"
        if k < 0.40: return f"G{window()}({phi(d - 1)})"
        if k < 0.50: return f"({phi(d - 1)}) U{window()} ({phi(d - 1)})"
        if k < 0.58: return f"!({phi(d - 1)})"
        if k < 0.70: return f"({phi(d - 1)}) & ({phi(d - 1)})"
        if k < 0.82: return f"({phi(d - 1)}) | ({phi(d - 1)})"
        if k < 0.88: return f"({phi(d - 1)}) -> ({phi(d - 1)})"
        return atom()
    parts = [phi(R.randint(1, 3)) for _ in range(R.randint(1, 3))]
    planner = {"algorithm": R.choice(["lg-sst-stl", "lg-sst-stl", "sst-stl"]), "seed": R.randint(0, 99),
               "time_limit": R.choice([0.5, 1.0])}
    if R.random() < 0.3: planner["stop_at_first"] = True
    if det:
        planner["max_iterations"] = R.choice([2000, 8000]); planner["time_limit"] = 120
    ws = {"x": [0, W], "y": [0, H]}
    if obs: ws["obstacles"] = obs
    return {"name": f"nested-{i}", "workspace": ws, "robot": robot, "start": start,
            "spec": " & ".join(f"({p})" for p in parts), "planner": planner}


def write(i, out, det, nested=False):
    p = (make_nested if nested else make)(i, out, det)
    if p is None:
        return None
    pf = os.path.join(out, f"p{i}.json")
    with open(pf, "w") as fh:
        json.dump(p, fh, indent=1)
    return p, pf


def load(path):
    try:
        with open(path) as fh:
            return json.load(fh)
    except (OSError, ValueError):
        return None


def without_timings(path):
    """The result with every wall-clock value removed (what must repeat for a fixed seed)."""
    d = load(path)
    if d is None:
        return None
    return json.dumps({k: v for k, v in d.items() if "time" not in k or k == "trajectory"}, sort_keys=True)


def number_fields(r):
    """What breaks FORMATS.md's numbers in result r: robustness a number or "inf"/"-inf", cost a finite
    number or null (or "")."""
    rho, cost = r.get("robustness"), r.get("cost")
    if not (rho in ("inf", "-inf") or (isinstance(rho, (int, float)) and math.isfinite(rho))):
        return f"robustness {rho!r}"
    if not (cost is None or (isinstance(cost, (int, float)) and not isinstance(cost, bool) and math.isfinite(cost))):
        return f"cost {cost!r} (a finite number or null)"
    return ""


def robustness_mismatch(stl_eval, spec, r, csv):
    """Why lgsst-stl-eval, run on the result's own samples, disagrees with its robustness (or "")."""
    with open(csv, "w") as fh:
        fh.write(",".join(r["trajectory"]["names"]) + "\n")
        for row in r["trajectory"]["samples"]:
            fh.write(",".join(repr(float(v)) for v in row) + "\n")
    ev = subprocess.run([stl_eval, "--spec", spec, "--signal", csv], capture_output=True, text=True)
    if ev.returncode != 0:
        return f"lgsst-stl-eval failed: {ev.stderr.strip()[:300]}"
    rho, reported = float(ev.stdout.strip()), r.get("robustness")
    if reported in ("inf", "-inf"):  # FORMATS: infinities are written as these strings
        reported = float(reported)
    if not isinstance(reported, (int, float)) or not (rho == reported or math.isclose(rho, reported, rel_tol=0, abs_tol=1e-9)):
        return f"lgsst-stl-eval says {rho!r}, the result file {reported!r}"
    return ""


def check(a):
    counts, anomalies = {}, 0

    def count(tag):
        counts[tag] = counts.get(tag, 0) + 1

    for i in range(a.first, a.first + a.count):
        made = write(i, a.out, a.det, a.nested)
        if made is None:
            continue
        p, pf = made
        rf = os.path.join(a.out, f"r{i}.json")
        lim = p["planner"]["time_limit"]
        t0 = time.time()
        try:
            cp = subprocess.run([a.plan, pf, "--out", rf, "--quiet"], capture_output=True, text=True,
                                timeout=lim + 60)
        except subprocess.TimeoutExpired:
            print(f"p{i}: HANG (> {lim + 60} s)")
            count("hang")
            anomalies += 1
            continue
        elapsed = time.time() - t0
        rc = cp.returncode
        count({0: "satisfied", 1: "unsatisfied", 2: "bad-input"}.get(rc, f"rc{rc}"))
        if rc not in (0, 1, 2):
            print(f"p{i}: CRASH rc={rc} {cp.stderr[-300:]}")
            anomalies += 1
            continue
        if rc == 2:  # the generator writes only valid problems
            print(f"p{i}: BAD-INPUT {cp.stderr.strip()[:300]}")
            anomalies += 1
            continue
        if not a.det and elapsed > lim + 5:
            print(f"p{i}: SLOW {elapsed:.1f} s for a {lim} s limit")
            anomalies += 1
        r = load(rf)
        if r is None or (rc == 0) != (r.get("satisfied") is True):
            print(f"p{i}: exit status {rc} but satisfied = {None if r is None else r.get('satisfied')}")
            anomalies += 1
            continue
        why = number_fields(r)
        if why:
            print(f"p{i}: SCHEMA {why}")
            count("schema")
            anomalies += 1
        if a.validate:
            v = subprocess.run([sys.executable, a.validate, pf, rf], capture_output=True, text=True)
            if v.returncode != 0 or "FAIL" in v.stdout:
                count("invalid")
                anomalies += 1
                fails = " | ".join(line for line in v.stdout.splitlines() if "FAIL" in line)
                print(f"p{i}: INVALID {fails[:600] or v.stderr[-300:]}")
        if a.stl_eval and r.get("trajectory") and r["trajectory"].get("samples"):
            why = robustness_mismatch(a.stl_eval, p["spec"], r, rf + ".csv")
            if why:
                print(f"p{i}: ROBUSTNESS {why}")
                count("robustness")
                anomalies += 1
        if a.det:
            rf2 = os.path.join(a.out, f"r{i}b.json")
            subprocess.run([a.plan, pf, "--out", rf2, "--quiet"], capture_output=True, text=True, timeout=lim + 60)
            if without_timings(rf) != without_timings(rf2):
                print(f"p{i}: NONDETERMINISTIC (same problem and seed, different results)")
                count("nondeterministic")
                anomalies += 1
    print("summary", a.first, a.count, json.dumps(counts, sort_keys=True), flush=True)
    return 1 if anomalies else 0


def first(a):
    seeds = [int(s) for s in a.seeds.split(",")]
    print("problem,model," + ",".join(f"seed{s}" for s in seeds), flush=True)
    for i in range(a.first, a.first + a.count):
        made = write(i, a.out, False, a.nested)
        if made is None:
            continue
        p, pf = made
        cells = []
        for s in seeds:
            rf = os.path.join(a.out, f"r{i}-{s}.json")
            cp = subprocess.run([a.plan, pf, "--out", rf, "--quiet", "--seed", str(s), "--time-limit",
                                 str(a.time_limit), "--algorithm", a.algorithm],
                                capture_output=True, text=True, timeout=a.time_limit + 60)
            r = load(rf) if cp.returncode in (0, 1) else None
            if r is None:
                cells.append(f"rc{cp.returncode}")
                continue
            t = r.get("time_to_first_solution")
            orders = r.get("orders") or {}
            who = "u" if orders.get("candidates", 0) > 0 and orders.get("chosen") == [] else "g"
            cells.append(f"{t:.2f}{who}" if r.get("satisfied") and t is not None else "-")
        print(f"{p['name']},{p['robot']['model']}," + ",".join(cells), flush=True)
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("generate")
    for q in (sub.add_parser("check"), sub.add_parser("first")):
        q.add_argument("plan", help="the lgsst-plan program")
    for q in sub.choices.values():
        q.add_argument("out", help="folder for problems, maps and results (created)")
        q.add_argument("first", type=int)
        q.add_argument("count", type=int)
        q.add_argument("--nested", action="store_true",
                       help="the nested generator: random formula trees (F, G, U, !, &, |, -> to depth 3)")
    for q in (g, sub.choices["check"]):
        q.add_argument("--det", action="store_true", help="max_iterations instead of a time limit")
    sub.choices["check"].add_argument("--validate", help="an independent checker run as V PROBLEM RESULT")
    sub.choices["check"].add_argument("--stl-eval", help="lgsst-stl-eval, to recompute each robustness from its samples")
    sub.choices["first"].add_argument("--time-limit", type=float, default=2.0)
    sub.choices["first"].add_argument("--seeds", default="1,2")
    sub.choices["first"].add_argument("--algorithm", default="lg-sst-stl")
    a = ap.parse_args()
    if a.count < 0:
        ap.error(f"count must be >= 0, not {a.count}")
    os.makedirs(a.out, exist_ok=True)
    if a.cmd == "generate":
        n = sum(write(i, a.out, a.det, a.nested) is not None for i in range(a.first, a.first + a.count))
        print(f"{n} problems in {a.out}")
        return 0
    return check(a) if a.cmd == "check" else first(a)


if __name__ == "__main__":
    sys.exit(main())
