#!/usr/bin/env bash
# The benchmark pipeline end to end at a tiny size, so it cannot rot: sph_bench -> JSON -> bench script -> CSV and
# tables in a run page -> plots script -> figures; and the splice into curated pages (exactly one must hold a table).
# Usage: bench_pipeline.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
study() { PYTHONPATH="$src/bench" /usr/bin/python3 -m "study.$1" "${@:2}"; }  # study NAME ARGS: python3 -m study.NAME

"$build/bin/sph-naive" --list > "$work/registry.tsv"
"$build/bin/sph_bench" --sizes=0.1,0.07 --rungs=naive,singlealloc,nostate,loadbal,static --window=2 --progress \
  --max-step-seconds=10 --benchmark_min_time=0.01 --benchmark_repetitions=2 --benchmark_report_aggregates_only=true \
  --benchmark_out="$work/bench.json" --benchmark_out_format=json > "$work/bench.log" 2> "$work/progress.log"
grep -q "4 of 14 points started" "$work/progress.log" || { echo "no progress lines"; cat "$work/progress.log"; exit 1; }
grep -q '"git_commit"' "$work/bench.json"
grep -q '"flags"' "$work/bench.json"

# tables into a run page (created), figures from the CSV only
study summarise "$work/bench.json" --csv "$work/bench.csv" --readme "$work/README.md" \
  --registry "$work/registry.tsv"
/usr/bin/python3 "$src/plots/ladder.py" "$work/bench.csv" --registry "$work/registry.tsv" --to "$work/plots" > /dev/null
head -1 "$work/README.md" | grep -q "^<!-- run page written by make" || { echo "no run page header"; exit 1; }
grep -q "^## Serial ladder" "$work/README.md" && grep -q "<!-- parallel-table:end -->" "$work/README.md" \
  || { echo "run page lacks a table"; cat "$work/README.md"; exit 1; }
# curated pages: the table replaces what is between its markers in the one page that holds them, the rest kept
printf 'before\n<!-- ladder-table:begin (a note) -->\nold table\n<!-- ladder-table:end -->\nafter\n' > "$work/page.md"
printf '<!-- parallel-table:begin -->\n<!-- parallel-table:end -->\n' > "$work/other.md"
cp "$work/other.md" "$work/other.before"
study summarise "$work/bench.json" --csv "$work/c.csv" --readme "$work/page.md" \
  "$work/other.md" --registry "$work/registry.tsv" 2> /dev/null
grep -q '| `nostate` |' "$work/page.md" && ! grep -q "old table" "$work/page.md" || { echo "not spliced"; exit 1; }
head -2 "$work/page.md" | grep -q "^<!-- ladder-table:begin (a note) -->" && tail -1 "$work/page.md" | grep -q "^after" \
  || { echo "splice damaged the page"; cat "$work/page.md"; exit 1; }
grep -q '| `loadbal` |' "$work/other.md" || { echo "parallel table not in the second page"; exit 1; }
cp "$work/page.md" "$work/twice.md"
if study summarise "$work/bench.json" --csv "$work/c.csv" --readme "$work/page.md" \
   "$work/twice.md" --registry "$work/registry.tsv" 2> "$work/err.txt"; then echo "two holders accepted"; exit 1; fi
grep -q "more than one page" "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
if study summarise "$work/bench.json" --csv "$work/c.csv" --readme "$work/other.before" \
   2> "$work/err.txt"; then echo "a page without the ladder markers accepted"; exit 1; fi
grep -q "no page holds the markers <!-- ladder-table:begin" "$work/err.txt" || { cat "$work/err.txt"; exit 1; }

# every rung and size has a median row; the parallel rung has rows at 1 and 2 threads
for rung in naive singlealloc nostate loadbal; do
  grep -q "^$rung,.*,median," "$work/bench.csv" || { echo "no median row for $rung"; exit 1; }
