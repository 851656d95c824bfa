#!/usr/bin/env bash
# Every rung's output bytes, pinned (issue 24): the sha256 of each rung's file for the default run and for a
# 16,900-particle dam (-s 0.005 -t 5e-5 -F 5 -f 200), serial rungs on one thread, parallel rungs on 1, 2 and 3,
# sph-mpi on 1-4 ranks, against tests/rung_bytes/<SIMD target>.sha256. This is what backs the pages' "no bit
# changed": a refactor that moves code must leave every line of the file as it is.
#
# Only the hashes of the SIMD target this machine dispatches to are asserted (the SIMD rungs' bits depend on the
# vector width; the scalar rungs' do not, but they are recorded per target too, for one file per machine kind).
# A target with no file is a failure that says how to record one.
#
# To refresh the hashes on purpose (a change that is meant to change bits, said so in its commit):
#   tests/rung_bytes.sh BUILD_DIR SOURCE_DIR --record
# then read `git diff tests/rung_bytes/` and name every rung whose line moved in the commit message.
#
# Usage: tests/rung_bytes.sh BUILD_DIR SOURCE_DIR [--record] [--quick] [--only=RUNG,RUNG...]
#   --quick: the default run only
#   --only:  these rungs only (while working on them; the test runs them all)
set -uo pipefail
build="$1" source="$2"
shift 2
record=0 quick=0 only=""
for arg in "$@"; do
  case "$arg" in
    --record) record=1 ;;
    --quick) quick=1 ;;
    --only=*) only=",${arg#--only=}," ;;
    *) echo "usage: $0 BUILD_DIR SOURCE_DIR [--record] [--quick] [--only=RUNG,...]" >&2; exit 2 ;;
  esac
done
bin="$build/bin"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMP_WAIT_POLICY=passive

target=$("$bin/sph_probe" --target) || { echo "FAIL: sph_probe --target"; exit 1; }
expected="$source/tests/rung_bytes/$target.sha256"
echo "SIMD target: $target; hashes: $expected"

# The rungs and their kinds from the registry (`--list`: ident, report name, kind, ...; tab-separated).
mapfile -t rungs < <("$bin/sph-naive" --list |
  awk -F'\t' '!/^#/ {print $1 "\t" $3 "\t" ($6 ~ /double/ ? "yes" : "no") "\t" $7}')
[ "${#rungs[@]}" -gt 20 ] || { echo "FAIL: sph-naive --list gave ${#rungs[@]} rungs"; exit 1; }

# The 16,900-particle case leaves out the rungs whose cost there is minutes (O(n^2) pair loops) or GiB (SingleAlloc's
# grid with room for n in every box): their code is not what a refactor of the back half moves.
slow_rungs=" naive binned singlealloc "
# The wcsph model's rungs (gate wcsph) run its own default case only: its -s is another length (docs/wcsph.md).
small=(-s 0.005 -t 5e-5 -F 5 -f 200)

actual="$work/actual.sha256"
: >"$actual"
hash_run() {  # hash_run LABEL COMMAND...: runs it (output to $work/run.out) and appends "sha256  LABEL"
  local label=$1
  shift
  rm -f "$work/run.out"
  if ! "$@" -o "$work/run.out" >/dev/null 2>"$work/err"; then
    echo "FAIL: $label exited non-zero: $(tail -2 "$work/err")"
    echo "failed  $label" >>"$actual"
    return
  fi
  echo "$(sha256sum <"$work/run.out" | cut -d' ' -f1)  $label" >>"$actual"
}

for entry in "${rungs[@]}"; do
  IFS=$'\t' read -r ident kind has_double gate <<<"$entry"
  [ -n "$only" ] && [[ "$only" != *",$ident,"* ]] && continue
  threads=(1)
  [ "$kind" = parallel ] && threads=(1 2 3)
  precisions=(f32)
  [ "$has_double" = yes ] && precisions+=(f64)
  for precision in "${precisions[@]}"; do
    exe="$bin/sph-$ident"
    [ "$precision" = f64 ] && exe="$bin/sph-$ident-f64"
    [ "$ident" = mpi ] && continue  # under mpirun, below
    for t in "${threads[@]}"; do
      hash_run "$ident $precision default threads=$t" env OMP_NUM_THREADS="$t" "$exe"
      if [ "$quick" -eq 0 ] && [[ "$slow_rungs" != *" $ident "* ]] && [ "$gate" != wcsph ]; then
        hash_run "$ident $precision h=0.005 threads=$t" env OMP_NUM_THREADS="$t" "$exe" "${small[@]}"
      fi
    done
  done
done

if [ -n "$only" ] && [[ "$only" != *",mpi,"* ]]; then
  :  # not asked for
elif [ -x "$bin/sph-mpi" ] && command -v mpirun >/dev/null; then
  mpi=(timeout 300 mpirun --oversubscribe --bind-to none --mca mpi_yield_when_idle 1 -x OMP_WAIT_POLICY=passive
       -x OMP_NUM_THREADS=1)
  [ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
  for ranks in 1 2 3 4; do
    hash_run "mpi f32 default ranks=$ranks" "${mpi[@]}" -np "$ranks" "$bin/sph-mpi"
    [ "$quick" -eq 0 ] && hash_run "mpi f32 h=0.005 ranks=$ranks" "${mpi[@]}" -np "$ranks" "$bin/sph-mpi" "${small[@]}"
  done
else
  echo "FAIL: sph-mpi or mpirun missing (scripts/deps.sh installs openmpi-bin and libopenmpi-dev)"
  echo "failed  mpi" >>"$actual"
fi

if [ "$record" -eq 1 ]; then
  if [ -n "$only" ] || [ "$quick" -eq 1 ]; then echo "record every run: no --only or --quick with --record" >&2; exit 2; fi
  mkdir -p "$(dirname "$expected")"
  if grep -q '^failed ' "$actual"; then echo "not recorded: some runs failed"; exit 1; fi
  cp "$actual" "$expected"
  echo "recorded $(wc -l <"$expected") hashes in $expected"
  exit 0
fi

if [ ! -f "$expected" ]; then
  echo "FAIL: no hashes for SIMD target $target; record them on a commit you trust with"
  echo "      $0 $build $source --record"
  exit 1
fi
# Compare the lines this run made (the quick run makes a subset) with the recorded ones.
failures=0
while read -r hash label; do
  want=$(awk -v l="$label" '{h = $1; $1 = ""; sub(/^ +/, ""); if ($0 == l) print h}' "$expected")
  if [ -z "$want" ]; then
    echo "FAIL: $label: no recorded hash (a new rung or case: record it)"
    failures=$((failures + 1))
  elif [ "$want" != "$hash" ]; then
    echo "FAIL: $label: sha256 $hash, recorded $want"
    failures=$((failures + 1))
  fi
done <"$actual"
checked=$(wc -l <"$actual")
[ "$failures" -eq 0 ] || { echo "$failures of $checked runs changed bytes"; exit 1; }
echo "ok: $checked runs, every file's bytes as recorded"
