#!/usr/bin/env python3
"""The "Ranks" section of docs/benchmarks.md, from the runs scripts/benchmarks.sh made in WORK:

- ranks-P (P = 1 to 4): the dam break refined to 102,400 particles, 100 steps, with output.txt;
- million: the 1,000,000-particle dam break after one step, with output.txt;
- insitu-on-*: the 102,400-particle run with a frame every 50 steps;
- scaling-1000000-1x1-*: the 1,000,000-particle rate on one core.

It measures a step's traffic on up to 4 ranks, checks a count of it from the particles' positions
against that measurement, and applies the same count to 64 and 1,024 ranks at 1,000,000 particles,
for strips and for rectangles (the layouts the load balancer chooses among). Prints markdown lines."""
import bisect
import json
import math
import statistics
import sys
from collections import Counter

work = sys.argv[1]
# Bytes that cross per particle (src/parallel/halo_exchange.cpp): a particle that moves or is
# copied (x, y, vx, vy, id), its density once binned, and what rank 0 gathers for a frame
# (x, y, vx, vy, rho, p, id).
PARTICLE_BYTES, DENSITY_BYTES, GATHERED_BYTES = 40, 8, 56
# Reductions a step makes whatever the ranks (src/run/stability_guard.cpp): the survey after the
# forces, and the end-of-step survey's exact sums and its maxima (which carry the exchange's reach).
REDUCTIONS_PER_STEP = 3


def report(folder):
    return json.load(open(f"{work}/{folder}/run.json"))


def cells_of(folder, h):
    """Particles per cell (column, row) of the box [0, 1]^2, from output.txt, cut as CellGrid cuts
    it (cells a hair wider than h, the last ones clamped)."""
    inverse = 1 / (h * (1 + 1e-12))
    last = int(inverse)
    cells = Counter()
    for line in open(f"{work}/{folder}/output.txt"):
        x, y = map(float, line.split())
        cells[(min(int(x * inverse), last), min(int(y * inverse), last))] += 1
    return cells, last + 1


def balanced_cuts(counts, parts):
    """Cuts at the count quantiles, nearest to each (BlockDecomposition::balanced_cuts)."""
    before = [0]
    for n in counts:
        before.append(before[-1] + n)
    total, cuts = before[-1], [0] * (parts + 1)
    cuts[parts] = len(counts)
    for p in range(1, parts):
        target = total * p / parts
        c = bisect.bisect_left(before, target)
        c = min(c, len(counts))
        if c > 0 and target - before[c - 1] < before[c] - target:
            c -= 1
        cuts[p] = max(c, cuts[p - 1])
    return cuts


def strips_for(ranks, width, height):
    """The layout the load balancer picks (load_balancer.cpp)."""
    best, shortest = ranks, math.inf
    for strips in range(ranks, 0, -1):
        if ranks % strips:
            continue
        blocks = ranks // strips
        if (strips > width or blocks > height) and strips != ranks:
            continue
        length = (strips - 1) * height + (blocks - 1) * width
        if length < shortest:
            best, shortest = strips, length
    return best


class Blocks:
    """The cuts of run.json (`load_imbalance`), or those the load balancer would place for `ranks`
    on `cells`, with each block's owner, neighbours and halo as decomposition.cpp has them."""

    def __init__(self, size, column_cuts, row_cuts):
        self.size, self.column_cuts, self.row_cuts = size, column_cuts, row_cuts
        self.per_strip = len(row_cuts[0]) - 1
        self.ranks = (len(column_cuts) - 1) * self.per_strip

    @classmethod
    def placed(cls, cells, size, ranks):
        columns, rows = [0] * size, [0] * size
        for (c, r), n in cells.items():
            columns[c] += n
            rows[r] += n
        extent = lambda counts: (next(i for i, n in enumerate(counts) if n),
                                 size - next(i for i, n in enumerate(reversed(counts)) if n))
        (c0, c1), (r0, r1) = extent(columns), extent(rows)
        strips = strips_for(ranks, c1 - c0, r1 - r0)
        column_cuts = balanced_cuts(columns, strips)
        per_strip = [[0] * size for _ in range(strips)]
        for (c, r), n in cells.items():
            per_strip[bisect.bisect_right(column_cuts, c) - 1][r] += n
        blocks = ranks // strips
        row_cuts = [balanced_cuts(counts, blocks) if blocks > 1 else [0, size] for counts in per_strip]
        return cls(size, column_cuts, row_cuts)

    def block(self, rank):
        s, b = divmod(rank, self.per_strip)
        return self.column_cuts[s], self.column_cuts[s + 1], self.row_cuts[s][b], self.row_cuts[s][b + 1]

    def owner(self, column, row):
        s = bisect.bisect_right(self.column_cuts, column) - 1
        return s * self.per_strip + bisect.bisect_right(self.row_cuts[s], row) - 1

    def neighbours(self, rank):
        c0, c1, r0, r1 = self.block(rank)
        if c0 >= c1 or r0 >= r1:
            return []
        g = (max(c0 - 2, 0), min(c1 + 2, self.size), max(r0 - 2, 0), min(r1 + 2, self.size))
        found = []
        for other in range(self.ranks):
            o = self.block(other)
            if other != rank and o[0] < o[1] and o[2] < o[3] and o[0] < g[1] and o[1] > g[0] and o[2] < g[3] and o[3] > g[2]:
                found.append(other)
        return found

    def halo(self, rank, cells):
        """The particles of the cells around the block that others own: the copies it receives."""
        c0, c1, r0, r1 = self.block(rank)
        if c0 >= c1 or r0 >= r1:
            return 0
        ring = [(c, r) for c in range(max(c0 - 1, 0), min(c1 + 1, self.size))
                for r in (r0 - 1, r1) if 0 <= r < self.size]
        ring += [(c, r) for r in range(r0, r1) for c in (c0 - 1, c1) if 0 <= c < self.size]
        return sum(cells.get(cell, 0) for cell in ring)

    def owned(self, cells):
        """The particles of each rank's block."""
        per_rank = [0] * self.ranks
        for (c, r), n in cells.items():
            per_rank[self.owner(c, r)] += n
        return per_rank


