#!/usr/bin/env bash
# Two builds of one rung timed at the same moment, one on each core, then with the cores swapped: on a machine
# whose speed drifts within seconds (this VM: results/limit_cores.json), both sides of a pair see the same
# machine, and swapping cancels the cores' difference. Prints each run's wall seconds, the ratio B / A of each
# pair, and the geometric mean of the ratios (below 1: B is faster).
#
#   bench/paired.sh ROUNDS BIN_A BIN_B [rung options...]
#   e.g. bench/paired.sh 3 before/sph-simd build/bin/sph-simd -s 0.000625 -t 6.25e-6 -F 2 -f 100
#
# Needs two cores and the same work on both sides (two builds whose bits agree); the rung runs with --no-output.
set -euo pipefail
if [ $# -lt 4 ] || ! [[ "$1" =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: bench/paired.sh ROUNDS BIN_A BIN_B RUNG_OPTIONS... (ROUNDS >= 1; see the header)" >&2
  exit 2
fi
rounds=$1 a=$2 b=$3
shift 3
for bin in "$a" "$b"; do [ -x "$bin" ] || { echo "bench/paired.sh: $bin is not an executable rung" >&2; exit 2; }; done
cores=$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)  # nproc itself honours OMP_NUM_THREADS
[ "$cores" -ge 2 ] || { echo "bench/paired.sh: needs two cores (nproc says $cores)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
one() {  # core binary out: wall seconds of one run into out
  local start end
  start=$(date +%s.%N)
  taskset -c "$1" "$2" "${@:4}" --no-output > /dev/null
  end=$(date +%s.%N)
  awk -v s="$start" -v e="$end" 'BEGIN { printf "%.3f\n", e - s }' > "$3"
}
echo "A: $a"
echo "B: $b"
echo "options: $*"
for r in $(seq "$rounds"); do
  for cores in "0 1" "1 0"; do
    read -r ca cb <<< "$cores"
    one "$ca" "$a" "$tmp/a" "$@" &
    one "$cb" "$b" "$tmp/b" "$@" &
    wait
    echo "round $r: A on core $ca $(cat "$tmp/a") s, B on core $cb $(cat "$tmp/b") s"
  done
done | tee "$tmp/log"
awk '/^round/ { r = $13 / $7; s += log(r); n++ } END { printf "geometric mean of B / A over %d pairs: %.3f\n", n, exp(s / n) }' "$tmp/log"