done
grep -q "^loadbal,[0-9]*,0.1,[^,]*,2,[0-9]*,median," "$work/bench.csv" || { echo "no 2-thread row for loadbal"; exit 1; }
grep -q '| `nostate` |' "$work/README.md" || { echo "README table lacks nostate"; exit 1; }
# a point over the affordability limit is skipped with its reason, never timed or extrapolated
"$build/bin/sph_bench" --sizes=0.1 --rungs=naive --max-step-seconds=1e-9 --benchmark_min_time=0.01 \
  --benchmark_out="$work/skip.json" --benchmark_out_format=json > /dev/null
study summarise "$work/skip.json" --csv "$work/skip.csv"
grep -q "^naive,.*,skipped,,.*not extrapolated" "$work/skip.csv" || { echo "skip not recorded"; cat "$work/skip.csv"; exit 1; }

for fig in scaling phases fig2_serial_time fig3_speedup_naive fig4_speedup_singlealloc fig5_parallel_speedup_nostate \
           fig6_parallel_time fig7_speedup_static; do
  [ -s "$work/plots/$fig.png" ] || { echo "missing $fig.png"; exit 1; }
done
# The limit study (make sweep SWEEP=large) at tiny sizes: calibration sidecar, pinned one-thread points,
# probe, CSV with % of capacity, the table with the targets (into the same run page), limit.png.
echo '{"core": 0, "triad_GBps": 30.0, "copy_GBps": 30.0, "checksum": 0}' > "$work/probe.json"
SPH_CALIBRATION_OUT="$work/cores.json" "$build/bin/sph_bench" --sizes=0.1,0.07 --rungs=nostate,simd,simdpar \
  --window=4 --calibrate --pin-core=fastest --warm-rung=simdpar --warm-seconds=0.01 --benchmark_min_time=0.01 \
  --benchmark_repetitions=2 --benchmark_report_aggregates_only=true \
  --benchmark_out="$work/limit.json" --benchmark_out_format=json > /dev/null 2> "$work/limit.log"
grep -q "one-thread rate per core" "$work/limit.log" || { echo "no calibration"; cat "$work/limit.log"; exit 1; }
grep -q '"core_rates_before"' "$work/limit.json" && grep -q '"simd_target"' "$work/limit.json"
grep -q '"core_rates_after"' "$work/cores.json"
study limit "$work/limit.json" --probe "$work/probe.json" --cores "$work/cores.json" \
  --csv "$work/limit.csv" --readme "$work/README.md" 2> /dev/null
/usr/bin/python3 "$src/plots/limit.py" "$work/limit.csv" --registry "$work/registry.tsv" -o "$work/plots/limit.png" \
  > /dev/null
grep -q "^simdpar,[0-9]*,2,.*" "$work/limit.csv" || { echo "no 2-thread simdpar row"; cat "$work/limit.csv"; exit 1; }
awk -F, 'NR > 1 && $1 == "simdpar" && $3 == 2 && $7 == "" { exit 1 }' "$work/limit.csv" || { echo "no % of capacity"; exit 1; }
grep -q "Against the targets, in this run" "$work/README.md" || { echo "no findings"; exit 1; }
grep -q '^- One thread, >= 50 M' "$work/README.md" || { echo "the findings lack the one-thread target"; exit 1; }
grep -q '| `nostate` |' "$work/README.md" || { echo "the limit table replaced the ladder table"; exit 1; }
[ -s "$work/plots/limit.png" ] || { echo "missing limit.png"; exit 1; }
# bad options are refused before any work
if "$build/bin/sph_bench" --pin-core=7 --benchmark_min_time=0.01 > /dev/null 2>&1; then echo "--pin-core=7 accepted"; exit 1; fi
if "$build/bin/sph_bench" --warm-rung=bogus --benchmark_min_time=0.01 > /dev/null 2>&1; then echo "--warm-rung=bogus accepted"; exit 1; fi

