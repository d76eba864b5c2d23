#!/usr/bin/env python3
"""The "Ranks" section of docs/benchmarks.md, from the runs scripts/benchmarks.sh made in WORK:

- ranks-P (P = 1 to 4): the dam break refined to 102,400 particles, 100 steps, with output.txt;
- million: the 1,000,000-particle dam break after one step, with output.txt;
- insitu-on-*: the 102,400-particle run with a frame every 50 steps;
- scaling-1000000-1x1-*: the 1,000,000-particle rate on one core.

It measures a step's traffic on up to 4 ranks, checks a count of it from the particles' positions
against that measurement, and applies the same count to 64 and 1,024 ranks at 1,000,000 particles,
for strips and for rectangles (the layouts the load balancer chooses among). Prints markdown lines."""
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
    """Particles per cell (column, row) of side h in the box [0, 1]^2, from output.txt."""
    cells = Counter()
    for line in open(f"{work}/{folder}/output.txt"):
        x, y = map(float, line.split())
        cells[(min(int(x / h), round(1 / h) - 1), min(int(y / h), round(1 / h) - 1))] += 1
    return cells


def owner_of(decomposition):
    """The rank owning cell (column, row) under the cuts run.json reports."""
    column_cuts, row_cuts = decomposition["column_cuts"], decomposition["row_cuts"]
    per_strip = decomposition["blocks_per_strip"]

    def owner(column, row):
        strip = next(s for s in range(len(column_cuts) - 1) if column < column_cuts[s + 1])
        block = next(b for b in range(per_strip) if row < row_cuts[strip][b + 1])
        return strip * per_strip + block
    return owner


def halo_copies(cells, owner, columns, rows):
    """The copies a step sends: each cell's particles once to every other rank owning a cell
    around it."""
    copies = 0
    for (column, row), n in cells.items():
        mine = owner(column, row)
        around = {owner(c, r) for c in range(max(column - 1, 0), min(column + 2, columns))
                  for r in range(max(row - 1, 0), min(row + 2, rows))}
        copies += n * len(around - {mine})
    return copies


def strip_halo(cells, cuts):
    """Per rank, the particles its strip receives as halo copies: those of the column on either
    side of it that another rank owns."""
    per_column = Counter()
    for (column, _), n in cells.items():
        per_column[column] += n
    halo = []
    for r in range(len(cuts) - 1):
        if cuts[r] == cuts[r + 1]:
            halo.append(0)
            continue
        halo.append(sum(per_column[c] for c in (cuts[r] - 1, cuts[r + 1]) if 0 <= c < cuts[-1]))
    return halo


def quantile_cuts(per_column, ranks):
    """Cuts at the count quantiles, as the load balancer places them."""
    total, before, cuts, c = sum(per_column), 0, [0], 0
    for r in range(1, ranks):
        while c < len(per_column) and before + per_column[c] <= total * r / ranks:
            before += per_column[c]
            c += 1
        cuts.append(max(c, cuts[-1]))
    return cuts + [len(per_column)]


