#!/usr/bin/python3
"""The scaling model of docs/parallel.md: one step's time on P ranks from
what one rank measures (the step's cost per particle on one thread, the halo
and completion bytes of bench/mpi/ranks.sh and the run's `mpi` line) and a
network's latency and bandwidth (assumed: arguments).

Per rank and step, on a plate of n_x particles a row and N in all, cut into
P slabs of rows (one band or more each):
  compute   c N / P
  halo      2 neighbours x 2 messages (u, v): 4 alpha + 2 * 32 n_x / beta
  complete  an all-gather of every rank's slots and reactions, b bytes each
            (ring: (P - 1) b / beta, tree: log2(P) alpha)
            + an all-gather of the counts (log2(P) alpha)
The halo can overlap the interior forces (the step posts it first); the
model counts it in full, so its efficiency c N / P / (sum) is a lower bound.

With viscous damping the step also sums the kinetic energy (the damping
power): one MPI_Allreduce of an exact sum (core/exact_sum.hpp, 568 bytes),
log2(P) (alpha + 568 / beta) by recursive doubling; before, a running sum
passed from rank to rank, P alpha. The last table sets the two side by side.

The random lattice (triangle_springs, the triangles' elements) sends more a
step: u and v of the particles its boundaries' triangles read (about 2.5
rows of it), 2 messages to each neighbour; the bytes measured on the
Section 4 plate as a random lattice of 1 240 365 particles on 2 ranks, in
either kinematics (`mpi ... it sent its neighbours at most 159136 B a
step`; 178160 B with the indexed pass, which also sent its region's
elongations) grow as the boundary, sqrt(N), and its step costs c_random
(measured: 1.84-1.88e-8 s on one thread at 1e6 in finite kinematics,
1.74e-8 in small; 2.3-2.5e-8 with the indexed pass). Its last table assumes a rank holds only its window,
which random lattices do not do yet (docs/parallel.md).

Usage: bench/mpi/scaling_model.py [--c 5.9e-9] [--alpha 1.5e-6] [--beta 1e10] [--band-bytes 144]
                                  [--c-random 1.85e-8] [--random-bytes 159136] [--random-particles 1240365]
"""
import argparse
import math


def step_time(n, nx, p, c, alpha, beta, band_bytes, halo_bytes=None, messages=4):
    """Compute and communication of one step; the halo 32 B a particle of a row to each of two neighbours,
    or `halo_bytes` to each."""
    compute = c * n / p
    to_each = 32 * nx if halo_bytes is None else halo_bytes
    halo = (messages * alpha + 2 * to_each / beta) if p > 1 else 0.0
    complete = (2 * math.log2(p) * alpha + (p - 1) * band_bytes / beta) if p > 1 else 0.0
    return compute, halo + complete


EXACT_SUM_BYTES = 568


def damping_sum(p, alpha, beta, exact=True):
    """The kinetic energy's sum over P ranks: one all-reduce, or (before) P messages in a row."""
    if p <= 1:
        return 0.0
    return math.log2(p) * (alpha + EXACT_SUM_BYTES / beta) if exact else p * alpha


