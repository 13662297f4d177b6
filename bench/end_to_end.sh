#!/usr/bin/env bash
# End-to-end `unilips run` speed and peak memory (BENCHMARK.md "End to end"): simulates the urban
# demo drive with N frames (default 100; seed 1) unless DRIVE is given, runs the whole pipeline
# with /usr/bin/time -v, and prints per-stage seconds and frames/s from metrics.json, the wall
# time and the peak resident memory.
#   bench/end_to_end.sh [FRAMES] [DRIVE] [extra `unilips run` options...]
# The dense scans are not written (densify.write_scans: false, 12 MB per frame of disk traffic);
# pass a --config to change that. Ground-truth scoring is part of each stage's time.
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
# The previous run's folder goes first: with it in place, `--overwrite` would delete it at the
# end of the timed run (300 MB of files per 100 frames), which is not the pipeline's work.
rm -rf "$work/run"
/usr/bin/time -v "$U" run --input "$drive" --out "$work/run" --overwrite --config "$work/config.yaml" "$@" \
  > "$work/stdout.txt" 2> "$work/time.txt"
python3 - "$work" <<'PY'
import json, re, sys
work = sys.argv[1]
m = json.load(open(f"{work}/run/metrics.json"))
t = open(f"{work}/time.txt").read()
wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", t).group(1)
parts = [float(p) for p in wall.split(":")]
wall_s = parts[-1] + 60 * parts[-2] + (3600 * parts[-3] if len(parts) > 2 else 0)
rss_mb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1)) / 1024
frames = len(open(f"{work}/run/poses/odometry.txt").readlines())
print(f"{frames} frames: wall {wall_s:.1f} s = {frames / wall_s:.2f} frames/s, peak RSS {rss_mb:.0f} MB")
order = ["odometry", "mos_init", "mapping", "static_map", "lifting", "fusion", "accumulation",
         "propagation", "iwu", "boxes", "densify"]
for stage in order:
    v = m.get(f"runtime.{stage}_s")
    if isinstance(v, (int, float)) and v >= 0.01:
        indent = "    " if stage in ("accumulation", "propagation", "iwu") else "  "
        print(f"{indent}{stage:<14} {v:7.2f} s  {frames / v:8.1f} frames/s")
PY
