#!/usr/bin/env python3
"""Tables of docs/accuracy-vs-speed.md §Silos from the study folders that
docs/figures/accuracy/silo-sweeps.sh and axisym-sweeps.sh write.

    python3 docs/figures/accuracy/silo_tables.py /tmp/accuracy/silo-mesh [...]

One markdown table per folder: the varied values (the cut's t_end and
mean_over left out), the mean flow rate and its ratio to Beverloo's (from
the run's summary.json), sigma_max / tau_max at the times study.csv has,
the particle-steps and the wall time (single-threaded runs). For a sweep
of silo.size, the change of the flow rate from one mesh to the next and
the local exponent log(W2/W1)/log(h1/h2) of W ~ h^-a.
"""
import csv
import json
import math
import os
import sys

CUT = {"time.t_end", "silo.mean_over", "outlet.mean_over"}


def table(folder):
    rows = list(csv.DictReader(open(os.path.join(folder, "study.csv"))))
    vary = json.load(open(os.path.join(folder, "study.json")))["vary"]
    keys = [v["key"] if isinstance(v, dict) else v[0] for v in vary]
    keys = [k for k in keys if k not in CUT]
    figs = [c for c in rows[0] if (c.startswith("sigma_max@") or c.startswith("tau_max@"))]
    head = [f"`{k}`" for k in keys] + ["flow rate (kg/(m s) or kg/s)", "/ Beverloo"] + figs + ["particle-steps", "wall (s)"]
    print(f"\n{folder}\n")
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    prev, changes = None, []
    for r in rows:
        if r["status"] != "completed":
            print("| " + " | ".join(f"`{r[k]}`" for k in keys) + f" | {r['status']} |")
            continue
        s = json.load(open(os.path.join(folder, "runs", r["run"], "summary.json")))
        w, bev = s["flow_rate_mean"], s["beverloo"]
        cells = [f"`{r[k]}`" for k in keys] + [f"{w:.4g}", f"{w / bev:.3f}" if bev else "—"]
        cells += [f"{float(r[c]):.0f}" if r[c] else "—" for c in figs]
        cells += [f"{float(r['particle_steps']):.2e}", f"{float(r['wall_s']):.0f}"]
        print("| " + " | ".join(cells) + " |")
        if keys == ["silo.size"]:
            h = float(r["silo.size"])
            if prev:
                a = math.log(w / prev[1]) / math.log(prev[0] / h)
                changes.append(f"{prev[0]} → {h}: {100 * (w / prev[1] - 1):+.1f} %, exponent {a:.2f}")
            prev = (h, w)


    if changes:
        print("\nflow rate under refinement (W ~ h^-a): " + "; ".join(changes))


for f in sys.argv[1:]:
    table(f)