def plate_row(n):
    # The Section 4 plate (0.4 m x 0.1 m, hexagonal rows 0.866 L apart): n = n_x * 0.289 n_x.
    return math.sqrt(n / (0.1 / 0.4 / (math.sqrt(3) / 2)))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--c", type=float, default=5.9e-9, help="s per particle-step on one thread (measured)")
    p.add_argument("--alpha", type=float, default=1.5e-6, help="message latency, s (assumed: InfiniBand)")
    p.add_argument("--beta", type=float, default=1.0e10, help="bandwidth, B/s (assumed)")
    p.add_argument("--band-bytes", type=float, default=144.0,
                   help="completion bytes of a rank with one band (3 + 3 doubles of slots, 12 of reactions)")
    p.add_argument("--c-random", type=float, default=1.85e-8, help="s per particle-step, random lattice (measured)")
    p.add_argument("--random-bytes", type=float, default=159136.0,
                   help="B a rank sent one neighbour a step, random lattice (measured)")
    p.add_argument("--random-particles", type=float, default=1240365.0, help="the lattice those bytes were measured on")
    a = p.parse_args()
    ranks = [64, 128, 256, 512, 1024, 2048, 4096]
    print(f"c = {a.c:.3g} s, alpha = {a.alpha:.3g} s, beta = {a.beta:.3g} B/s, {a.band_bytes:.0f} B a rank")
    print("\nstrong scaling: communication share of the step, and efficiency")
    print("| particles | n_x | " + " | ".join(f"P = {r}" for r in ranks) + " | 10 % from P |")
    print("|---|---|" + "---|" * len(ranks) + "---|")
    for n in (1e7, 1e8, 1e9):
        nx = plate_row(n)
        cells, ten = [], None
        for r in ranks:
            compute, comm = step_time(n, nx, r, a.c, a.alpha, a.beta, a.band_bytes)
            cells.append(f"{100 * comm / (compute + comm):.1f} % ({compute / (compute + comm):.2f})")
        r = 2
        while r < 1 << 20:
            compute, comm = step_time(n, nx, r, a.c, a.alpha, a.beta, a.band_bytes)
            if comm > 0.1 * (compute + comm):
                ten = r
                break
            r += max(1, r // 64)
        print(f"| {n:.0e} | {nx:.0f} | " + " | ".join(cells) + f" | {ten} |")
    print("\nweak scaling, 1e6 particles a rank (the plate grows in rows, n_x = 1861):")
    print("| " + " | ".join(f"P = {r}" for r in ranks) + " |")
    print("|" + "---|" * len(ranks))
    cells = []
    for r in ranks:
        compute, comm = step_time(1e6 * r, 1861, r, a.c, a.alpha, a.beta, a.band_bytes)
        cells.append(f"{100 * comm / (compute + comm):.1f} % ({compute / (compute + comm):.3f})")
    print("| " + " | ".join(cells) + " |")
    print("\nwith damping (the kinetic energy summed every step), efficiency: undamped / the running sum"
          " through the ranks (before) / one all-reduce of an exact sum (now)")
    print("| case | " + " | ".join(f"P = {r}" for r in ranks) + " |")
    print("|---|" + "---|" * len(ranks))
    for label, n_of, nx_of in (("strong, 1e8", lambda r: 1e8, lambda r: plate_row(1e8)),
                               ("strong, 1e9", lambda r: 1e9, lambda r: plate_row(1e9)),
                               ("weak, 1e6 a rank", lambda r: 1e6 * r, lambda r: 1861)):
        cells = []
        for r in ranks:
            compute, comm = step_time(n_of(r), nx_of(r), r, a.c, a.alpha, a.beta, a.band_bytes)
            eff = [compute / (compute + comm + extra) for extra in
                   (0.0, damping_sum(r, a.alpha, a.beta, exact=False), damping_sum(r, a.alpha, a.beta))]
            cells.append(" / ".join(f"{e:.3f}" for e in eff))
        print(f"| {label} | " + " | ".join(cells) + " |")

    print("\nthe random lattice (triangle_springs): efficiency, its halo of"
          f" {a.random_bytes:.0f} B to each neighbour at {a.random_particles:.3g} particles, as sqrt(N)")
    print("| case | halo to each neighbour | " + " | ".join(f"P = {r}" for r in ranks) + " |")
    print("|---|---|" + "---|" * len(ranks))
    random_halo = lambda n: a.random_bytes * math.sqrt(n / a.random_particles)
    # Strong: the plate of N particles; weak: the plate grows in rows, its boundary that of 1e6 particles.
    for label, n_of, width_of in (("strong, 1e8", 1e8, 1e8), ("strong, 1e9", 1e9, 1e9), ("weak, 1e6 a rank", None, 1e6)):
        halo = random_halo(width_of)
        cells = []
        for r in ranks:
            compute, comm = step_time(n_of or 1e6 * r, 0, r, a.c_random, a.alpha, a.beta, a.band_bytes,
                                      halo_bytes=halo, messages=6)
            cells.append(f"{compute / (compute + comm):.3f}")
        print(f"| {label} | {halo / 1e6:.2f} MB | " + " | ".join(cells) + " |")

if __name__ == "__main__":
    main()
