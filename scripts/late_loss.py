#!/usr/bin/env python3
"""Where a bilayer's spheres go after h/d 1.2: the flotation lift of layer 1.

Usage: python3 scripts/late_loss.py [--png OUT.png] RUN_DIR [RUN_DIR ...]

Reads each RUN_DIR/trajectory.xyz (a `dryfilm run` trajectory) and assigns
layers with the analysis crate's contact-support rule (the one in
scripts/bilayer_frames.py; docs/analysis.md). For each run it prints:

* the layers at h/d 1.2 and at the last frame, and the share of the spheres
  above layer 1 that are in layer 2 (issue 12's measure);
* the **lifted** spheres: those in layer 1 at h/d 1.0 whose bottom rises more
  than the layer rule's tolerance (0.2 r) above the substrate in some frame
  with 0.74 <= h/d <= 1.0, how many of them are back in layer 1 at the end
  and how many are unsupported;
* the spheres of layers 1 and 2 at h/d 1.2 that are not in the same layer at
  the end, by the layer they end in (0 = unsupported), and how many of the
  layer-2 ones rose by more than 0.2 r in that window.

The window is where the flat-film vertical capillary force of the paper's
Eq. 7 lifts a sphere resting on the substrate: with the film between
r (1 + cos theta) and 2 r (h/d 0.75 to 1 at theta = 60 deg) its contact line
lies above the floating position (alpha < theta, Q < 0). With --png it draws
the number of lifted spheres against h/d for each run above that force
(docs/validation.md). numpy and scipy required; matplotlib for --png.
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bilayer_frames import TOL, frames, layers  # noqa: E402  (the one layer rule)

WINDOW = (0.74, 1.0)
GAMMA = 0.07275  # N/m, the presets' surface tension
THETA = math.radians(60.0)  # the presets' contact angle


def lift_force_nN(h_over_d):
    """F_z [nN] of the flat-film vertical force (paper Eq. 7) on a sphere of
    r = 25 nm resting on the substrate (z = r) under a film of h = h_over_d * 2r:
    F_z = -2 pi gamma Q, Q = r sin(alpha) sin(alpha - theta), cos(alpha) = (h - z)/r.
    Positive = upwards."""
    r = 25e-9
    c = (2 * r * h_over_d - r) / r
    if c >= 1.0 or c <= -1.0:
        return 0.0
    a = math.acos(c)
    return -2 * math.pi * GAMMA * r * math.sin(a) * math.sin(a - THETA) * 1e9


def study(run_dir):
    fr = [(m, a) for m, a in frames(os.path.join(run_dir, "trajectory.xyz"))]
    hd = np.array([m["h_over_d"] for m, _ in fr])

    def lay_at(i):
        m, a = fr[i]
        return layers(a[:, 0:3], a[:, 3], m["lx"], m["ly"])[0]

    i12, i10 = int(np.argmin(abs(hd - 1.2))), int(np.argmin(abs(hd - 1.0)))
    l12, l10, lend = lay_at(i12), lay_at(i10), lay_at(len(fr) - 1)
    win = [i for i in range(len(fr)) if WINDOW[0] <= hd[i] <= WINDOW[1]]
    a10 = fr[i10][1]
    bottoms = np.array([fr[i][1][:, 2] - fr[i][1][:, 3] for i in win])
    centres = np.array([fr[i][1][:, 2] for i in win])
    r = a10[:, 3]
    lifted = (l10 == 1) & (bottoms.max(axis=0) > TOL * r)
    rose = (centres.max(axis=0) - a10[:, 2]) > TOL * r
    curve = [(hd[i], int(((l10 == 1) & (b > TOL * r)).sum())) for i, b in zip(win, bottoms)]
    n = len(lend)

    def share(lay):
        n1 = (lay == 1).sum()
        return (lay == 2).sum() / max(n - n1, 1)

    def counts(lay):
        return [int((lay == k).sum()) for k in range(1, lay.max() + 1)] + [int((lay == 0).sum())]

    print(f"{run_dir}")
    print(f"  h/d {hd[i12]:.2f}: layers 1.. / unsupported {counts(l12)}, in layer 2 {100 * share(l12):.1f} %")
    print(f"  end (h/d {hd[-1]:.2f}): {counts(lend)}, in layer 2 {100 * share(lend):.1f} %")
    print(f"  layer-1 spheres lifted > {TOL} r at h/d {WINDOW[0]}-{WINDOW[1]}: {int(lifted.sum())}; "
          f"back in layer 1 at the end: {int((lifted & (lend == 1)).sum())}; "
          f"unsupported at the end: {int((lifted & (lend == 0)).sum())}")
    for k in (1, 2):
        lost = (l12 == k) & (lend != k)
        where = np.bincount(lend[lost], minlength=4)
        extra = f"; rose > {TOL} r in the window: {int((lost & rose).sum())}" if k == 2 else ""
        print(f"  layer {k} at h/d 1.2, elsewhere at the end: {int(lost.sum())} "
              f"(unsupported {where[0]}, layer 1 {where[1]}, layer 2 {where[2]}, layer 3+ {where[3:].sum()}){extra}")
    return curve


def main(argv):
    png = None
    if len(argv) > 1 and argv[0] == "--png":
        png, argv = argv[1], argv[2:]
    if not argv:
        sys.exit(__doc__)
    curves = {d: study(d) for d in argv}
    if png:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, (ax0, ax1) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True, height_ratios=[1, 2])
        x = np.linspace(0.7, 1.05, 200)
        ax0.plot(x, [lift_force_nN(v) for v in x], color="k")
        ax0.axhline(0, color="0.6", lw=0.8)
        ax0.set_ylabel("vertical capillary force\non a sphere on the substrate [nN]\n(+ = up; paper Eq. 7)", fontsize=8)
        for d, c in curves.items():
            ax1.plot([p[0] for p in c], [p[1] for p in c], marker=".", label=os.path.basename(os.path.normpath(d)))
        ax1.set_xlabel("h/d")
        ax1.set_ylabel(f"spheres of layer 1 (at h/d 1.0)\nlifted > {TOL} r off the substrate")
        ax1.invert_xaxis()
        ax1.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(png, dpi=120)
        print(f"wrote {png}")


if __name__ == "__main__":
    main(sys.argv[1:])