# The wcsph model's limit study (make sweep-wcsph) at tiny sizes: its rungs only, its workload (n fluid particles,
# wall particles beside them), the CSV with phases timed apart and % of capacity, the table and targets, limit.png
# with both models' panels; then speed against error across the models (make work-precision-models) from the curated
# validation results with this run's rates. A starter rung under --physics=wcsph, or the other model's warm rung, is
# refused before any work.
echo '{"core": 0, "triad_GBps": 30.0, "copy_GBps": 30.0, "fma_peak_GFLOPs": 100.0, "checksum": 0}' > "$work/wprobe.json"
SPH_CALIBRATION_OUT="$work/wcores.json" "$build/bin/sph_bench" --physics=wcsph --sizes=0.03,0.02 \
  --rungs=wcsph,wcsphsimd,wcsphpar --window=4 --calibrate --pin-core=fastest --warm-seconds=0.005 \
  --benchmark_min_time=0.01 --benchmark_repetitions=2 --benchmark_report_aggregates_only=true \
  --benchmark_out="$work/wlimit.json" --benchmark_out_format=json > /dev/null 2> "$work/wlimit.log" \
  || { echo "sph_bench --physics=wcsph failed"; tail -5 "$work/wlimit.log"; exit 1; }
grep -q '"physics": "wcsph"' "$work/wlimit.json" || { echo "no physics in the context"; exit 1; }
grep -q '"wall_particles"' "$work/wlimit.json" || { echo "no wall particles counted"; exit 1; }
grep -q '"name": "nostate' "$work/wlimit.json" && { echo "a starter rung timed under --physics=wcsph"; exit 1; }
printf '<!-- wcsph-limit-table:begin -->\n<!-- wcsph-limit-table:end -->\n<!-- models-cost-table:begin -->\n<!-- models-cost-table:end -->\n<!-- models-cost-finding-table:begin -->\n<!-- models-cost-finding-table:end -->\n' > "$work/wcsph.md"
study wcsph_limit "$work/wlimit.json" --probe "$work/wprobe.json" --cores "$work/wcores.json" \
  --csv "$work/wcsph_limit.csv" --readme "$work/wcsph.md" > /dev/null
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i }
         NR > 1 && $col["rung"] == "wcsphpar" && $col["threads"] == 2 && $col["pct_of_capacity"] == "" { exit 1 }
         NR > 1 && $col["rung"] == "wcsphsimd" && ($col["walls_ms_per_step"] == "" || $col["wall_particles"] == "") { exit 1 }' \
  "$work/wcsph_limit.csv" || { echo "wcsph_limit.csv lacks % of capacity, the wall phase or the wall count"; exit 1; }
grep -q "^- One thread, >= 20 M particle-steps/s" "$work/wcsph.md" || { echo "no wcsph targets line"; exit 1; }
/usr/bin/python3 "$src/plots/limit.py" "$work/limit.csv" --wcsph "$work/wcsph_limit.csv" --registry "$work/registry.tsv" \
  -o "$work/plots/limit_both.png" > /dev/null || { echo "plots/limit.py --wcsph failed"; exit 1; }
[ -s "$work/plots/limit_both.png" ] || { echo "missing limit.png with both models"; exit 1; }
mkdir -p "$work/models"
cp "$src"/results/wcsph_still.csv "$src"/results/wcsph_front_summary.csv "$work/models/"
cp "$work/limit.csv" "$work/wcsph_limit.csv" "$work/models/"
study models_cost "$work/models" --csv "$work/models/wp.csv" --readme "$work/wcsph.md" > /dev/null \
  || { echo "study.models_cost failed"; exit 1; }
grep -q "^wcsph,wcsph" "$work/models/wp.csv" && grep -q "^starter,simd" "$work/models/wp.csv" \
  || { echo "models cost: a model's fast rung missing"; cat "$work/models/wp.csv"; exit 1; }
grep -q "^Speed against error across the models" "$work/wcsph.md" || { echo "no models-cost sentence"; exit 1; }
/usr/bin/python3 "$src/plots/work_precision_models.py" "$work/models/wp.csv" -o "$work/plots/wpm.png" > /dev/null
[ -s "$work/plots/wpm.png" ] || { echo "missing work_precision_models.png"; exit 1; }
if "$build/bin/sph_bench" --physics=wcsph --warm-rung=simdpar --benchmark_min_time=0.01 > /dev/null 2>&1; then
  echo "--physics=wcsph --warm-rung=simdpar accepted"; exit 1; fi