lines = ["", "## Ranks: a step's traffic, and what it would be at 64 and 1,024 ranks", "",
         "`mpirun --oversubscribe -np P sph-vis --case dam-break --h 0.000625 --dt 6.25e-6 --T 0.000625 --threads 1`",
         "(102,400 particles, 100 steps). 3 and 4 ranks share the 2 cores, so their rates say nothing; their counts",
         "are the figures. `run.json` (`exchanges`, summed over the ranks): a step has two exchanges, the particles",
         "(migration and halo copies) and the halo's densities, each one message to each block around a rank; one",
         "reaches every rank only after the cuts moved or a particle left the reach of the blocks around it.",
         "\"Counted from positions\": the halo copies of the final state (`output.txt`, the cuts of `run.json`), each",
         f"crossing once with its record and once with its density ({PARTICLE_BYTES} + {DENSITY_BYTES} bytes); the rest of the",
         "measured bytes are the particles that changed rank.", "",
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
    counted = halo_copies(cells_of(f"ranks-{ranks}", h), owner_of(layout), round(1 / h), round(1 / h))
    lines.append(f"| {ranks} ({layout['strips']} x {layout['blocks_per_strip']}) | {traffic['with_every_rank']} of {traffic['count']} ({traffic['bytes_with_every_rank']:,}) | "
                 f"{traffic['messages_per_step']:.2f} | "
                 f"{traffic['bytes_per_step']:,.0f} | {counted * (PARTICLE_BYTES + DENSITY_BYTES):,} | "
                 f"{r['load_imbalance']['halo_fraction']:.3f} | {r['particle_steps_per_second']:.3g} |")

# The model at scale: the 1,000,000-particle dam break's occupied cells, shared by P ranks.
million = cells_of("million", 0.0002)
count = sum(million.values())
columns = [0] * 5000
for (column, _), n in million.items():
    columns[column] += n
occupied_columns = sum(1 for n in columns if n)
rows = {row for _, row in million}
per_cell = count / len(million)
rate = statistics.median(report(f"scaling-1000000-1x1-{t}")["particle_steps_per_second"] for t in (1, 2, 3))
lines += ["", f"At scale, counted for the 1,000,000-particle dam break (h = 0.0002) as it starts: {count:,} particles in "
          f"{len(million):,} cells, {occupied_columns} columns by {len(rows)} rows, {per_cell:.2f} per cell. Per rank and "
          f"step: the messages it sends in the two exchanges, the {REDUCTIONS_PER_STEP} reductions (each log2 P rounds), and "
          f"the bytes its halo brings ({PARTICLE_BYTES} + {DENSITY_BYTES} per copy; migrants, a few per step, left out). "
          f"Rectangles: a grid of px x py equal blocks of the occupied cells, a halo of their ring of cells, "
          f"8 neighbours. One core computes {rate:.3g} particle-steps per second at this size (1 x 1 above), so a "
          "step of N / P particles (and its halo) takes the time in the last column.", "",
          "| layout | ranks | owned per rank | halo per rank (share) | messages | reduction rounds | bytes in | "
          "compute per step |",
          "| --- | --- | --- | --- | --- | --- | --- | --- |"]
for ranks in (2, 64, 1024):
    owned = count / ranks
    rounds = REDUCTIONS_PER_STEP * math.ceil(math.log2(ranks))
    if ranks > occupied_columns:
        lines.append(f"| strips | {ranks:,} | {owned:,.0f} | impossible: {occupied_columns} columns | | | | |")
    else:
        halo = max(strip_halo(million, quantile_cuts(columns, ranks)))
        lines.append(f"| strips | {ranks:,} | {owned:,.0f} | {halo:,} ({halo / owned:.0%}) | 4 | {rounds} | "
                     f"{halo * (PARTICLE_BYTES + DENSITY_BYTES):,} | {1e3 * (owned + halo) / rate:.3g} ms |")
    px = min((d for d in range(1, ranks + 1) if ranks % d == 0), key=lambda d: abs(d - math.sqrt(ranks)))
    py = ranks // px
    a, b = occupied_columns / px, len(rows) / py
    # The busiest block: an inner one, or for a grid one block wide, one with neighbours on both
    # of its long sides. Its halo is the ring of cells around it where blocks lie.
    sides_x, sides_y = min(px - 1, 2), min(py - 1, 2)
    halo = (sides_x * b + sides_y * a + sides_x * sides_y) * per_cell
    neighbours = sides_x + sides_y + sides_x * sides_y
    lines.append(f"| {px} x {py} rectangles | {ranks:,} | {owned:,.0f} | {halo:,.0f} ({halo / owned:.0%}) | "
                 f"{2 * neighbours} | {rounds} | {halo * (PARTICLE_BYTES + DENSITY_BYTES):,.0f} | "
                 f"{1e3 * (owned + halo) / rate:.3g} ms |")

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
