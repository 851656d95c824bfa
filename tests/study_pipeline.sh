#!/usr/bin/env bash
# The accuracy, validation, stability, convergence and side-by-side scripts end to end at tiny sizes, so they cannot
# rot: each must write its CSVs and its table (into a page holding its markers), its plots script the figure from
# the CSV only, and each must refuse bad arguments.
# Usage: study_pipeline.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
py=/usr/bin/python3
study() { PYTHONPATH="$src/bench" $py -m "study.$1" "${@:2}"; }  # study NAME ARGS: python3 -m study.NAME
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$build/bin/sph-naive" --list > "$work/results.tsv"
mkdir -p "$work/plots" "$work/results"
mv "$work/results.tsv" "$work/results/registry.tsv"
reg=(--registry "$work/results/registry.tsv")
# Only the generated sections: the scripts must find their markers and leave the rest alone.
for m in accuracy accuracy-wcsph validation stability stability-seeds physics bbox spacing convergence convergence-errors convergence-orders; do
  printf 'before %s\n<!-- %s-table:begin -->\n<!-- %s-table:end -->\nafter %s\n' "$m" "$m" "$m" "$m"
done > "$work/README.md"

# accuracy: two rungs, one size, a short horizon
study accuracy "$build" --sizes 0.1 --rungs naive,nostate --members 2 --repeats 1 --t-eval 0.02 \
  "${reg[@]}" --csv "$work/results/accuracy.csv" --readme "$work/README.md" 2> "$work/acc.log" \
  || { cat "$work/acc.log"; fail "study.accuracy"; }
$py "$src/plots/work_precision.py" "$work/results/accuracy.csv" -o "$work/plots/wp.png" > /dev/null \
  || fail "plots/work_precision.py"
rows=$(grep -c '^n' "$work/results/accuracy.csv" || true)
[ "$rows" -eq 12 ] || fail "accuracy.csv has $rows rows for naive and nostate x 2 precisions x 3 steps, not 12"
grep -q ',ok,' "$work/results/accuracy.csv" || fail "no ok row"
test -s "$work/plots/wp.png" || fail "no work-precision figure"
grep -q "noise floor" "$work/README.md" || fail "accuracy table not written"
grep -q "after accuracy" "$work/README.md" || fail "study.accuracy damaged the README around its table"
study accuracy "$build" --from-csv "$work/results/accuracy.csv" --readme "$work/run/README.md" \
  2> /dev/null || fail "study.accuracy --from-csv"
grep -q "noise floor" "$work/run/README.md" || fail "no table in the run page from --from-csv"
# accuracy of the second model: its rungs only, its own reference, its own table
study accuracy "$build" --physics wcsph --sizes 0.1 --members 2 --repeats 1 --t-eval 0.01 --courant 0.2 \
  "${reg[@]}" --csv "$work/results/accuracy_wcsph.csv" --readme "$work/README.md" 2> "$work/accw.log" \
  || { cat "$work/accw.log"; fail "study.accuracy --physics wcsph"; }
cut -d, -f1 "$work/results/accuracy_wcsph.csv" | sort -u | tr '\n' ' ' | grep -q "^rung wcsph wcsphpar wcsphsimd $" \
  || fail "accuracy_wcsph.csv's rungs are not the wcsph model's: $(cut -d, -f1 "$work/results/accuracy_wcsph.csv" | sort -u | tr '\n' ' ')"
grep -q ',ok,' "$work/results/accuracy_wcsph.csv" || fail "no ok wcsph row"
grep -q "sph-wcsph-f64" "$work/README.md" || fail "the accuracy-wcsph table was not written"
! study accuracy "$build" --rungs no-such-rung "${reg[@]}" --csv "$work/x.csv" 2> "$work/err.log" \
  || fail "study.accuracy accepted an unknown rung"
grep -q "unknown rung" "$work/err.log" || fail "no message for an unknown rung"

# stability: two rungs, the dam, a coarse grid that crosses the limit
study stability "$build" --rungs naive,nostate --fine-rungs nostate --scenes dam --sizes 0.1,0.07 --seconds 0.2 \
  --grid 0.3:2.7:0.8 "${reg[@]}" --csv "$work/results/stability.csv" --readme "$work/README.md" 2> "$work/stab.log" \
  || { cat "$work/stab.log"; fail "study.stability"; }