if "$build/bin/sph_bench" --physics=sph --benchmark_min_time=0.01 > /dev/null 2>&1; then
  echo "--physics=sph accepted"; exit 1; fi

# The skin study at a tiny size.
for s in 0.2 0.5; do
  "$build/bin/sph_bench" --sizes=0.07 --rungs=verlet,simd --skin=$s --window=4 --benchmark_min_time=0.01 \
    --benchmark_repetitions=2 --benchmark_report_aggregates_only=true \
    --benchmark_out="$work/skin_$s.json" --benchmark_out_format=json > /dev/null
done
study skin "$work/skin_0.2.json" "$work/skin_0.5.json" --csv "$work/skin.csv" \
  --readme "$work/README.md" 2> /dev/null
grep -q '| `simd` | 0.5 |' "$work/README.md" || { echo "no skin row"; cat "$work/README.md"; exit 1; }

# The KdTree study at a tiny size: NoState, BBox and KdTree side by side, a leaf size passed through, the rungs' own
# candidate counts (KdTree at leaf size 1 tests only pairs within h + 1e-6: fewer than NoState's 3x3 boxes).
for L in 1 4; do
  "$build/bin/sph_bench" --scene=dam-mm --sizes=0.07 --rungs=nostate,bbox,kdtree --leaf-size=$L --window=2 \
    --benchmark_min_time=0.01 --benchmark_repetitions=2 --benchmark_report_aggregates_only=true \
    --benchmark_context=scene=dam-mm --benchmark_out="$work/kdtree_$L.json" --benchmark_out_format=json > /dev/null
done
grep -q '"leaf_size": "4"' "$work/kdtree_4.json" || { echo "no leaf_size context"; exit 1; }
study ab_tables kdtree "$work/kdtree_1.json" "$work/kdtree_4.json" --csv "$work/kdtree.csv" \
  --readme "$work/README.md" > /dev/null
grep -q '| dam-mm | 4 | 0.07 | [0-9]* | `kdtree` |' "$work/README.md" && grep -q '| `bbox` |' "$work/README.md" ||
  { echo "no kdtree rows"; cat "$work/README.md"; exit 1; }
awk -F, 'NR > 1 && $2 == 1 && $5 == "kdtree" { kd = $11 } NR > 1 && $2 == 1 && $5 == "nostate" { ns = $11 }
  END { exit !(kd > 0 && ns > kd) }' "$work/kdtree.csv" || { echo "kdtree candidates not below nostate's"; cat "$work/kdtree.csv"; exit 1; }

# Interleaved rounds of two builds (here: the two leaf sizes' files stand in for before and after): one row per rung,
# size and thread count both sides share, with the rates' ratio; a call without --after is refused.
study ab_tables rounds "$work/kdtree_1.json" --after "$work/kdtree_4.json" --name kd-ab \
  --csv "$work/kd_ab.csv" > "$work/kd_ab.md"
grep -q '^| [0-9,]*, nostate, 1 | [0-9.]* | [0-9.]* | x[0-9.]* |' "$work/kd_ab.md" ||
  { echo "no rounds row"; cat "$work/kd_ab.md"; exit 1; }
[ "$(awk -F, 'NR > 1' "$work/kd_ab.csv" | wc -l)" = 3 ] || { echo "rounds: not 3 rows"; cat "$work/kd_ab.csv"; exit 1; }
if study ab_tables rounds "$work/kdtree_1.json" --name kd-ab > /dev/null 2>&1; then
  echo "rounds without --after accepted"; exit 1
fi
# With calibrated files (the limit study's) the rounds carry each parallel point's % of capacity, and repeated runs
# of one build give each run's and their median; files without the calibration are refused by repeats.
study ab_tables rounds "$work/limit.json" --after "$work/limit.json" --name lim-ab \
  > "$work/lim_ab.md"
grep -q '^| [0-9,]*, simdpar, 2 | [0-9.]* | [0-9.]* | x1.00 | [0-9]* -> [0-9]* |' "$work/lim_ab.md" ||
  { echo "rounds: no % of capacity on a parallel row"; cat "$work/lim_ab.md"; exit 1; }
