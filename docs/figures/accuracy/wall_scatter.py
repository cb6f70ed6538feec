#!/usr/bin/env python3
"""Node-to-node scatter of the wall pressures of a plane silo run.

For each output time in RUN/wall_tractions.csv and each wall, the nodes
on the vertical wall (|x| at its largest) with 0.1 < y < 1.2 m: the RMS
of sigma_n about its 5-node running mean, over the mean of |sigma_n|
(docs/accuracy-vs-speed.md §Wall pressures node to node). With
--persistence, also the correlation of the deviations at successive
outputs and the scatter of the profile averaged over the outputs from
0.3 s on.

    python3 wall_scatter.py RUN [RUN ...] [--persistence]
"""
import csv
import sys

import numpy as np


def profiles(run):
    rows = list(csv.DictReader(open(f"{run}/wall_tractions.csv")))
    out = {}
    for wall in sorted(set(r["wall"] for r in rows)):
        w = [r for r in rows if r["wall"] == wall]
        xm = max(abs(float(r["x"])) for r in w)
        for r in w:
            x, y = float(r["x"]), float(r["y"])
            if abs(abs(x) - xm) < 1e-6 and 0.1 < y < 1.2:
                out.setdefault(wall, {}).setdefault(float(r["t"]), []).append(
                    (y, float(r["sigma_n"]))
                )
    return {
        w: {t: np.array(sorted(v))[:, 1] for t, v in ts.items() if len(v) >= 7}
        for w, ts in out.items()
    }


def deviation(s):
    mean = np.convolve(s, np.ones(5) / 5, mode="valid")
    return s[2:-2] - mean, np.mean(np.abs(s))


def scatter(s):
    d, m = deviation(s)
    return 100 * np.sqrt(np.mean(d**2)) / m


def main(args):
    persistence = "--persistence" in args
    for run in [a for a in args if not a.startswith("--")]:
        for wall, ts in profiles(run).items():
            times = sorted(ts)
            print(run, wall, " ".join(f"{t:g}:{scatter(ts[t]):.1f}%" for t in times))
            if persistence:
                late = [t for t in times if t >= 0.3]
                c = [
                    np.corrcoef(deviation(ts[a])[0], deviation(ts[b])[0])[0, 1]
                    for a, b in zip(late, late[1:])
                    if len(ts[a]) == len(ts[b])
                ]
                mean = np.mean([ts[t] for t in late], axis=0)
                print(
                    f"  successive outputs correlate {np.min(c):.2f}-{np.max(c):.2f}; "
                    f"the mean profile from 0.3 s scatters {scatter(mean):.1f}%"
                )


if __name__ == "__main__":
    main(sys.argv[1:])
