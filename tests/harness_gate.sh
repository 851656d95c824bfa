#!/usr/bin/env bash
# The sweep's promise, end to end: a rung that fails its gate stops sph_bench with exit 3 before anything is
# timed (no benchmark output at all), naming the rung, its gate and its errors; the same sweep without the
# fault passes. Usage: harness_gate.sh BUILD_DIR
set -euo pipefail
build=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

for fault in nostate simd; do  # a naive-gate rung and an f64-gate rung
  set +e
  "$build/bin/sph_bench" --sizes=0.1,0.07 --rungs=naive,nostate,simd --fault=$fault --benchmark_min_time=0.01 \
    --benchmark_out="$work/$fault.json" --benchmark_out_format=json > "$work/$fault.out" 2> "$work/$fault.err"
  status=$?
  set -e
  [ "$status" = 3 ] || { echo "--fault=$fault: exit $status, want 3"; cat "$work/$fault.err"; exit 1; }
  grep -q "VALIDATION FAILED (gate [a-z0-9]*): $fault at h = 0.1" "$work/$fault.err" ||
    { echo "--fault=$fault: no message naming the rung"; cat "$work/$fault.err"; exit 1; }
  [ ! -s "$work/$fault.out" ] || { echo "--fault=$fault: something was timed"; cat "$work/$fault.out"; exit 1; }
  [ ! -e "$work/$fault.json" ] || { echo "--fault=$fault: a benchmark file was written"; exit 1; }
done
# the control: the same points without a fault are validated and timed
"$build/bin/sph_bench" --sizes=0.1 --rungs=naive,nostate,simd --benchmark_min_time=0.01 \
  --benchmark_out="$work/ok.json" --benchmark_out_format=json > /dev/null
grep -q "\"name\": \"simd/h:0.1/threads:1/real_time\"" "$work/ok.json" || { echo "the control timed nothing"; exit 1; }
if "$build/bin/sph_bench" --fault=no-such-rung --benchmark_min_time=0.01 > /dev/null 2>&1; then
  echo "--fault=no-such-rung accepted"; exit 1
fi
echo "harness gate ok"