study ab_tables repeats "$work/limit.json" "$work/limit.json" --name lim-rep \
  --csv "$work/lim_rep.csv" > "$work/lim_rep.md"
grep -q '^| [0-9,]*, simdpar, 2 | 2 | \([0-9]*\) / \1 | \1% | \1-\1% |' "$work/lim_rep.md" ||
  { echo "repeats: no row with both runs, their median and range"; cat "$work/lim_rep.md"; exit 1; }
[ "$(awk -F, 'NR > 1' "$work/lim_rep.csv" | wc -l)" = 2 ] || { echo "repeats: not 2 rows"; cat "$work/lim_rep.csv"; exit 1; }
if study ab_tables repeats "$work/kdtree_1.json" --name kd-rep > /dev/null 2>&1; then
  echo "repeats without a calibration accepted"; exit 1
fi

# Two builds timed at once on the two cores, then swapped (here one build against itself): four runs, the pairs'
# geometric mean; a bad call is refused with exit 2 before any run.
"$src/bench/paired.sh" 1 "$build/bin/sph-naive" "$build/bin/sph-naive" -s 0.1 -F 2 -f 5 > "$work/paired.txt"
[ "$(grep -c '^round 1: A on core' "$work/paired.txt")" = 2 ] && grep -q '^geometric mean of B / A over 2 pairs: [0-9.]*$' "$work/paired.txt" ||
  { echo "paired.sh output"; cat "$work/paired.txt"; exit 1; }
for bad in "0 $build/bin/sph-naive $build/bin/sph-naive -s 0.1" "1 $work/no-such-rung $build/bin/sph-naive -s 0.1"; do
  set +e; "$src/bench/paired.sh" $bad > /dev/null 2>&1; rc=$?; set -e
  [ "$rc" = 2 ] || { echo "paired.sh $bad: exit $rc, not 2"; exit 1; }
done

# The MPI sweep at tiny sizes (one rep): CSV rows for both studies, the model, both tables, the figure; bad options
# refused with exit 2 before any run.
study mpi "$build" --sizes 0.05,0.04 --weak-h 0.05 --ranks 1,2 --reps 1 \
  --particle-steps 2e4 --csv "$work/mpi.csv" --readme "$work/README.md" 2> "$work/mpi.log" ||
  { echo "study.mpi failed"; cat "$work/mpi.log"; exit 1; }
grep -q "^strong,mpi,2,1," "$work/mpi.csv" && grep -q "^weak,mpi,2,1," "$work/mpi.csv" ||
  { echo "no 2-rank rows"; cat "$work/mpi.csv"; exit 1; }
grep -q "^strong,twin,1,2," "$work/mpi.csv" || { echo "no twin row"; exit 1; }
[ "$(wc -l < "$work/mpi_model.csv")" -eq 25 ] || { echo "model: expected 24 rows (3 particles-per-rank x 8 rank counts)"; exit 1; }
grep -q "mpi-table:begin" "$work/README.md" && grep -q "mpi-model-table:begin" "$work/README.md" &&
  grep -q "| 2 ranks x 1 thread |" "$work/README.md" || { echo "no MPI tables"; exit 1; }
/usr/bin/python3 "$src/plots/mpi.py" "$work/mpi.csv" -o "$work/plots/mpi.png" > /dev/null && [ -s "$work/plots/mpi.png" ]
study mpi "$build" --from-csv "$work/mpi.csv" --readme "$work/again.md" 2> /dev/null
grep -q "In this run:" "$work/again.md" && grep -q "| 2 ranks x 1 thread |" "$work/again.md" ||
  { echo "study.mpi --from-csv did not rebuild the tables"; exit 1; }
for bad in "--ranks 2,3" "--sizes 0.5" "--reps 0" "--sizes x"; do
  # shellcheck disable=SC2086
  code=0
  study mpi "$build" $bad --csv "$work/bad.csv" > /dev/null 2>&1 ||
    code=$?
  [ "$code" -eq 2 ] || { echo "study.mpi $bad: exit $code, expected 2"; exit 1; }
