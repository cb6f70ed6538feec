#!/usr/bin/env python3
"""Errors against the analytical answers from a `mpm study` study.csv, and
the observed order p = log(e1/e2)/log(h1/h2) between successive rows.

usage: analytic.py STUDY_DIR bar|column KEY
  bar:    e = |period - 10.0| / 10.0 (T1 = 4 L / sqrt(E/rho)), and the energy drift
  column: e = |sigma_yy_mid + rho g H / 2| / (rho g H / 2), rho g H / 2 = 14 715 Pa
KEY is the refined column (mesh.cells, time.dt, bodies[0].fill): h is the
mesh size 1/cells[0], the Courant number, or 1/fill.
"""
import csv, math, re, sys

d, problem, key = sys.argv[1:4]
rows = list(csv.DictReader(open(f"{d}/study.csv")))
def h(v):
    n = [float(x) for x in re.findall(r"[\d.]+", v)]
    return n[0] if v.startswith("Courant") else 1.0 / n[0]
def err(r):
    if problem == "bar":
        return abs(float(r["period"]) - 10.0) / 10.0 if r["period"] else None
    s = r.get("sigma_yy_mid") or ""
    return abs(float(s) + 14715.0) / 14715.0 if s else None
others = [k for k in rows[0] if k not in ("run", key, "status") and k in open(f"{d}/study.json").read() and "." in k]
groups = {}
for r in rows:
    groups.setdefault(tuple(r[k] for k in others), []).append(r)
extra = "energy_drift" if problem == "bar" else "sigma_yy_mid"
print(f"| {' | '.join(others + [key])} | {extra} | p ({extra}) | error vs analytical | observed p | particle-steps | wall (s) |")
print("|" + "---|" * (len(others) + 7))
for g, rs in groups.items():
    prev = None
    for r in rs:
        e = err(r) if r["status"] == "completed" else None
        p = "—"
        if e and prev and prev[1] and h(r[key]) != prev[0]:
            p = f"{math.log(prev[1] / e) / math.log(prev[0] / h(r[key])):.2f}"
        x = r[extra] and f"{float(r[extra]):.4g}" or "—"
        px = "—"
        if problem == "bar" and prev and prev[2] and r["status"] == "completed" and r[extra]:
            px = f"{math.log(prev[2] / float(r[extra])) / math.log(prev[0] / h(r[key])):.2f}"
        es = f"{e:.2e}" if e is not None else r["status"][:40]
        ps = f"{float(r['particle_steps']):.3g}" if r["particle_steps"] else "—"
        print(f"| {' | '.join('`'+r[k]+'`' for k in others + [key])} | {x} | {px} | {es} | {p} | {ps} | {float(r['wall_s'] or 0):.2f} |")
        ok = r["status"] == "completed" and r[extra]
        prev = (h(r[key]), e, float(r[extra]) if ok else None)
