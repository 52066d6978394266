#!/usr/bin/env python3
"""Cost model of a domain-decomposed dryfilm film (docs/scaling.md, "Cost model").

Usage: python3 scripts/scaling_model.py [--markdown] [--alpha S] [--beta BYTES_PER_S] [--r-fresh-late R]

A model, not a measurement: it combines the single-node figures measured by
crates/dryfilm/examples/scaling.rs (docs/performance.md, "Scaling from 841 to
10^6 spheres") with halo geometry and *assumed* interconnect figures. Every
input is a named constant below; change them for another machine.

Per step on P ranks, each owning a square tile of N/P spheres:

  T(P) = T_comp + T_halo + T_reduce + T_vis

  T_comp   = t_pp * (N/P) * (1 + f_halo)         ghosts priced as owned spheres (an upper bound:
             + r_fresh t_vis p_prot (N/P)         they are not integrated, only their pairs count),
                                                  plus the fresh visibility searches (late phase)
  f_halo   = ((a + 2w)^2 - a^2) / a^2             ghosts per owned sphere: tile side a, halo width w
  T_halo   = 2 * (n_nb alpha + f_halo (N/P) B_ghost / beta)
                                                  ghost refresh every step to the n_nb = 8 neighbours,
                                                  counted twice (send and receive not overlapped, and
                                                  no overlap with computation: pessimistic)
  T_reduce = alpha_red * log2 P                   one MPI_Allreduce of the rebuild flags per step
  T_vis    = r_fresh * (2 n_vis alpha + f_vis p_prot (N/P) B_vis / beta)
                                                  the protruding spheres within R_vis of the tile
                                                  (f_vis as f_halo with w = R_vis; n_vis ranks), sent
                                                  at each fresh visibility search (r_fresh per step),
                                                  plus the beta exchange of border pairs (in the 2x);
                                                  the search itself is in t_pp

Parallel efficiency E(P) = T(1) / (P * T(P)), T(1) = t_pp N (+ the searches):
against one core running the whole film at the measured t_pp (which is flat in N
within 15 %, so the baseline needs no single-node run of 10^8 spheres).
"""

import math
import sys

# --- measured on one core (docs/performance.md, "Scaling from 841 to 10^6 spheres") ---
# cost per particle-step [s]: the 1-thread engine at 10^6 spheres (mean of 4 passes, quiet machine).
# early includes its fresh visibility search at every step (as measured at 10^6); late is the
# cost of a step that reuses the visibility list (T_search below adds the fresh searches)
T_PP = {"early": 3.5e-7, "late": 8.4e-7}
# protruding fraction of the spheres (measured: 0.3 % early at 10^6, all late)
PROTRUDING = {"early": 0.003, "late": 1.0}
# fresh visibility searches per step: early 1.0 (measured at 10^5-10^6: the list is dropped whenever a
# sphere crosses the interface, somewhere in the film); late ASSUMED 0.01 (measured 0.001-0.0035 at
# 10^3-10^4, none in 30 steps at 10^6; the trigger is global, so it rises with N)
R_FRESH = {"early": 1.0, "late": 0.01}
# engine cost of one fresh search per protruding sphere [s] (measured 4.2-4.6 us at 774-9e5 spheres)
T_VIS = 4.4e-6

# --- geometry of the presets (paper spheres, d = 50 nm, coverage 1.0) ---
AREA_PER_SPHERE = 0.5 * math.sqrt(3.0) * (50e-9) ** 2  # m^2 of substrate per sphere (coverage 1)
HALO_W = 2 * 25e-9 + 66.6e-9 + 5e-9  # m: 2 r + DLVO cutoff gap + Verlet skin
R_VIS = 0.675e-6  # m: lateral search radius (with_max_radius; the paper's box implies it)
B_GHOST = 100  # bytes per ghost: position, velocity, spin, radius, mass, species, id
B_VIS = 40  # bytes per protruding ghost of the visibility halo: x, y, z, r, id

# --- ASSUMED interconnect (InfiniBand HDR class; measure on the target machine) ---
ALPHA = 1.5e-6  # s: point-to-point latency per message
ALPHA_RED = 2.0e-6  # s: per stage of a small MPI_Allreduce
BETA = 12e9  # bytes/s per rank: point-to-point bandwidth


def halo(a, width):
    """(ghosts per owned sphere, neighbour ranks) for a square tile of side a and a halo of `width`."""
    frac = ((a + 2 * width) ** 2 - a * a) / (a * a)
    k = math.ceil(width / a)
    return frac, (2 * k + 1) ** 2 - 1


def step_time(n, p, phase):
    n_loc = n / p
    a = math.sqrt(n_loc * AREA_PER_SPHERE)
    f_halo, nb = halo(a, HALO_W)
    t_pp = T_PP[phase]
    comp = t_pp * n_loc * (1 + f_halo)
    search = R_FRESH[phase] * T_VIS * PROTRUDING[phase] * n_loc if phase == "late" else 0.0
    ghost_bytes = f_halo * n_loc * B_GHOST
    t_halo = 2 * (nb * ALPHA + ghost_bytes / BETA)
    red = ALPHA_RED * math.log2(p) if p > 1 else 0.0
    f_vis, nb_vis = halo(a, R_VIS)
    vis_bytes = f_vis * PROTRUDING[phase] * n_loc * B_VIS
    vis = R_FRESH[phase] * (2 * nb_vis * ALPHA + vis_bytes / BETA)
    total = comp + search + t_halo + red + vis
    eff = (t_pp * n + search * p) / (p * total)
    return dict(n_loc=n_loc, a=a, f_halo=f_halo, comp=comp + search, halo=t_halo, red=red, vis=vis, total=total,
                eff=eff,
                halo_bytes=ghost_bytes, vis_bytes=vis_bytes)


# a whole drying run of the paper presets: 15 us at dt = 0.01 ns
STEPS = 1.5e6


def option(name, default):
    if name in sys.argv:
        return float(sys.argv[sys.argv.index(name) + 1])
    return default


def main():
    global ALPHA, BETA
    md = "--markdown" in sys.argv
    ALPHA = option("--alpha", ALPHA)
    BETA = option("--beta", BETA)
    R_FRESH["late"] = option("--r-fresh-late", R_FRESH["late"])
    rows = []
    for phase in ("early", "late"):
        for n in (1e7, 1e8):
            for p in (16, 128, 1024):
                rows.append((phase, n, p, step_time(n, p, phase)))
    if md:
        print("| phase | N | ranks | spheres/rank | tile | f_halo | halo/step | compute | halo | reduce | vis | step | E |"
              " 1.5e6 steps |")
        print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for phase, n, p, r in rows:
        cells = [phase, f"10^{int(round(math.log10(n)))}", str(p), f"{r['n_loc']:.3g}", f"{r['a'] * 1e6:.1f} um",
                 f"{100 * r['f_halo']:.1f} %", f"{r['halo_bytes'] / 1e3:.0f} kB", f"{r['comp'] * 1e3:.2f} ms",
                 f"{r['halo'] * 1e6:.0f} us", f"{r['red'] * 1e6:.0f} us", f"{r['vis'] * 1e6:.1f} us",
                 f"{r['total'] * 1e3:.2f} ms", f"{100 * r['eff']:.0f} %", f"{r['total'] * STEPS / 3600:.1f} h"]
        print(("| " + " | ".join(cells) + " |") if md else "  ".join(cells))


if __name__ == "__main__":
    main()