done
[ ! -e "$work/bad.csv" ] || { echo "a refused sweep wrote its CSV"; exit 1; }

# Load balancing by work at a tiny size: both partitions' imbalance at each thread count, the table.
study balance "$build" --sizes 0.05 --times 0.01 --threads 2,8 --repeats 1 \
  --csv "$work/balance.csv" --readme "$work/README.md" 2> /dev/null || { echo "study.balance failed"; exit 1; }
[ "$(grep -c '^0.05,169,0.01,' "$work/balance.csv")" -eq 2 ] || { echo "balance: expected 2 rows"; cat "$work/balance.csv"; exit 1; }
awk -F, 'NR > 1 && !($6 >= 1 && $7 >= 1 && $8 >= 1) { exit 1 }' "$work/balance.csv" || { echo "an imbalance below 1"; exit 1; }
grep -q "| 169 | 0.01 |" "$work/README.md" || { echo "no balance table"; exit 1; }
grep -q "^loadbal,169,2," "$work/balance_timed.csv" && grep -q "^workbal,169,2," "$work/balance_timed.csv" ||
  { echo "no timed LoadBal / WorkBal rows"; cat "$work/balance_timed.csv"; exit 1; }
if "$build/bin/sph_balance" --threads=0 > /dev/null 2>&1; then echo "sph_balance --threads=0 accepted"; exit 1; fi

# The curve study at a tiny size: times beside Cachegrind rows (a hand-written summary row stands in for valgrind,
# which Cachegrind.OneRungTiny covers), every curve against NoState.
"$build/bin/sph_bench" --sizes=0.07 --rungs=nostate,morton,hilbert --window=2 --warm-seconds=0.001 \
  --benchmark_min_time=0.01 --benchmark_repetitions=2 --benchmark_report_aggregates_only=true \
  --benchmark_out="$work/curves.json" --benchmark_out_format=json > /dev/null 2>&1
n=$(/usr/bin/python3 -c "import json, sys; print(int(json.load(open(sys.argv[1]))['benchmarks'][0]['n']))" "$work/curves.json")
printf 'rung,n,h,instructions_per_particle_step,d1_misses_per_particle_step,ll_misses_per_particle_step,d1_miss_rate,ll_miss_rate,steps,cache_geometry,git_commit\n' > "$work/cg.csv"
printf 'nostate,%s,0.07,1000,5,0.5,0.02,0.001,1,test,abc\nhilbert,%s,0.07,1000,5,0.25,0.02,0.001,1,test,abc\n' "$n" "$n" >> "$work/cg.csv"
study curves "$work/curves.json" --cachegrind "$work/cg.csv" --csv "$work/curves.csv" \
  --readme "$work/README.md" > /dev/null
grep -q '| `hilbert` | .* | 0.50 |$' "$work/README.md" || { echo "curves: no LL ratio for hilbert"; sed -n '/curves-table/,$p' "$work/README.md"; exit 1; }
grep -q '| `morton` | .* | - | - | - | - |$' "$work/README.md" || { echo "curves: morton without Cachegrind not '-'"; exit 1; }
if study curves "$work/missing.json" 2> "$work/err.txt"; then echo "curves: a missing JSON accepted"; exit 1; fi
head -c 300 "$work/curves.json" > "$work/truncated.json"  # a run cut off mid-write: one line, no traceback
if study curves "$work/truncated.json" 2> "$work/err.txt"; then echo "curves: a truncated JSON accepted"; exit 1; fi
grep -q "is not a readable Google Benchmark JSON" "$work/err.txt" && ! grep -q Traceback "$work/err.txt" ||
  { echo "curves: no clear message for a truncated JSON"; cat "$work/err.txt"; exit 1; }
# The box-size study: two scales; the list rung's column names its list build; a run without s = 1 is refused.
for s in 1 2; do
  "$build/bin/sph_bench" --sizes=0.07 --rungs=nostate,simd --box-scale=$s --window=4 --warm-seconds=0.001 \
    --benchmark_min_time=0.01 --benchmark_repetitions=2 --benchmark_report_aggregates_only=true \
    --benchmark_out="$work/box_$s.json" --benchmark_out_format=json > /dev/null 2>&1
