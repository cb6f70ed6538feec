"""Draw gap.sh's runs, particles coloured by their density: the drop test
at 1.5 s (the gaps under the landed portions) and the filling run at 10 s
without and with gap closing; print for each the sum of the particles'
volumes over the area they occupy (1 when their volumes tile it): under
the top of the resting material (drop test), or over the bins of 1/16 m
inside the fill (filling)."""
import re, struct, sys, zlib

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def read(path):
    """The appended, zlib-compressed arrays of a particles_NNNN.vtu."""
    b = open(path, "rb").read()
    i = b.index(b"   _") + 4
    head = b[:i].decode()
    out = {}
    pat = r'<DataArray type="(\w+)" Name="(\w+)"(?: NumberOfComponents="(\d+)")? format="appended" offset="(\d+)"'
    for m in re.finditer(pat, head):
        ty, name, nc, off = m.group(1), m.group(2), int(m.group(3) or 1), int(m.group(4))
        d = b[i + off:]
        nb = struct.unpack("<Q", d[:8])[0]
        sizes = struct.unpack("<%dQ" % nb, d[24:24 + 8 * nb])
        at, raw = 24 + 8 * nb, b""
        for c in sizes:
            raw += zlib.decompress(d[at:at + c])
            at += c
        dt = {"Float64": "<f8", "Int64": "<i8", "UInt32": "<u4", "UInt8": "u1"}[ty]
        a = np.frombuffer(raw, dtype=dt)
        out[name] = a.reshape(-1, nc) if nc > 1 else a
    return out


def consistency(a):
    """Σ V over the area under the top of the resting material, in 20 strips."""
    x, v = a["Points"], a["velocity"]
    rest = (np.hypot(v[:, 0], v[:, 1]) < 0.5) & (x[:, 1] < 0.9)
    x, vol = x[rest], a["volume"][rest]
    strip = np.floor(x[:, 0] * 20).astype(int)
    area = sum(0.05 * (x[strip == k, 1].max() + 1 / 120) for k in set(strip))
    return vol.sum() / area


def bins(a, b=1 / 16):
    """Σ V over the area of the bins of side b that lie inside the fill."""
    x, vol = a["Points"], a["volume"]
    ix, iy = np.floor(x[:, 0] / b).astype(int), np.floor(x[:, 1] / b).astype(int)
    n = np.zeros((ix.max() + 3, iy.max() + 3))
    s = np.zeros_like(n)
    np.add.at(n, (ix, iy), 1)
    np.add.at(s, (ix, iy), vol)
    occ = n > 0
    inner = occ.copy()
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            inner[1:-1, 1:-1] &= occ[1 + dx:n.shape[0] - 1 + dx, 1 + dy:n.shape[1] - 1 + dy]
    inner[0, :] = inner[:, 0] = False
    return s[inner].sum() / (b * b * inner.sum())


out, png = sys.argv[1:3]
panels = [
    ("drops/particles_0006.vtu", "drop test, t = 1.5 s", 0.5, consistency),
    ("without/particles_0002.vtu", "filling, 10 s, without gap closing", 1.4, bins),
    ("with/particles_0002.vtu", "filling, 10 s, with gap closing", 1.4, bins),
]
fig, axes = plt.subplots(1, 3, figsize=(14, 5.5), gridspec_kw={"width_ratios": [2.2, 1, 1]})
for ax, (f, label, top, measure) in zip(axes, panels):
    a = read(f"{out}/{f}")
    x, rho = a["Points"], a["mass"] / a["volume"]
    ratio = measure(a)
    print(f"{label}: sum of volumes / occupied area = {ratio:.3f}")
    sc = ax.scatter(x[:, 0], x[:, 1], c=rho, s=2, cmap="viridis", vmin=900, vmax=1600)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, top)
    ax.set_aspect("equal")
    ax.set_title(f"{label}\nΣV / area {ratio:.2f}", fontsize=9)
fig.colorbar(sc, ax=axes, label="particle density (kg/m³)", shrink=0.8)
fig.savefig(png, dpi=90)
