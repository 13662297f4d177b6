#!/usr/bin/env bash
# End-to-end `unilips run` speed and peak memory (BENCHMARK.md "End to end"): simulates the urban
# demo drive with N frames (default 100; seed 1) unless DRIVE is given, runs the whole pipeline
# with /usr/bin/time -v, and prints per-stage seconds and frames/s from metrics.json, the wall
# time and the peak resident memory.
#   bench/end_to_end.sh [FRAMES] [DRIVE] [extra `unilips run` options...]
# The dense scans are not written (densify.write_scans: false, 12 MB per frame of disk traffic);
# pass a --config to change that. Ground-truth scoring is part of the wall time, not always of
# the stage it scores (the static map's SA / DA, about 3.5 s of 1000 frames, follows its timer).
# REPEAT=N runs it N times in a row (default 1) and prints each run's wall time, frames/s and peak,
# then the median and range (this machine's speed drifts by 20-30 % from minute to minute); the
# stage table is the last run's.
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-100}
drive=${2:-}
shift $(( $# > 2 ? 2 : $# )) || true
U=${UNILIPS:-build/apps/unilips/unilips}
work=${WORK:-/tmp/unilips_bench_e2e}
mkdir -p "$work"
if [ -z "$drive" ]; then
  drive=$work/sim$frames
  [ -d "$drive" ] || "$U" simulate --frames "$frames" --seed 1 --out "$drive" > /dev/null 2>&1
fi
printf 'densify:\n  write_scans: false\n' > "$work/config.yaml"
repeat=${REPEAT:-1}
for ((k = 1; k <= repeat; ++k)); do
  # The previous run's folder goes first: with it in place, `--overwrite` would delete it at the
  # end of the timed run (300 MB of files per 100 frames), which is not the pipeline's work.
  rm -rf "$work/run"
  /usr/bin/time -v "$U" run --input "$drive" --out "$work/run" --overwrite \
    --config "$work/config.yaml" "$@" > "$work/stdout.txt" 2> "$work/time.txt"
  python3 - "$work" "$k" <<'PY'
import json, re, sys
work, k = sys.argv[1], int(sys.argv[2])
t = open(f"{work}/time.txt").read()
wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", t).group(1)
parts = [float(p) for p in wall.split(":")]
wall_s = parts[-1] + 60 * parts[-2] + (3600 * parts[-3] if len(parts) > 2 else 0)
rss_mb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1)) / 1024
frames = len(open(f"{work}/run/poses/odometry.txt").readlines())
mode = "w" if k == 1 else "a"
with open(f"{work}/runs.txt", mode) as f:
    f.write(f"{frames} {wall_s} {rss_mb}\n")
PY
done
python3 - "$work" <<'PY'
import json, statistics, sys
work = sys.argv[1]
runs = [l.split() for l in open(f"{work}/runs.txt")]
frames = int(runs[0][0])
walls = [float(r[1]) for r in runs]
peaks = [float(r[2]) for r in runs]
for i, (w, p) in enumerate(zip(walls, peaks), 1):
    print(f"{frames} frames: wall {w:.1f} s = {frames / w:.2f} frames/s, peak RSS {p:.0f} MB"
          + (f" (run {i} of {len(runs)})" if len(runs) > 1 else ""))
if len(runs) > 1:
    med = statistics.median(walls)
    print(f"median of {len(runs)}: wall {med:.1f} s = {frames / med:.2f} frames/s "
          f"(range {frames / max(walls):.2f}-{frames / min(walls):.2f}), "
          f"peak RSS {statistics.median(peaks):.0f} MB (range {min(peaks):.0f}-{max(peaks):.0f})")
m = json.load(open(f"{work}/run/metrics.json"))
order = ["odometry", "mos_init", "mapping", "static_map", "lifting", "fusion", "accumulation",
         "propagation", "iwu", "boxes", "densify"]
for stage in order:
    v = m.get(f"runtime.{stage}_s")
    if isinstance(v, (int, float)) and v >= 0.01:
        indent = "    " if stage in ("accumulation", "propagation", "iwu") else "  "
        print(f"{indent}{stage:<14} {v:7.2f} s  {frames / v:8.1f} frames/s")
PY
