#!/usr/bin/env python3
"""Diagnose the spheres above the paper bilayer's second layer, frame by frame.

Usage: python3 scripts/bilayer_frames.py RUN_DIR [H_OVER_D | Hnm ...]

(a target ending in "nm", e.g. 60nm, selects the frame by the film
thickness h itself: runs restarted with shrunk radii have another d)

Reads RUN_DIR/trajectory.xyz (a `dryfilm run` trajectory with velocities)
and RUN_DIR/scene.toml (density, temperature), assigns layers with the
analysis crate's contact-support rule (docs/analysis.md: layer 1 touches the
substrate, z - r <= 0.2 r; layer k+1 rests on layer k, surface gap <= 0.2 r
and bond >= 30 deg above the horizontal; the rest is "unsupported"), and for
the frames nearest each H_OVER_D (default 1.8 1.6 1.4 1.2 1.0) prints, for
layer 3 (and above) and for the unsupported spheres:

* dry: the share with z - r >= h (the engine's `Tag::is_dry`) and the median
  height of the sphere's bottom above the interface, z - r - h [nm];
* neighbours: the number of spheres in contact (surface gap < 0.5 nm:
  Hertz overlap, bridge or van der Waals contact), at a double-layer gap
  (0.5-5 nm) and the median smallest gap [nm];
* motion: the median displacement to the next frame [nm] (0.1 us later in the
  presets) and the kinetic temperature sum(m v^2)/(3 N k) of the group from
  the frame's velocities [K], split into spheres with and without contacts;
* vacancies: the number of spheres that have a free site of layer 1 or 2
  within one radius (two radii) laterally (a free site: a point where a sphere
  dropped onto the layers underneath would rest without overlapping any
  sphere of those layers; see `free_sites`), i.e. that could roll into a hole;
* for the unsupported spheres: how many touch nothing (no sphere within
  5 nm), touch a layer sphere only sideways (bond < 30 deg), or rest on
  unsupported spheres only; and their height above the highest sphere of a
  layer within 2 r laterally [nm].

numpy and scipy (cKDTree) required.
"""
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from frame_to_scene import frames as xyz_frames  # noqa: E402  (the one XYZ frame reader)
from scipy.spatial import cKDTree

KB = 1.380649e-23
TOL = 0.2
SIN_MIN = 0.5
CONTACT_NM = 0.5
DLVO_NM = 5.0


def frames(path):
    """Yields (header dict, array of rows [x y z r id vx vy vz]) in nm and m/s."""
    for header, text_rows in xyz_frames(path):
        meta = {k: float(v) for k, v in re.findall(r"\b(step|time|h|h_over_d|diameter)=([-0-9.eE+]+)", header)}
        unit = re.search(r'length_unit="(\w+)"', header).group(1)
        to_nm = {"A": 0.1, "nm": 1.0, "m": 1e9}[unit]
        lat = [float(v) for v in re.search(r'Lattice="([^"]+)"', header).group(1).split()]
        meta["lx"], meta["ly"] = lat[0] * to_nm, lat[4] * to_nm
        meta["h"] *= to_nm
        rows = np.array([[float(v) for v in r[1:]] for r in text_rows])
        n = len(text_rows)
        # species pos(3) radius id velo(3)
        out = np.empty((n, 8))
        out[:, 0:4] = rows[:, 0:4] * to_nm
        out[:, 4] = rows[:, 4]
        out[:, 5:8] = rows[:, 5:8] * to_nm * 1e-9  # (length unit)/s -> m/s
        order = np.argsort(out[:, 4])
        yield meta, out[order]


def tree(p, lx, ly):
    q = p.copy()
    q[:, 0] %= lx
    q[:, 1] %= ly
    return cKDTree(q, boxsize=[lx, ly, 1e7]), q


def min_image(d, lx, ly):
    d = d.copy()
    d[..., 0] -= lx * np.round(d[..., 0] / lx)
    d[..., 1] -= ly * np.round(d[..., 1] / ly)
    return d


def layers(p, r, lx, ly):
    """Layer number per sphere (0 = unsupported), the analysis crate's rule."""
    n = len(p)
    lay = np.zeros(n, dtype=int)
    lay[p[:, 2] - r <= TOL * r] = 1
    t, q = tree(p, lx, ly)
    pairs = t.query_pairs(2 * r.max() * (1 + 0.5 * TOL), output_type="ndarray")
    nb = [[] for _ in range(n)]
    for i, j in pairs:
        nb[i].append(j)
        nb[j].append(i)
    k = 1
    while True:
        new = []
        for i in np.nonzero(lay == 0)[0]:
            for j in nb[i]:
                if lay[j] != k:
                    continue
                d = min_image(p[i] - p[j], lx, ly)
                dist = np.linalg.norm(d)
                if dist - r[i] - r[j] <= 0.5 * TOL * (r[i] + r[j]) and d[2] > 0 and d[2] >= SIN_MIN * dist:
                    new.append(i)
                    break
        if not new:
            return lay, nb
        lay[new] = k + 1
        k += 1


