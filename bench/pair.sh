#!/usr/bin/env bash
# Two `unilips` binaries compared on one drive at the same time (BENCHMARK.md "A against B at
# the same time"): A pinned to core 0 and B to core 1, then swapped, ROUNDS times. This machine's
# speed drifts by 20-50 % between minutes, so runs one after the other compare the minutes as
# much as the binaries; run side by side, both meet the same machine. Each run has one core
# (TBB and f_mos's thread included), so the figures are about twice a two-core run's.
#   bench/pair.sh ROUNDS BIN_A BIN_B DRIVE [CONFIG]
# CONFIG defaults to the end-to-end benchmark's (densify.write_scans: false). Prints, per run,
# the binary, its core, the wall / user / system seconds, the peak resident memory and the
# stages' seconds (metrics.json), then per binary the median wall time, and B's wall time
# against A's per pair and their geometric mean.
set -euo pipefail
if [ $# -lt 4 ]; then
  echo "usage: bench/pair.sh ROUNDS BIN_A BIN_B DRIVE [CONFIG]" >&2
  exit 2
fi
rounds=$1 a=$2 b=$3 drive=$4
work=${WORK:-/tmp/unilips_bench_pair}
mkdir -p "$work"
config=${5:-$work/config.yaml}
[ $# -ge 5 ] || printf 'densify:\n  write_scans: false\n' > "$config"
for bin in "$a" "$b"; do
  [ -x "$bin" ] || { echo "bench/pair.sh: $bin is not an executable" >&2; exit 2; }
done
[ -d "$drive" ] || { echo "bench/pair.sh: no drive folder $drive" >&2; exit 2; }
: > "$work/runs.txt"

one() {  # one NAME BIN CORE: a whole run pinned to CORE, its line appended to runs.txt
  local name=$1 bin=$2 core=$3 out=$work/run_$1
  rm -rf "$out"
  taskset -c "$core" /usr/bin/time -f "%e %U %S %M" "$bin" run --input "$drive" --out "$out" \
    --config "$config" > "$work/$name.stdout" 2> "$work/$name.time" || {
    echo "bench/pair.sh: run $name ($bin) failed; its output: $work/$name.time" >&2
    return 1
  }
  python3 - "$name" "$core" "$out" "$work" <<'PY'
import json, sys
name, core, out, work = sys.argv[1:]
wall, user, sys_s, kb = open(f"{work}/{name}.time").read().split("\n")[-2].split()
m = json.load(open(f"{out}/metrics.json"))
stages = " ".join(f"{k[8:-2]} {m[k]:.1f}" for k in sorted(m)
                  if k.startswith("runtime.") and k.endswith("_s") and "per_s" not in k
                  and m[k] >= 0.5)
with open(f"{work}/runs.txt", "a") as f:
    f.write(f"{name} {core} {wall} {user} {sys_s} {int(kb) // 1024} {stages}\n")
PY
}

for ((i = 1; i <= rounds; ++i)); do
  for core_a in 0 1; do
    one A "$a" "$core_a" &
    pid=$!
    one B "$b" $((1 - core_a))
    wait "$pid"
    tail -2 "$work/runs.txt" | sort | while read -r name core wall user sys_s mb stages; do
      printf '%s (core %s): wall %s s, user %s s, system %s s, peak %s MB; %s\n' \
        "$name" "$core" "$wall" "$user" "$sys_s" "$mb" "$stages"
    done
  done
done
python3 - "$work/runs.txt" <<'PY'
import math, statistics, sys
runs = [l.split()[:6] for l in open(sys.argv[1])]
for name in ("A", "B"):
    walls = [float(r[2]) for r in runs if r[0] == name]
    print(f"{name}: median wall {statistics.median(walls):.1f} s over {len(walls)} runs")
# B / A per run pair (the same minutes, the two cores), and their geometric mean: over the
# swapped pairs each binary had each core equally often.
pairs = [sorted(runs[i:i + 2]) for i in range(0, len(runs) - 1, 2)]  # A first, then B
ratios = [float(b[2]) / float(a[2]) for a, b in pairs]
print("B / A wall per pair: " + " ".join(f"{q:.3f}" for q in ratios)
      + f"; geometric mean {math.exp(sum(map(math.log, ratios)) / len(ratios)):.3f}")
PY
