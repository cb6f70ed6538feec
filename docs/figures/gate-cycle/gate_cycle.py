#!/usr/bin/env python3
"""docs/figures/gate-cycle/gate-cycle.png (docs/scenarios.md §5): the plane
silo filled centrally (plane-filling-discharge.ron, gate first open at
14 s) against the same silo from the Janssen state
(plane-janssen-gate-cycle.ron, gate first open at 0 s), on the time since
the gate first opened.

    mpm run scenarios/plane-filling-discharge.ron --out /tmp/fd
    mpm run scenarios/plane-janssen-gate-cycle.ron --out /tmp/jg
    python3 docs/figures/gate-cycle/gate_cycle.py /tmp/fd /tmp/jg docs/figures/gate-cycle/gate-cycle.png

Panels: the flow rate (series.csv); the floor's and the right wall's
normal traction when the gate first opens (wall_tractions.csv, averaged
over the 0.2 s before by the scenarios' traction_window).
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

filled, janssen, out = sys.argv[1:4]
runs = [(filled, 14.0, "filled centrally"), (janssen, 0.0, "Janssen state")]

fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
for run, t0, label in runs:
    rows = list(csv.DictReader(open(run + "/series.csv")))
    t = [float(r["t"]) - t0 for r in rows]
    w = [float(r["flow_rate"]) for r in rows]
    keep = [(a, b) for a, b in zip(t, w) if a >= -0.5]
    ax[0].plot([a for a, _ in keep], [b for _, b in keep], label=label)
    tr = list(csv.DictReader(open(run + "/wall_tractions.csv")))
    times = sorted({float(r["t"]) for r in tr})
    at = min(times, key=lambda a: abs(a - (t0 if t0 > 0 else 0.01)))
    now = [r for r in tr if float(r["t"]) == at]
    floor = sorted((float(r["x"]), float(r["sigma_n"]) / 1e3) for r in now if abs(float(r["y"])) < 1e-9)
    wall = sorted((float(r["y"]), float(r["sigma_n"]) / 1e3) for r in now if abs(float(r["x"]) - 0.8) < 1e-9 and float(r["y"]) > 1e-9)
    ax[1].plot([a for a, _ in floor], [b for _, b in floor], ".-", label=f"{label}, t = {at:g} s")
    ax[2].plot([b for _, b in wall], [a for a, _ in wall], ".-", label=f"{label}, t = {at:g} s")
ax[0].set_xlabel("time since the gate first opened (s)")
ax[0].set_ylabel("flow rate (kg/(m s))")
ax[0].set_title("discharge: open, closed at +1 s, open at +2 s")
ax[1].set_xlabel("x (m)")
ax[1].set_ylabel("floor normal traction (kPa)")
ax[1].set_title("the floor when the gate first opens")
ax[2].set_xlabel("normal traction (kPa)")
ax[2].set_ylabel("y (m)")
ax[2].set_title("the right wall when the gate first opens")
for a in ax:
    a.grid(alpha=0.3)
    a.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out, dpi=90)