def free_sites(p, r, lay, k, lx, ly, step=2.0):
    """Free sites of layer k: grid points (spacing `step` nm) where a sphere of
    radius r0 dropped vertically onto layers < k (and the substrate) rests,
    at a height no higher than layer k's typical height + 0.3 r0, without
    overlapping (3 % tolerance) any sphere of layers <= k. Returns their (x, y, z)."""
    r0 = float(np.median(r))
    below = lay >= 1
    below &= lay < k
    same = lay == k
    gx, gy = np.meshgrid(np.arange(0, lx, step), np.arange(0, ly, step), indexing="ij")
    g = np.column_stack([gx.ravel(), gy.ravel()])
    zrest = np.full(len(g), r0)
    if below.any():
        pb = p[below]
        t2 = cKDTree(np.column_stack([pb[:, 0] % lx, pb[:, 1] % ly]), boxsize=[lx, ly])
        rho, js = t2.query(g, k=12, distance_upper_bound=2 * r0)
        hit = np.isfinite(rho)
        zj = np.where(hit, pb[np.minimum(js, len(pb) - 1), 2], -np.inf)
        zc = zj + np.sqrt(np.maximum((2 * r0) ** 2 - np.where(hit, rho, 0.0) ** 2, 0.0))
        zrest = np.maximum(r0, zc.max(axis=1))
    z_layer = np.median(p[same, 2]) if same.any() else r0 + (k - 1) * 1.633 * r0
    ok = zrest <= z_layer + 0.3 * r0
    cand = np.column_stack([g, zrest])[ok]
    occ = (lay >= 1) & (lay <= k)
    t3, _ = tree(p[occ], lx, ly)
    dmin, _ = t3.query(np.column_stack([cand[:, 0] % lx, cand[:, 1] % ly, cand[:, 2]]))
    return cand[dmin >= 0.97 * 2 * r0]