grep -q ',stable,' "$work/results/stability.csv" || fail "no stable trial"
grep -q ',unstable,' "$work/results/stability.csv" || fail "no unstable trial at c0 dt/h = 2.7"
grep -q '| nostate |' "$work/README.md" || fail "stability table not written"
! study stability "$build" --grid nonsense 2> /dev/null || fail "study.stability accepted --grid nonsense"
# the seeded stability: two perturbed seeds and the unperturbed run per cell, the same grid; its table, its figure
# from the CSV alone, and its table again from the CSV (told apart from the one-trial CSV by its seed column)
study stability "$build" --seeds 2 --rungs naive --scenes dam --sizes 0.1 --seconds 0.2 --grid 0.3:2.7:0.8 \
  --csv "$work/results/stability_seeds.csv" --readme "$work/README.md" 2> "$work/seeds.log" \
  || { cat "$work/seeds.log"; fail "study.stability --seeds"; }
[ "$(grep -c '^dam,naive,0.1,0.2,0.3,' "$work/results/stability_seeds.csv")" -eq 3 ] \
  || fail "stability_seeds.csv has not 3 trials (seeds 0, 1, 2) at c0 dt/h = 0.3"
grep -q '^dam,naive,0.1,0.2,0.3,2,1e-06,' "$work/results/stability_seeds.csv" || fail "no perturbed trial of seed 2"
grep -q '| dam | naive | 0.1 |' "$work/README.md" || fail "stability-seeds table not written"
grep -q '| nostate |' "$work/README.md" || fail "the seeded run damaged the one-trial stability table"
$py "$src/plots/stability_seeds.py" "$work/results/stability_seeds.csv" "${reg[@]}" -o "$work/plots/seeds.png" \
  > /dev/null && test -s "$work/plots/seeds.png" || fail "plots/stability_seeds.py"
study stability "$build" --from-csv "$work/results/stability_seeds.csv" --readme "$work/run/README.md" 2> /dev/null \
  || fail "study.stability --from-csv of a seeded CSV"
grep -q '<!-- stability-seeds-table:begin' "$work/run/README.md" || fail "no seeded table in the run page from --from-csv"
! study stability "$build" --seeds 2 --perturb 0 2> /dev/null || fail "study.stability accepted --perturb 0 with --seeds"

# validation: coarse, short
study validation "$build" --rung nostate --mm-sizes 0.05 --still-sizes 0.05 --still-seconds 0.3 \
--members 2 --results "$work/results" --readme "$work/README.md" 2> "$work/val.log" \
  || { cat "$work/val.log"; fail "study.validation"; }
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
study spacing "$build" --ratios 1.3,2 --mm-sizes 0.1 --still-sizes 0.05 --members 1 \
  --still-seconds 0.05 --bench-h 0.1 --csv "$work/results/spacing.csv" --readme "$work/README.md" \
  2> "$work/spacing.log" || { cat "$work/spacing.log"; fail "study.spacing"; }
grep -q '<!-- spacing-table:begin' "$work/README.md" || fail "spacing table not written"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
         $col["bench_rung"] == "simdpar" { nb[$1 + 0] = $col["neighbours_per_particle"] }
         END { exit !(nb[2] > nb[1.3]) }' "$work/results/spacing.csv" \
  || fail "no more neighbours at R = 2 than at 1.3"
! study spacing "$build" --ratios 5 --csv "$work/x.csv" 2> /dev/null || fail "study.spacing accepted R = 5"

# side by side: the physics benchmark, tiny, into its table
"$build/bin/sph_bench_physics" --sizes=0.05 --benchmark_min_time=0.01 --benchmark_repetitions=2 \
  --benchmark_report_aggregates_only=true --benchmark_out="$work/physics.json" --benchmark_out_format=json \
  > /dev/null || fail "sph_bench_physics"
study ab_tables physics "$work/physics.json" --csv "$work/results/physics.csv" \
  --readme "$work/README.md" > /dev/null 2>&1 || fail "study.ab_tables physics"
grep -q 'viscous / inviscid' "$work/README.md" || fail "physics table not written"
! "$build/bin/sph_bench_physics" --sizes=abc > /dev/null 2>&1 || fail "sph_bench_physics accepted --sizes=abc"
for m in accuracy accuracy-wcsph validation stability stability-seeds physics bbox spacing convergence convergence-errors convergence-orders; do
  grep -q "^before $m" "$work/README.md" && grep -q "^after $m" "$work/README.md" || fail "the page around $m damaged"