def halo_copies(cells, blocks):
    """The copies a step sends: each cell's particles once to every other rank owning a cell
    around it."""
    copies = 0
    for (column, row), n in cells.items():
        mine = blocks.owner(column, row)
        around = {blocks.owner(c, r) for c in range(max(column - 1, 0), min(column + 2, blocks.size))
                  for r in range(max(row - 1, 0), min(row + 2, blocks.size))}
        copies += n * len(around - {mine})
    return copies


lines = ["", "## Ranks: a step's traffic, and what it would be at 64 and 1,024 ranks", "",
         "`mpirun --oversubscribe -np P sph-vis --case dam-break --h 0.000625 --dt 6.25e-6 --T 0.000625 --threads 1`",
         "(102,400 particles, 100 steps). 3 and 4 ranks share the 2 cores, so their rates say nothing; their counts",
         "are the figures. `run.json` (`exchanges`, summed over the ranks): a step has two exchanges, the particles",
         "(migration and halo copies) and the halo's densities, each one message to each block around a rank; one",
         "reaches every rank only after the cuts moved or a particle left the reach of the blocks around it.",
         "\"Counted from positions\": the halo copies of the final state (`output.txt`, the cuts of `run.json`), each",
         f"crossing once with its record and once with its density ({PARTICLE_BYTES} + {DENSITY_BYTES} bytes); the rest of the",
         "measured bytes are the particles that changed rank and the start's own exchanges of densities.", "",
         "| ranks (strips x blocks) | exchanges with every rank, of all (their bytes) | messages per step | bytes per step | "
         "counted from positions | halo share | particle-steps per second |",
         "| --- | --- | --- | --- | --- | --- | --- |"]
h = 0.000625
for ranks in (1, 2, 3, 4):
    r = report(f"ranks-{ranks}")
    traffic = r["exchanges"]
    # The halo copies of the final state, each crossing once with its record and once with its
    # density: the count the model below uses, set against the measured bytes (which also hold
    # the migrants and the states of the steps before).
    layout = r["load_imbalance"]
    cells, size = cells_of(f"ranks-{ranks}", h)
    counted = halo_copies(cells, Blocks(size, layout["column_cuts"], layout["row_cuts"]))
    lines.append(f"| {ranks} ({layout['strips']} x {layout['blocks_per_strip']}) | {traffic['with_every_rank']} of {traffic['count']} ({traffic['bytes_with_every_rank']:,}) | "
                 f"{traffic['messages_per_step']:.2f} | "
                 f"{traffic['bytes_per_step']:,.0f} | {counted * (PARTICLE_BYTES + DENSITY_BYTES):,} | "
                 f"{r['load_imbalance']['halo_fraction']:.3f} | {r['particle_steps_per_second']:.3g} |")

# The model at scale: the 1,000,000-particle dam break as it starts, cut by the load balancer's
# own rules for P ranks, and as plain strips for comparison.
million, size = cells_of("million", 0.0002)
count = sum(million.values())
occupied_columns = len({c for c, _ in million})
occupied_rows = len({r for _, r in million})
rate = statistics.median(report(f"scaling-1000000-1x1-{t}")["particle_steps_per_second"] for t in (1, 2, 3))
lines += ["", f"At scale, counted for the 1,000,000-particle dam break (h = 0.0002) as it starts: {count:,} particles in "
          f"{len(million):,} cells, {occupied_columns} columns by {occupied_rows} rows. Its cells are cut as the load "
          "balancer cuts them (its layout, or plain strips), and per rank and step, for the busiest rank: the messages "
          f"it sends in the two exchanges (one per neighbour in each), the {REDUCTIONS_PER_STEP} reductions (each log2 P "
          f"rounds), and the bytes its halo brings ({PARTICLE_BYTES} + {DENSITY_BYTES} per copy; migrants, a few per step, "
          f"left out). One core computes {rate:.3g} particle-steps per second at this size (1 x 1 above), so a step of the "
          "rank's particles and its halo takes the time in the last column.", "",
          "| layout | ranks | owned, busiest rank | halo, largest (share) | messages, most | reduction rounds | "
          "bytes in, most | compute per step |",
          "| --- | --- | --- | --- | --- | --- | --- | --- |"]
