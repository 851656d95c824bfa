#!/usr/bin/env bash
# The accuracy, validation, stability and side-by-side scripts end to end at tiny sizes, so they cannot
# rot: each must write its CSVs and its table (into a page holding its markers), its plots script the figure from
# the CSV only, and each must refuse bad arguments.
# Usage: study_pipeline.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$build/bin/sph-naive" --list > "$work/results.tsv"
mkdir -p "$work/plots" "$work/results"
mv "$work/results.tsv" "$work/results/registry.tsv"
reg=(--registry "$work/results/registry.tsv")
# Only the generated sections: the scripts must find their markers and leave the rest alone.
for m in accuracy validation stability physics bbox spacing; do
  printf 'before %s\n<!-- %s-table:begin -->\n<!-- %s-table:end -->\nafter %s\n' "$m" "$m" "$m" "$m"
done > "$work/README.md"

# accuracy: two rungs, one size, a short horizon
$py "$src/bench/accuracy.py" "$build" --sizes 0.1 --rungs naive,nostate --members 2 --repeats 1 --t-eval 0.02 \
  "${reg[@]}" --csv "$work/results/accuracy.csv" --readme "$work/README.md" 2> "$work/acc.log" \
  || { cat "$work/acc.log"; fail "accuracy.py"; }
$py "$src/plots/work_precision.py" "$work/results/accuracy.csv" -o "$work/plots/wp.png" > /dev/null \
  || fail "plots/work_precision.py"
rows=$(grep -c '^n' "$work/results/accuracy.csv" || true)
[ "$rows" -eq 12 ] || fail "accuracy.csv has $rows rows for naive and nostate x 2 precisions x 3 steps, not 12"
grep -q ',ok,' "$work/results/accuracy.csv" || fail "no ok row"
test -s "$work/plots/wp.png" || fail "no work-precision figure"
grep -q "noise floor" "$work/README.md" || fail "accuracy table not written"
grep -q "after accuracy" "$work/README.md" || fail "accuracy.py damaged the README around its table"
$py "$src/bench/accuracy.py" "$build" --from-csv "$work/results/accuracy.csv" --readme "$work/run/README.md" \
  2> /dev/null || fail "accuracy.py --from-csv"
grep -q "noise floor" "$work/run/README.md" || fail "no table in the run page from --from-csv"
! $py "$src/bench/accuracy.py" "$build" --rungs no-such-rung "${reg[@]}" --csv "$work/x.csv" 2> "$work/err.log" \
  || fail "accuracy.py accepted an unknown rung"
grep -q "unknown rung" "$work/err.log" || fail "no message for an unknown rung"

# stability: two rungs, the dam, a coarse grid that crosses the limit
$py "$src/bench/stability.py" "$build" --rungs naive,nostate --fine-rungs nostate --scenes dam --sizes 0.1,0.07 --seconds 0.2 \
  --grid 0.3:2.7:0.8 "${reg[@]}" --csv "$work/results/stability.csv" --readme "$work/README.md" 2> "$work/stab.log" \
  || { cat "$work/stab.log"; fail "stability.py"; }
grep -q ',stable,' "$work/results/stability.csv" || fail "no stable trial"
grep -q ',unstable,' "$work/results/stability.csv" || fail "no unstable trial at c0 dt/h = 2.7"
grep -q '| nostate |' "$work/README.md" || fail "stability table not written"
! $py "$src/bench/stability.py" "$build" --grid nonsense 2> /dev/null || fail "stability.py accepted --grid nonsense"

# validation: coarse, short
$py "$src/bench/validation.py" "$build" --rung nostate --mm-sizes 0.05 --still-sizes 0.05 --still-seconds 0.3 \
--members 2 --results "$work/results" --readme "$work/README.md" 2> "$work/val.log" \
  || { cat "$work/val.log"; fail "validation.py"; }
for f in validation_dam_mm_front validation_still_series validation_still_particles; do
  test -s "$work/results/$f.csv" || fail "no $f.csv"
done
$py "$src/plots/validation.py" "$work/results" --to "$work/plots" > /dev/null || fail "plots/validation.py"
grep -q 'Martin & Moyce' "$work/results/validation_dam_mm.csv" || fail "no dam-mm rows"
test -s "$work/results/validation_still.csv" || fail "no still rows"
test -s "$work/plots/validation_dam_mm.png" && test -s "$work/plots/validation_still.png" || fail "no figures"
grep -q 'pressure slope' "$work/README.md" || fail "validation table not written"

# the kernel-to-spacing ratio: two ratios, coarse and short; more neighbours at the larger one, and a ratio
# outside the simulator's range refused before anything runs
$py "$src/bench/spacing.py" "$build" --ratios 1.3,2 --mm-sizes 0.1 --still-sizes 0.05 --members 1 \
  --still-seconds 0.05 --bench-h 0.1 --csv "$work/results/spacing.csv" --readme "$work/README.md" \
  2> "$work/spacing.log" || { cat "$work/spacing.log"; fail "spacing.py"; }
grep -q '<!-- spacing-table:begin' "$work/README.md" || fail "spacing table not written"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
         $col["bench_rung"] == "simdpar" { nb[$1 + 0] = $col["neighbours_per_particle"] }
         END { exit !(nb[2] > nb[1.3]) }' "$work/results/spacing.csv" \
  || fail "no more neighbours at R = 2 than at 1.3"
! $py "$src/bench/spacing.py" "$build" --ratios 5 --csv "$work/x.csv" 2> /dev/null || fail "spacing.py accepted R = 5"

# side by side: the physics benchmark, tiny, into its table
"$build/bin/sph_bench_physics" --sizes=0.05 --benchmark_min_time=0.01 --benchmark_repetitions=2 \
  --benchmark_report_aggregates_only=true --benchmark_out="$work/physics.json" --benchmark_out_format=json \
  > /dev/null || fail "sph_bench_physics"
$py "$src/bench/ab_tables.py" physics "$work/physics.json" --csv "$work/results/physics.csv" \
  --readme "$work/README.md" > /dev/null 2>&1 || fail "ab_tables.py physics"
grep -q 'viscous / inviscid' "$work/README.md" || fail "physics table not written"
! "$build/bin/sph_bench_physics" --sizes=abc > /dev/null 2>&1 || fail "sph_bench_physics accepted --sizes=abc"
for m in accuracy validation stability physics bbox spacing; do
  grep -q "^before $m" "$work/README.md" && grep -q "^after $m" "$work/README.md" || fail "the page around $m damaged"
done
echo "study pipeline ok"