def analyse(meta, a, nxt, rho, temp):
    p, r, v = a[:, 0:3], a[:, 3], a[:, 5:8]
    lx, ly, h = meta["lx"], meta["ly"], meta["h"]
    lay, nb = layers(p, r, lx, ly)
    n = len(p)
    gaps = [np.array([]) for _ in range(n)]
    for i in range(n):
        if nb[i]:
            d = min_image(p[nb[i]] - p[i], lx, ly)
            gaps[i] = np.linalg.norm(d, axis=1) - r[i] - r[nb[i]]
    mass = rho * 4.0 / 3.0 * np.pi * (r * 1e-9) ** 3
    kt = KB * temp
    disp = None
    if nxt is not None:
        disp = np.linalg.norm(min_image(nxt[:, 0:3] - p, lx, ly), axis=1)
    dry = p[:, 2] - r >= h
    top = lay.max()
    out = {"h/d": meta["h_over_d"], "h": h, "counts": [int((lay == k).sum()) for k in range(1, top + 1)],
           "n unsupported": int((lay == 0).sum())}
    sites2 = free_sites(p, r, lay, 2, lx, ly)
    sites1 = free_sites(p, r, lay, 1, lx, ly)
    out["free site area [nm^2] of layer 1 / layer 2 (2 nm grid)"] = (4 * len(sites1), 4 * len(sites2))
    groups = {"layer 2": lay == 2, "layer>=3": lay >= 3, "unsupported": lay == 0}
    for name, m in groups.items():
        idx = np.nonzero(m)[0]
        if len(idx) == 0:
            continue
        ncon = np.array([(gaps[i] < CONTACT_NM).sum() for i in idx])
        ndl = np.array([((gaps[i] >= CONTACT_NM) & (gaps[i] < DLVO_NM)).sum() for i in idx])
        gmin = np.array([gaps[i].min() if len(gaps[i]) else np.inf for i in idx])
        ke = 0.5 * mass[idx] * (v[idx] ** 2).sum(1)
        tk = lambda s: 2 * ke[s].sum() / (3 * max(s.sum(), 1) * KB) if s.any() else float("nan")
        g = {"n": len(idx), "dry": float(dry[idx].mean()),
             "bottom-h med [nm]": float(np.median(p[idx, 2] - r[idx] - h)),
             "z centre q10/50/90 [nm]": tuple(float(x) for x in np.percentile(p[idx, 2], [10, 50, 90])),
             "contacts med": float(np.median(ncon)), "no contact": int((ncon == 0).sum()),
             "DLVO-gap nbrs med": float(np.median(ndl)), "min gap med [nm]": float(np.median(gmin)),
             "T_kin [K] (all/dry/wet)": (tk(np.ones(len(idx), bool)), tk(dry[idx]), tk(~dry[idx])),
             "T_kin [K] (contact/none)": (tk(ncon > 0), tk(ncon == 0))}
        if disp is not None:
            g["disp 0.1us med [nm] (dry/wet)"] = (float(np.median(disp[idx][dry[idx]])) if dry[idx].any() else float("nan"),
                                                  float(np.median(disp[idx][~dry[idx]])) if (~dry[idx]).any() else float("nan"))
            g["disp > 5 nm"] = int((disp[idx] > 5).sum())
        for lab, st in (("layer-1", sites1), ("layer-2", sites2)):
            if name == "layer>=3" and lab == "layer-1" or name == "layer 2" and lab == "layer-2":
                continue
            if len(st):
                ts = cKDTree(np.column_stack([st[:, 0] % lx, st[:, 1] % ly]), boxsize=[lx, ly])
                dxy, _ = ts.query(np.column_stack([p[idx, 0] % lx, p[idx, 1] % ly]))
                g[f"free {lab} site within r / 2r"] = (int((dxy <= r[idx]).sum()), int((dxy <= 2 * r[idx]).sum()))
            else:
                g[f"free {lab} site within r / 2r"] = (0, 0)
        if name == "unsupported":
            kinds = {"touch nothing (<5nm)": 0, "sideways on layer": 0, "on unsupported only": 0, "other": 0}
            for i in idx:
                close = [j for j, gp in zip(nb[i], gaps[i]) if gp < DLVO_NM]
                if not close:
                    kinds["touch nothing (<5nm)"] += 1
                elif any(lay[j] > 0 for j in close):
                    kinds["sideways on layer"] += 1
                elif all(lay[j] == 0 for j in close):
                    kinds["on unsupported only"] += 1
                else:
                    kinds["other"] += 1
            g.update(kinds)
            sup = lay > 0
            ts = cKDTree(np.column_stack([p[sup, 0] % lx, p[sup, 1] % ly]), boxsize=[lx, ly])
            heights = []
            for i, js in zip(idx, ts.query_ball_point(np.column_stack([p[idx, 0] % lx, p[idx, 1] % ly]), 2 * r[idx].max())):
                zs = p[sup][js, 2]
                heights.append(p[i, 2] - (zs.max() if len(zs) else 0.0))
            g["dz above highest layer sphere within 2r, med [nm]"] = float(np.median(heights))
            g["dz > d (over the film)"] = int((np.array(heights) > 2 * r[idx].max()).sum())
        out[name] = g
    return out


def main(run_dir, targets):
    scene = open(f"{run_dir}/scene.toml").read()
    rho = float(re.search(r"\[materials\.sphere\][^\[]*?density_kg_per_m3 = ([-0-9.eE+]+)", scene).group(1))
    temp = float(re.search(r"temperature_C = ([-0-9.eE+]+)", scene).group(1)) + 273.15
    fr = list(frames(f"{run_dir}/trajectory.xyz"))
    hds = np.array([m["h_over_d"] for m, _ in fr])
    hs = np.array([m["h"] for m, _ in fr])
    for t in targets:
        k = int(np.argmin(abs(hs - float(t[:-2])))) if t.endswith("nm") else int(np.argmin(abs(hds - float(t))))
        nxt = fr[k + 1][1] if k + 1 < len(fr) else None
        res = analyse(fr[k][0], fr[k][1], nxt, rho, temp)
        print(f"\n## h/d = {res.pop('h/d'):.3f} (h = {res.pop('h'):.1f} nm): layers {res.pop('counts')}, unsupported {res.pop('n unsupported')}")
        for key, val in res.items():
            if isinstance(val, dict):
                print(f"  {key}:")
                for kk, vv in val.items():
                    if isinstance(vv, tuple):
                        vv = " / ".join(f"{x:.3g}" for x in vv)
                    elif isinstance(vv, float):
                        vv = f"{vv:.3g}"
                    print(f"    {kk}: {vv}")
            else:
                print(f"  {key}: {val}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:] or ["1.8", "1.6", "1.4", "1.2", "1.0"])
