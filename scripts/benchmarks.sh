#!/usr/bin/env bash
# Writes docs/benchmarks.md: Google Benchmark medians of the core loops and hyperfine timings of
# whole runs, with the machine and build noted. Needs a release build (cmake --preset release) and
# hyperfine (Debian package). Other builds of sph-vis can be compared with this one, runs
# alternated: BASELINE=path/to/sph-vis (another commit; BASELINE_NAME names it in the table),
# NATIVE=path/to/sph-vis (this commit configured with -DSPH_NATIVE=ON).
set -euo pipefail
cd "$(dirname "$0")/.."
build=build/release
out=docs/benchmarks.md
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$build/sph-bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_format=json >"$work/bench.json" 2>/dev/null
# One snapshot's outputs: its .vtp file, and its frame rendered and read back (on a private Xvfb).
"$build/sph-bench-output" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_format=json >"$work/bench-output.json" 2>/dev/null

hyperfine --warmup 1 --runs 5 --export-json "$work/runs.json" \
  -n "block-drop, T = 2 (651 particles, 20,000 steps)" \
  "$build/sph-vis --case block-drop --quiet --output $work/block-drop" \
  -n "dam break refined to 102,400 particles, 200 steps" \
  "$build/sph-vis --case dam-break --h 0.000625 --dt 6.25e-6 --T 0.00125 --quiet --output $work/dam-break" \
  >/dev/null

# Scaling: 1 rank on 1 core, 1 rank with 2 threads, 2 ranks, alternated, at three sizes of the
# refined dam break; particle-steps per second from run.json (start-up excluded).
# HWLOC_COMPONENTS=-gl: mpirun's hwloc would open X displays :0 to :9, where a server that goes
# away ends the job (see tests/command.hpp).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 HWLOC_COMPONENTS=-gl
layouts=("1x1=--bind-to core -np 1" "1x2=--bind-to none -np 1" "2x1=--bind-to core -np 2")
# particles=h dt T trials
sizes=("102400=0.000625 6.25e-6 0.0025 5" "409600=0.0003125 3.125e-6 0.0003125 3" "1000000=0.0002 2e-6 0.0001 3")
for size in "${sizes[@]}"; do
  read -r h dt T trials <<<"${size#*=}"
  for trial in $(seq "$trials"); do
    for layout in "${layouts[@]}"; do
      name=${layout%%=*}
      # shellcheck disable=SC2086  # the layout is mpirun's words
      mpirun --oversubscribe ${layout#*=} "$build/sph-vis" --case dam-break --h "$h" --dt "$dt" --T "$T" \
        --threads "${name#*x}" --quiet --outputs energy positions --output "$work/scaling-${size%%=*}-$name-$trial"
    done
  done
done

# Ranks: a step's traffic on 1 to 4 ranks (3 and 4 oversubscribe the 2 cores: counts, not rates),
# and the 1,000,000-particle dam break after one step, whose cells scripts/rank_cost_model.py
# shares among 64 and 1,024 ranks.
for ranks in 1 2 3 4; do
  mpirun --oversubscribe --bind-to none -np "$ranks" "$build/sph-vis" --case dam-break --h 0.000625 --dt 6.25e-6 \
    --T 0.000625 --threads 1 --quiet --outputs energy positions --output "$work/ranks-$ranks"
done
"$build/sph-vis" --case dam-break --h 0.0002 --dt 2e-6 --T 2e-6 --threads 1 --quiet --outputs positions \
  --output "$work/million"

# In-situ output: the same run with frames, .vtp and the energy plot against the run with no output
# but energy.txt and output.txt, alternated; times from run.json.
for trial in 1 2 3 4 5; do
  "$build/sph-vis" --case dam-break --h 0.000625 --dt 6.25e-6 --T 0.0025 --quiet \
    --outputs energy positions --output "$work/insitu-off-$trial"
  "$build/sph-vis" --case dam-break --h 0.000625 --dt 6.25e-6 --T 0.0025 --quiet \
    --frame-every 50 --frame-size 1024x1024 --output "$work/insitu-on-$trial"
done

# Frames at the solver's pace: the block drop with 401 frames at 1024 x 1024, with only
# energy.png, and with neither, whole processes alternated (Xvfb start included).
TIMEFORMAT=%R
for trial in 1 2 3; do
  for kind in plain plot frames; do
    case $kind in
      plain) extra=(--outputs energy positions) ;;
      plot) extra=() ;;
      frames) extra=(--frame-every 50 --frame-size 1024x1024) ;;
    esac
    { time "$build/sph-vis" --case block-drop "${extra[@]}" --quiet --output "$work/pace-$kind-$trial" ; } \
      2>"$work/pace-$kind-$trial.seconds"
  done
