#!/usr/bin/env bash
# The benchmark pipeline end to end at a tiny size, so it cannot rot: sph_bench -> JSON -> CSV, README
# tables and figures. Usage: bench_pipeline.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$build/bin/sph-naive" --list > "$work/registry.tsv"
"$build/bin/sph_bench" --sizes=0.1,0.07 --rungs=naive,singlealloc,nostate,loadbal --window=2 --progress \
  --max-step-seconds=10 --benchmark_min_time=0.01 --benchmark_repetitions=2 --benchmark_report_aggregates_only=true \
  --benchmark_out="$work/bench.json" --benchmark_out_format=json > "$work/bench.log" 2> "$work/progress.log"
grep -q "4 of 10 points started" "$work/progress.log" || { echo "no progress lines"; cat "$work/progress.log"; exit 1; }
grep -q '"git_commit"' "$work/bench.json"
grep -q '"flags"' "$work/bench.json"

sed -n '/ladder-table:begin/,$p' "$src/README.md" > "$work/README.md"
mkdir -p "$work/plots"
/usr/bin/python3 "$src/bench/summarise.py" "$work/bench.json" --csv "$work/bench.csv" --readme "$work/README.md" \
  --plots "$work/plots" --registry "$work/registry.tsv"

# every rung and size has a median row; the parallel rung has rows at 1 and 2 threads
for rung in naive singlealloc nostate loadbal; do
  grep -q "^$rung,.*,median," "$work/bench.csv" || { echo "no median row for $rung"; exit 1; }
done
grep -q "^loadbal,[0-9]*,0.1,[^,]*,2,[0-9]*,median," "$work/bench.csv" || { echo "no 2-thread row for loadbal"; exit 1; }
grep -q '| `nostate` |' "$work/README.md" || { echo "README table lacks nostate"; exit 1; }
# a point over the affordability limit is skipped with its reason, never timed or extrapolated
"$build/bin/sph_bench" --sizes=0.1 --rungs=naive --max-step-seconds=1e-9 --benchmark_min_time=0.01 \
  --benchmark_out="$work/skip.json" --benchmark_out_format=json > /dev/null
/usr/bin/python3 "$src/bench/summarise.py" "$work/skip.json" --csv "$work/skip.csv"
grep -q "^naive,.*,skipped,,.*not extrapolated" "$work/skip.csv" || { echo "skip not recorded"; cat "$work/skip.csv"; exit 1; }

for fig in scaling phases fig2_serial_time fig3_speedup_naive fig4_speedup_singlealloc fig5_parallel_speedup_nostate \
           fig6_parallel_time fig7_speedup_static; do
  [ -s "$work/plots/$fig.png" ] || { echo "missing $fig.png"; exit 1; }
done
# The limit study (make sweep SWEEP=large) at tiny sizes: calibration sidecar, pinned one-thread points,
# probe, CSV with % of capacity, README table with the targets, plots/limit.png.
sed -n '/limit-table:begin/,$p' "$src/README.md" > "$work/README_limit.md"
echo '{"core": 0, "triad_GBps": 30.0, "copy_GBps": 30.0, "checksum": 0}' > "$work/probe.json"
SPH_CALIBRATION_OUT="$work/cores.json" "$build/bin/sph_bench" --sizes=0.1,0.07 --rungs=nostate,simd,simdpar \
  --window=4 --calibrate --pin-core=fastest --warm-rung=simdpar --warm-seconds=0.01 --benchmark_min_time=0.01 \
  --benchmark_repetitions=2 --benchmark_report_aggregates_only=true \
  --benchmark_out="$work/limit.json" --benchmark_out_format=json > /dev/null 2> "$work/limit.log"
grep -q "one-thread rate per core" "$work/limit.log" || { echo "no calibration"; cat "$work/limit.log"; exit 1; }
grep -q '"core_rates_before"' "$work/limit.json" && grep -q '"simd_target"' "$work/limit.json"
grep -q '"core_rates_after"' "$work/cores.json"
/usr/bin/python3 "$src/bench/limit.py" "$work/limit.json" --probe "$work/probe.json" --cores "$work/cores.json" \
  --csv "$work/limit.csv" --plot "$work/plots/limit.png" --readme "$work/README_limit.md"
grep -q "^simdpar,[0-9]*,2,.*" "$work/limit.csv" || { echo "no 2-thread simdpar row"; cat "$work/limit.csv"; exit 1; }
awk -F, 'NR > 1 && $1 == "simdpar" && $3 == 2 && $7 == "" { exit 1 }' "$work/limit.csv" || { echo "no % of capacity"; exit 1; }
grep -q "Against the targets, in this run" "$work/README_limit.md" || { echo "no findings"; exit 1; }
[ -s "$work/plots/limit.png" ] || { echo "missing limit.png"; exit 1; }
# bad options are refused before any work
if "$build/bin/sph_bench" --pin-core=7 --benchmark_min_time=0.01 > /dev/null 2>&1; then echo "--pin-core=7 accepted"; exit 1; fi
if "$build/bin/sph_bench" --warm-rung=bogus --benchmark_min_time=0.01 > /dev/null 2>&1; then echo "--warm-rung=bogus accepted"; exit 1; fi

# The skin study at a tiny size.
sed -n '/skin-table:begin/,$p' "$src/README.md" > "$work/README_skin.md"
for s in 0.2 0.5; do
  "$build/bin/sph_bench" --sizes=0.07 --rungs=verlet,simd --skin=$s --window=4 --benchmark_min_time=0.01 \
    --benchmark_repetitions=2 --benchmark_report_aggregates_only=true \
    --benchmark_out="$work/skin_$s.json" --benchmark_out_format=json > /dev/null
done
/usr/bin/python3 "$src/bench/skin.py" "$work/skin_0.2.json" "$work/skin_0.5.json" --csv "$work/skin.csv" \
  --readme "$work/README_skin.md"
grep -q '| `simd` | 0.5 |' "$work/README_skin.md" || { echo "no skin row"; cat "$work/README_skin.md"; exit 1; }
echo "bench pipeline ok"