for ranks in (2, 64, 1024):
    rounds = REDUCTIONS_PER_STEP * math.ceil(math.log2(ranks))
    chosen = Blocks.placed(million, size, ranks)
    layouts = [("balancer's layout", chosen)]
    if chosen.per_strip > 1:
        per_column = [0] * size
        for (c, _), n in million.items():
            per_column[c] += n
        layouts.append(("strips", Blocks(size, balanced_cuts(per_column, ranks), [[0, size]] * ranks)))
    for name, blocks in layouts:
        owned = blocks.owned(million)
        halo = [blocks.halo(r, million) for r in range(ranks)]
        busiest = max(range(ranks), key=lambda r: owned[r] + halo[r])
        messages = max(2 * len(blocks.neighbours(r)) for r in range(ranks))
        empty = sum(1 for r in range(ranks) if owned[r] == 0)
        label = f"{len(blocks.column_cuts) - 1} x {blocks.per_strip} ({name})" + (f", {empty} ranks own nothing" if empty else "")
        compute = (owned[busiest] + halo[busiest]) / rate
        if name == "balancer's layout":
            last_compute, last_rounds = compute, rounds
        lines.append(f"| {label} | {ranks:,} | {owned[busiest]:,} | {max(halo):,} ({max(halo) / max(owned[busiest], 1):.0%}) | "
                     f"{messages} | {rounds} | {max(halo) * (PARTICLE_BYTES + DENSITY_BYTES):,} | "
                     f"{1e3 * compute:.3g} ms |")
# What ends the scaling first is the latency, not the bytes: tens of kilobytes cross in
# microseconds, while every reduction round waits for a message.
lines += ["", f"At 1,024 ranks a step computes for {1e6 * last_compute:.0f} µs, and its reductions take {last_rounds} rounds "
          f"of latency: at 1 to 2 µs a round (a cluster's network, an assumption: not measured here) that is "
          f"{last_rounds} to {2 * last_rounds} µs, {last_rounds / (1e6 * last_compute):.0%} to "
          f"{2 * last_rounds / (1e6 * last_compute):.0%} of the computing. "
          + ("A million particles are too few for 1,024 ranks; the latency, not the bytes, stops them."
             if last_rounds >= 0.25 * 1e6 * last_compute else "Both the bytes and the latency stay small beside it.")]

# Frames: every particle travels to rank 0, which renders it and writes its .vtp alone.
on = [report(f"insitu-on-{t}")["rendering"] for t in range(1, 6)]
figure = lambda key: statistics.median(r[key] for r in on)
render = figure("seconds_per_frame_render") + figure("seconds_per_frame_readback")
encode = figure("seconds_per_frame_encode") + figure("seconds_per_frame_png_write") + figure("seconds_per_vtp")
per_particle = max(render, encode) / 102400
# Steps per frame that one more rank needs for frames to keep up: the solver's time between
# frames, k N / (P rate), against rank 0's N x per_particle.
steps_per_rank = rate * per_particle
lines += ["", "Frames gather every particle to rank 0 ({} bytes each: {:.0f} MB a frame at 1,000,000 particles), which"
          .format(GATHERED_BYTES, GATHERED_BYTES * 1e6 / 1e6),
          f"renders them and writes the `.vtp` alone. Measured above at 102,400 particles, its render thread takes "
          f"{1e3 * render:.0f} ms a frame and its encoder {1e3 * encode:.0f} ms, so rank 0's frame work is "
          f"{1e6 * per_particle:.2f} µs per particle, against {1e6 / rate:.3f} µs for a particle-step on one core. "
          f"With a frame every k steps on P ranks, the solver spends k N / (P {rate:.3g}/s) between frames and rank 0 "
          f"needs N x {1e6 * per_particle:.2f} µs for one: frames keep the solver's pace only while P <= k / "
          f"{steps_per_rank:.1f}, whatever N (P <= {50 / steps_per_rank:.1f} at a frame every 50 steps). Beyond that the "
          "run waits for rank 0. What replaces the gather: every rank writes its own `.vtp` piece of a `.pvtp` (the file work "
          "falls as 1 / P; Debian's VTK has the writer, `vtkXMLPPolyDataWriter`), and renders its own particles "
          "into an image of the whole frame; the images are composited by depth (sort-last: a reduction of colour "
          "and depth buffers over the ranks, log2 P rounds of one image; VTK's RenderingParallel module does it but "
          "is not in Debian's VTK 9.1), so that rank 0 receives an image, not the particles."]
print("\n".join(lines))