done
study boxsize "$work/box_1.json" "$work/box_2.json" --csv "$work/box.csv" \
  --readme "$work/README.md" > /dev/null
grep -q '| `nostate` | .* | \*\*1.00\*\* | .* | 1 | candidates' "$work/README.md" ||
  grep -q '| `nostate` | .* | 2 | candidates' "$work/README.md" || { echo "boxsize: no nostate row"; exit 1; }
grep -q '| `simd` | .* | list build ' "$work/README.md" || { echo "boxsize: simd row lacks its list build"; exit 1; }
/usr/bin/python3 "$src/plots/boxsize.py" "$work/box.csv" -o "$work/plots/boxsize.png" > /dev/null
[ -s "$work/plots/boxsize.png" ] || { echo "no boxsize.png"; exit 1; }
if study boxsize "$work/box_2.json" 2> "$work/err.txt"; then echo "boxsize: no s = 1 accepted"; exit 1; fi
grep -q "box-scale=1" "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
if "$build/bin/sph_bench" --box-scale=0.5 > /dev/null 2> "$work/err.txt"; then echo "sph_bench --box-scale=0.5 accepted"; exit 1; fi
grep -q -- "--box-scale" "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
# The eviction-queue study at a tiny size: one sph_bench run per (K, M), the CSV with Evict's tallies, the table
# and the figure; then a run whose --slowest limit stops it after K = 1, so the larger K is a "not run" row.
study evict "$build" --sizes 0.1 --every 1,2 --margins 0.2 --reps 1 --window 2 \
  --warm-seconds 0.01 --out "$work/evict" --csv "$work/evict.csv" --readme "$work/README.md" 2> /dev/null ||
  { echo "study.evict failed"; exit 1; }
[ -s "$work/evict/evict_K1_M0.2.json" ] && [ -s "$work/evict/evict_K2_M0.2.json" ] || { echo "no evict JSON"; exit 1; }
grep -q '"evict_every": "2"' "$work/evict/evict_K2_M0.2.json" || { echo "sph_bench did not take --evict-every"; exit 1; }
# a window of 2 steps after an untimed load: K = 1 re-grids at the second step (0.5 per step), K = 2 not at all
awk -F, 'NR > 1 && (($4 == 1 && $15 != 0.5) || ($4 == 2 && $15 != 0)) { exit 1 }' "$work/evict.csv" ||
  { echo "re-grids per step: K = 1 must give 0.5, K = 2 0"; cat "$work/evict.csv"; exit 1; }
grep -q "^0.1,[0-9]*,0.2,2," "$work/evict.csv" || { echo "no K = 2 row"; cat "$work/evict.csv"; exit 1; }
grep -q "| 0.1 | [0-9]* | 0.2 | 2 |" "$work/README.md" || { echo "no evict table"; exit 1; }
/usr/bin/python3 "$src/plots/evict.py" "$work/evict.csv" -o "$work/plots/evict.png" > /dev/null
[ -s "$work/plots/evict.png" ] || { echo "missing evict.png"; exit 1; }
study evict "$build" --sizes 0.1 --every 1,2 --margins 0.2 --reps 1 --window 2 \
  --warm-seconds 0.01 --slowest 1e-3 --out "$work/evict_stop" --csv "$work/evict_stop.csv" 2> /dev/null > "$work/stop.md"
[ ! -e "$work/evict_stop/evict_K2_M0.2.json" ] && grep -q "| 2 | not run: at K = 1 Evict" "$work/stop.md" ||
  { echo "--slowest did not stop the larger K"; cat "$work/stop.md"; exit 1; }
code=0
study evict "$build" --every 3 --window 100 --out "$work/evict_bad" --csv "$work/evict_bad.csv" \
  > /dev/null 2>&1 || code=$?
[ "$code" -eq 2 ] && [ ! -e "$work/evict_bad" ] && [ ! -e "$work/evict_bad.csv" ] ||
  { echo "study.evict: a K that does not divide the window must be refused (exit 2) before any run"; exit 1; }
echo "bench pipeline ok"
