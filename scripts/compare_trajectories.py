#!/usr/bin/env python3
"""Frame-by-frame difference of two `dryfilm run` trajectories of the same scene.

Usage: python3 scripts/compare_trajectories.py A/trajectory.xyz B/trajectory.xyz [EVERY]

For each step present in both files (every EVERY-th step, default every
frame) prints the RMS, median and largest distance between the positions of
the same sphere id (minimum image in x and y), the sphere with the largest
one, and the RMS velocity difference relative to B's RMS velocity. Two runs
of the same physics with the same seed and noise stream differ at rounding
level (relative 1e-16 to 1e-9 over thousands of steps); a force law or a
list schedule that differs shows up as a jump. Used by docs/performance.md
("Is the physics unchanged?") to compare the engine before and after issue
10. Standard library only; the files need the columns pos, id and velo.
"""
import math
import re
import sys


def frames(path):
    with open(path) as f:
        while True:
            line = f.readline()
            if not line.strip():
                return
            n = int(line)
            header = f.readline()
            rows = [f.readline().split() for _ in range(n)]
            if len(rows) < n or (rows and not rows[-1]):
                return  # a torn last frame
            props = re.search(r"Properties=(\S+)", header).group(1).split(":")
            cols, k = {}, 0
            for name, _, width in zip(props[0::3], props[1::3], props[2::3]):
                cols[name] = k
                k += int(width)
            lat = [float(v) for v in re.search(r'Lattice="([^"]*)"', header).group(1).split()]
            step = int(re.search(r"\bstep=(\d+)", header).group(1))
            p, i, v = cols["pos"], cols["id"], cols["velo"]
            spheres = {int(r[i]): ([float(x) for x in r[p:p + 3]], [float(x) for x in r[v:v + 3]]) for r in rows}
            yield step, (lat[0], lat[4]), spheres


def main(a_path, b_path, every):
    for (sa, box, a), (sb, _, b) in zip(frames(a_path), frames(b_path)):
        if sa != sb:
            sys.exit(f"frames out of step: {sa} vs {sb}")
        if sa % every:
            continue
        dist, dv2, v2 = [], 0.0, 0.0
        for k, (xa, va) in a.items():
            xb, vb = b[k]
            d = [xa[c] - xb[c] for c in range(3)]
            for c in range(2):
                d[c] -= box[c] * round(d[c] / box[c])
            dist.append((math.sqrt(sum(x * x for x in d)), k))
            dv2 += sum((va[c] - vb[c]) ** 2 for c in range(3))
            v2 += sum(x * x for x in vb)
        dist.sort()
        rms = math.sqrt(sum(x * x for x, _ in dist) / len(dist))
        rel = math.sqrt(dv2 / v2) if v2 > 0 else 0.0
        far, who = dist[-1]
        print(f"step {sa}: position difference rms {rms:.3e}, median {dist[len(dist) // 2][0]:.3e}, "
              f"max {far:.3e} (id {who}) [file length unit]; velocity difference rms / rms velocity {rel:.2e}")


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]) if len(sys.argv) == 4 else 1)