done

# convergence over resolution: two rungs (float and double), three h, two members, a short run; the CSV's rows and
# columns, finite orders, the three tables in the page, both figures, and bad arguments refused with exit 2
conv=(--hs 0.05,0.04,0.03 --ref-h 0.02 --members 2 --ref-members 2 --t-end 0.1 --dt-h 0.05 --dts 2.5e-4,1.25e-4,6.25e-5
      --ref-dt 3.125e-5 --still-hs 0.05,0.04,0.03 --still-ref-h 0.02 --still-seconds 0.05 --still-members 2
      --still-ref-members 2 --still-rungs nostate,nostate-f64 --bootstrap 20 "${reg[@]}")
study convergence "$build" "${conv[@]}" --rungs nostate,nostate-f64 --ref-rung nostate \
  --csv "$work/results/convergence.csv" --readme "$work/README.md" 2> "$work/conv.log" \
  || { cat "$work/conv.log"; fail "study.convergence"; }
csv="$work/results/convergence.csv"
head -1 "$csv" | grep -q '^kind,study,scene,rung,precision,.*,error,error_lo,error_hi,noise_floor,.*,order,order_se,' \
  || fail "convergence.csv lacks its columns: $(head -1 "$csv")"
count() {  # count KIND STUDY SCENE: the rows of that kind, study and scene whose status is ok
  awk -F, -v k="$1" -v s="$2" -v sc="$3" 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    $col["kind"] == k && $col["study"] == s && $col["scene"] == sc && $col["status"] == "ok" { n++ } END { print n + 0 }' "$csv"
}
# runs: dam-mm 2 references x 2 members, 2 rungs x 3 h x 2 members, 3 dt x 2 members; still 2 + 2 x 3 x 2
[ "$(count run reference dam-mm)" -eq 2 ] && [ "$(count run dt-reference dam-mm)" -eq 2 ] \
  && [ "$(count run h dam-mm)" -eq 12 ] && [ "$(count run dt dam-mm)" -eq 6 ] \
  && [ "$(count run reference still)" -eq 2 ] && [ "$(count run h still)" -eq 12 ] || fail "convergence.csv run rows"
# errors: dam-mm 6 measures x 3 h x 2 rungs and 6 x 3 dt; still 4 x 3 x 2; orders: one per measure and rung (+ dt)
[ "$(count error h dam-mm)" -eq 36 ] && [ "$(count error dt dam-mm)" -eq 18 ] && [ "$(count error h still)" -eq 24 ] \
  || fail "convergence.csv error rows"
[ "$(count order h dam-mm)" -eq 12 ] && [ "$(count order dt dam-mm)" -eq 6 ] && [ "$(count order h still)" -eq 8 ] \
  || fail "convergence.csv order rows"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
         $1 == "order" { o = $col["order"]; s = $col["order_se"]
                         if (o !~ /^-?[0-9.]+(e-?[0-9]+)?$/ || s !~ /^[0-9.]+(e-?[0-9]+)?$/) { print "order " o " +- " s; bad = 1 } }
         $1 == "error" && $col["status"] == "ok" && $col["error"] == "" && $col["observable"] != "front" { bad = 1 }
         END { exit bad }' "$csv" || fail "an order or an error is not a finite number"
grep -q ',double,' "$csv" && grep -q ',float,' "$csv" || fail "convergence.csv lacks float or double rows"
grep -q '<!-- convergence-table:begin' "$work/README.md" && grep -q '| dam-mm front vs the reference | one run | ' "$work/README.md" \
  || fail "convergence budget table not written"
grep -q '| still: pressure slope vs hydrostatics |' "$work/README.md" || fail "convergence errors table not written"
grep -q '| order p of the error | in h: `nostate` | in h: `nostate` (double) | in dt: `nostate`' "$work/README.md" \
  || fail "convergence orders table not written"
grep -Eq 'Still water (approaches|does not converge to) hydrostatics' "$work/README.md" && grep -q 'The work-precision diagram: [0-9]* of [0-9]* points' "$work/README.md" \
  || fail "no convergence findings"