done

# Builds compared: this one, and BASELINE and NATIVE when given, alternated; the block drop as a
# whole process, and the refined dam break's rate from run.json. On one core (taskset), so that a
# build with threads and one without compare the same work.
builds=("this commit=$build/sph-vis")
[ -z "${BASELINE:-}" ] || builds+=("${BASELINE_NAME:-the baseline build}=$BASELINE")
[ -z "${NATIVE:-}" ] || builds+=("this commit, -DSPH_NATIVE=ON=$NATIVE")
printf '%s\n' "${builds[@]}" >"$work/builds.txt"
for trial in 1 2 3; do
  for k in "${!builds[@]}"; do
    binary=${builds[$k]##*=}
    { time taskset -c 0 "$binary" --case block-drop --outputs energy positions --quiet \
      --output "$work/build-$k-drop-$trial" ; } 2>"$work/build-$k-drop-$trial.seconds"
    taskset -c 0 "$binary" --case dam-break --h 0.000625 --dt 6.25e-6 --T 0.0025 --quiet --outputs energy positions \
      --output "$work/build-$k-dam-$trial"
  done
done

python3 - "$work" "$out" <<'PY'
import json, platform, statistics, subprocess, sys
work, out = sys.argv[1], sys.argv[2]


def compared(with_values, without_values, unit):
    """The difference of two sets of runs, or why there is none to quote: on this shared machine a
    difference of medians smaller than the spread of either set is noise."""
    difference = statistics.median(with_values) - statistics.median(without_values)
    spread = max(max(with_values) - min(with_values), max(without_values) - min(without_values))
    if abs(difference) <= spread:
        return (f"not measurable here ({difference:+.3g} {unit} between the medians, "
                f"runs spread over {spread:.3g} {unit})")
    return f"{difference:+.3g} {unit} ({100 * difference / statistics.median(without_values):+.1f} %)"
bench = json.load(open(f"{work}/bench.json"))
runs = json.load(open(f"{work}/runs.json"))
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
lines = ["# Benchmarks", "",
         f"Generated by `scripts/benchmarks.sh` on {cpu} ({bench['context']['num_cpus']} cores), "
         f"build type Release, {platform.platform()}. Medians of repeated runs; this machine is shared and noisy, "
         "so compare ratios measured in the same run.", "",
         "## Core loops (Google Benchmark, `build/release/sph-bench`)", "",
         "Dam break refined to h = 0.000625 (102,400 particles), state after 100 steps.", "",
         "| benchmark | median time | items per second |", "| --- | --- | --- |"]
for b in bench["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    lines.append(f"| {b['run_name']} | {b['real_time']:.4g} {b['time_unit']} | {b.get('items_per_second', 0):.3g} |")
lines += ["", "items are particles for one pass (grid build, density, forces), particle-steps for a step or a run.", "",
          "## One snapshot's outputs (Google Benchmark, `build/release/sph-bench-output`)", "",
          "The block drop (651 particles) and the refined dam break (102,400), each after 100 steps: the `.vtp` file",
          "(LZ4, written into a temporary folder), and the frame at 1024 x 1024 rendered and read back. Wall and CPU",
          "time of the calling thread.", "",
          "| benchmark | median time | CPU time | file size |", "| --- | --- | --- | --- |"]
for b in json.load(open(f"{work}/bench-output.json"))["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    size = f"{b['bytes'] / 1e6:.3g} MB" if "bytes" in b else "-"
    lines.append(f"| {b['run_name']} | {b['real_time']:.3g} {b['time_unit']} | {b['cpu_time']:.3g} {b['time_unit']} | {size} |")
lines += ["",
          "## Whole runs (hyperfine, `sph-vis` with its output files and its default threads)", "",
          "| run | median wall time (range) | particle-steps per second |", "| --- | --- | --- |"]
for r, particle_steps in zip(runs["results"], [651 * 20000, 102400 * 200]):
    lines.append(f"| {r['command']} | {r['median']:.3f} s ({min(r['times']):.3f} to {max(r['times']):.3f}) | "
                 f"{particle_steps / r['median']:.3g} |")
lines += ["", "## Scaling on ranks and threads (dam break refined)", "",
          "`mpirun --bind-to core -np 1 sph-vis --threads 1` (1 x 1), `mpirun --bind-to none -np 1 sph-vis --threads 2`",
          "(1 x 2) and `mpirun --bind-to core -np 2 sph-vis --threads 1` (2 x 1), alternated; particle-steps per second",
          "as `run.json` reports it (MPI start-up and the initial state excluded). Every layout writes the same files.", ""]
layouts = ("1x1", "1x2", "2x1")
for particles, steps, trials in ((102400, 400, 5), (409600, 100, 3), (1000000, 50, 3)):
    lines += [f"{particles:,} particles, {steps} steps, {trials} runs of each:", "",
              "| ranks x threads | median particle-steps per second (range) | speed-up over 1 x 1 |",
              "| --- | --- | --- |"]
    rates = {}
    for layout in layouts:
        reports = [json.load(open(f"{work}/scaling-{particles}-{layout}-{t}/run.json")) for t in range(1, trials + 1)]
        rates[layout] = [r["particle_steps_per_second"] for r in reports]
    for layout in layouts:
        median = statistics.median(rates[layout])
        lines.append(f"| {layout.replace('x', ' x ')} | {median:.3g} ({min(rates[layout]):.3g} to "
                     f"{max(rates[layout]):.3g}) | {median / statistics.median(rates['1x1']):.2f} |")
    lines += ["", "2 threads against 1: " + compared(rates["1x2"], rates["1x1"], "per second") + "; 2 ranks against 1: "
              + compared(rates["2x1"], rates["1x1"], "per second") + ".", ""]
off = [json.load(open(f"{work}/insitu-off-{t}/run.json")) for t in range(1, 6)]
on = [json.load(open(f"{work}/insitu-on-{t}/run.json")) for t in range(1, 6)]
walls_off = [r["wall_time_s"] for r in off]
walls_on = [r["wall_time_s"] for r in on]
rendering = lambda key: statistics.median(r["rendering"][key] for r in on)
lines += ["", "## In-situ output (1 rank, dam break refined to 102,400 particles, 400 steps, 1024 x 1024)", "",
          "`--frame-every 50` (9 snapshots: frame, `.vtp`, and `energy.png` at the end) against the same run writing only",
          "`energy.txt` and `output.txt`; five runs each, alternated, `run.json` figures.", "",
          f"Rendering mode: {on[0]['rendering']['mode']}.", "",
          "| figure | value |", "| --- | --- |",
          f"| run without frames (median, range) | {statistics.median(walls_off):.3f} s ({min(walls_off):.3f} to {max(walls_off):.3f}) |",
          f"| run with frames every 50 steps (median, range) | {statistics.median(walls_on):.3f} s ({min(walls_on):.3f} to {max(walls_on):.3f}) |",
          f"| in-situ overhead | {compared(walls_on, walls_off, 's')} |",
          f"| solver's wait for the output thread | {rendering('seconds_waiting_for_output'):.3f} s |",
          f"| one frame: render | {1000 * rendering('seconds_per_frame_render'):.1f} ms |",
          f"| one frame: read-back | {1000 * rendering('seconds_per_frame_readback'):.1f} ms |",
          f"| one frame: PNG encoding | {1000 * rendering('seconds_per_frame_encode'):.1f} ms |",
          f"| one frame: PNG write | {1000 * rendering('seconds_per_frame_png_write'):.1f} ms |",
          f"| one `.vtp` write | {1000 * rendering('seconds_per_vtp'):.1f} ms |",
          f"| energy plot | {1000 * rendering('seconds_per_energy_plot'):.1f} ms |"]
pace = {kind: [float(open(f"{work}/pace-{kind}-{t}.seconds").read().split()[-1]) for t in (1, 2, 3)]
        for kind in ("plain", "plot", "frames")}
best = {kind: min(times) for kind, times in pace.items()}
frames_report = json.load(open(f"{work}/pace-frames-{min(range(3), key=lambda t: pace['frames'][t]) + 1}/run.json"))
figure = lambda key: frames_report["rendering"][key]
lines += ["", "## Frames at the solver's pace (block drop, 1 rank, 1024 x 1024)", "",
          "Whole processes, three of each alternated, best of three: `--frame-every 50` (401 frames and `.vtp` files,",
          "and `energy.png`), the default outputs with no frames (`energy.png` only), and `--outputs energy positions`.", "",
          f"Rendering mode: {frames_report['rendering']['mode']}, {int(figure('encoder_threads'))} encoder thread(s).", "",
          "| run | best (all three) | against no frames and no plot |", "| --- | --- | --- |"]
for kind, label in (("plain", "no frames, no plot"), ("plot", "`energy.png` only"), ("frames", "401 frames")):
    times = ", ".join(f"{t:.2f}" for t in pace[kind])
    lines.append(f"| {label} | {best[kind]:.2f} s ({times}) | {best[kind] / best['plain']:.2f} x |")
lines += ["", "Per frame in the best run with frames (`run.json`; the render thread renders and reads back, the encoders",
          "write the PNG and the `.vtp`, so these overlap each other and the solver):", "",
          "| figure | value |", "| --- | --- |",
          f"| render | {1000 * figure('seconds_per_frame_render'):.1f} ms |",
          f"| read-back | {1000 * figure('seconds_per_frame_readback'):.1f} ms |",
          f"| PNG encoding | {1000 * figure('seconds_per_frame_encode'):.1f} ms |",
          f"| PNG write | {1000 * figure('seconds_per_frame_png_write'):.1f} ms |",
          f"| `.vtp` write | {1000 * figure('seconds_per_vtp'):.1f} ms |",
          f"| solver's wait for the outputs | {figure('seconds_waiting_for_output'):.2f} s |"]
builds = [line.rstrip("\n").rsplit("=", 1)[0] for line in open(f"{work}/builds.txt")]
lines += ["", "## Builds compared (1 rank on one core, `taskset -c 0`)", "",
          "Three runs of each build, alternated: the block drop (T = 2, `--outputs energy positions`) as a whole",
          "process, best of three, and the dam break refined to 102,400 particles (400 steps), median particle-steps",
          "per second from `run.json`. Every build gives the same files.", "",
          "| build | block drop, best (all three) | 102,400 particles: particle-steps per second (range) |",
          "| --- | --- | --- |"]
for k, name in enumerate(builds):
    drop = [float(open(f"{work}/build-{k}-drop-{t}.seconds").read().split()[-1]) for t in (1, 2, 3)]
    rate = [json.load(open(f"{work}/build-{k}-dam-{t}/run.json"))["particle_steps_per_second"] for t in (1, 2, 3)]
    lines.append(f"| {name} | {min(drop):.2f} s ({', '.join(f'{t:.2f}' for t in drop)}) | "
                 f"{statistics.median(rate):.3g} ({min(rate):.3g} to {max(rate):.3g}) |")
open(out, "w").write("\n".join(lines) + "\n")
PY
python3 scripts/rank_cost_model.py "$work" >>"$out"
echo "wrote $out" >&2
