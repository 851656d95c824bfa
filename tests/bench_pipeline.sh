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
echo "bench pipeline ok"