$py "$src/plots/convergence.py" "$csv" -o "$work/plots/convergence.png" > /dev/null || fail "plots/convergence.py"
test -s "$work/plots/convergence.png" && test -s "$work/plots/convergence_order.png" || fail "no convergence figures"
study convergence --from-csv "$csv" --readme "$work/run/README.md" 2> /dev/null \
  || fail "study.convergence --from-csv"
grep -q '<!-- convergence-orders-table:begin' "$work/run/README.md" || fail "no tables in the run page from --from-csv"
refused() {  # refused WHAT ARGS...: exit 2 and one line on stderr, nothing written
  local what=$1; shift
  set +e; study convergence "$build" "${conv[@]}" "$@" --csv "$work/bad.csv" 2> "$work/bad.log"; local rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "study.convergence accepted $what (exit $rc)"
  [ "$(wc -l < "$work/bad.log")" -eq 1 ] || { cat "$work/bad.log"; fail "study.convergence: not one line for $what"; }
  [ ! -e "$work/bad.csv" ] || fail "study.convergence wrote a CSV for $what"
}
refused "an unknown rung" --rungs nostate,no-such-rung
grep -q "unknown rung 'no-such-rung'" "$work/bad.log" || fail "no message naming the unknown rung"
refused "a double build that does not exist" --rungs simd-f64
refused "two h" --hs 0.05,0.04
refused "a reference coarser than an h" --ref-h 0.04
refused "one member" --members 1
refused "an unknown option" --no-such-option
refused "h = abc" --hs abc,0.04,0.03

# the soak: a tiny run, checkpointed, killed twice (SIGKILL, then SIGTERM and the resume command it prints) and
# restarted, must end with the uninterrupted run's bytes, and so must a read probe's restart over the finished file;
# its table, the same again from its JSON and from its CSV; the negative control: one byte of the soaked output
# flipped before the comparison (a test-only flag) must fail it with exit 1, the runs recorded and no table
soak=(--size 0.01 --frames 6 --steps-per-frame 3000 --threads 1 --probes 1)
study soak "$build" "${soak[@]}" --kills 2 --csv "$work/soak/soak.csv" --json "$work/soak/soak.json" \
  --readme "$work/soak/README.md" 2> "$work/soak.log" || { cat "$work/soak.log"; fail "study.soak"; }
page="$work/soak/README.md"
grep -q '^| soak 1 | 0 | [0-9,]* | SIGKILL' "$page" && grep -q '^| soak 2 | [0-9,]* | [0-9,]* | SIGTERM' "$page" \
  && grep -Eq '^\| soak 3 \|.*\| same bytes \|$' "$page" && grep -Eq '^\| probe 1 \|.*\| same bytes \|$' "$page" \
  || { cat "$page"; fail "the soak table lacks its kills, its last segment or its probe"; }
grep -q "Its output is byte for byte the uninterrupted run's" "$page" || fail "the soak table does not say the bytes matched"
sed -n '/<!-- soak-table:begin/,/<!-- soak-table:end/p' "$page" | sed '1d;$d' > "$work/soak/run.md"
study soak - --from-json "$work/soak/soak.json" > "$work/soak/json.md" 2> /dev/null || fail "study.soak --from-json"
study soak - --from-csv "$work/soak/soak.csv" > "$work/soak/csv.md" 2> /dev/null || fail "study.soak --from-csv"
cmp -s "$work/soak/run.md" "$work/soak/json.md" && cmp -s "$work/soak/run.md" "$work/soak/csv.md" \
  || fail "the soak table from --from-json or --from-csv is not the run's"
set +e
study soak "$build" "${soak[@]}" --kills 1 --probes 0 --test-corrupt-output --csv "$work/soak/bad.csv" \
  --json "$work/soak/bad.json" --readme "$work/soak/bad.md" 2> "$work/soak_bad.log"
rc=$?
set -e
[ "$rc" -eq 1 ] || { cat "$work/soak_bad.log"; fail "study.soak passed a soaked output with a flipped byte (exit $rc)"; }
grep -q "the soaked output differs from the uninterrupted run's: .*first difference at byte" "$work/soak_bad.log" \
  || fail "study.soak's mismatch does not say where the files differ"
grep -q '"matched": false' "$work/soak/bad.json" && [ ! -e "$work/soak/bad.md" ] \
  || fail "study.soak's mismatch: not recorded as unmatched, or a table written"
! study soak "$build" --kills 0 2> /dev/null || fail "study.soak accepted --kills 0"
echo "study pipeline ok"
