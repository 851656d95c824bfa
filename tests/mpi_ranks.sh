#!/usr/bin/env bash
# The MPI rung under mpirun (issue 12): the same bytes as its single-process twin, IdOrder, at 1-8 ranks and
# several thread counts; particles crossing slab edges, a rank with no particles, a particle carried past an
# empty slab; a state check failing on one rank stops every rank with exit 3 and whole frames; bad input exits 2
# on every rank before any work; a failure on one rank alone (an exception, out of memory, SIGTERM) ends every rank. Every mpirun is under a timeout, so a hung rank fails the test instead of CI.
# Usage: tests/mpi_ranks.sh BUILD_DIR
set -uo pipefail
bin="$1/bin"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

if ! command -v mpirun >/dev/null; then
  echo "FAIL: mpirun not found (scripts/deps.sh installs openmpi-bin)"
  exit 1
fi
libraries=$(ldd "$bin/sph-mpi")  # not ldd | grep -q: under pipefail, grep's early exit can fail ldd with SIGPIPE
if [[ "$libraries" != *libmpi* ]]; then
  echo "FAIL: $bin/sph-mpi is not linked with MPI (was libopenmpi-dev present when CMake ran?)"
  exit 1
fi

# Root in CI containers; two cores: more ranks than cores must be allowed, waiting ranks must not spin, and ranks
# stay unbound so the scheduler can move one off a core that another process holds.
mpi=(timeout 120 mpirun --oversubscribe --bind-to none --mca mpi_yield_when_idle 1 -x OMP_WAIT_POLICY=passive)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
export OMP_WAIT_POLICY=passive

json_field() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

# run NAME RANKS THREADS ARGS...: sph-mpi's frames in $work/NAME.out, its JSON in $work/NAME.json, status in rc
run() {
  local name=$1 ranks=$2 threads=$3
  shift 3
  "${mpi[@]}" -np "$ranks" -x OMP_NUM_THREADS="$threads" "$bin/sph-mpi" -o "$work/$name.out" --json "$@" \
    >"$work/$name.json" 2>"$work/$name.err"
  rc=$?
}
same_bytes() {  # same_bytes TWIN NAME WHAT
  if ! cmp -s "$work/$1.out" "$work/$2.out"; then fail "$3: $2.out differs from the twin's $1.out"; return; fi
  echo "ok: $3"
}

# --- the default dam: the twin at 1 and 2 threads, then 1-4 ranks ------------------------------------------------
OMP_NUM_THREADS=1 "$bin/sph-idorder" -o "$work/twin.out" >/dev/null || fail "sph-idorder (1 thread) failed"
OMP_NUM_THREADS=2 "$bin/sph-idorder" -o "$work/twin2.out" >/dev/null || fail "sph-idorder (2 threads) failed"
same_bytes twin twin2 "IdOrder: the same bytes on 1 and 2 threads"
# The comparison can fail: SimdPar, the same arithmetic with lists in memory order, differs from its twin.
"$bin/sph-simdpar" -o "$work/simdpar.out" >/dev/null || fail "sph-simdpar failed"
if cmp -s "$work/twin.out" "$work/simdpar.out"; then fail "SimdPar wrote IdOrder's bytes: the comparison tells nothing"; fi
for spec in "1 2" "2 1" "2 2" "3 1" "4 1" "6 1" "8 1"; do
  set -- $spec
  run "dam_r$1_t$2" "$1" "$2"
  [ "$rc" -eq 0 ] || fail "default dam at $1 ranks x $2 threads: exit $rc: $(tail -3 "$work/dam_r$1_t$2.err")"
  same_bytes twin "dam_r$1_t$2" "default dam, $1 ranks x $2 threads: IdOrder's bytes"
done
[ "$(json_field "$work/dam_r4_t1.json" 'd["counters"]["ranks"]')" = 4 ] || fail "the JSON does not say 4 ranks"

# --- a flow that crosses slab edges every few steps (h = 0.02, 1,900 particles, 2,000 steps) --------------------
flow=(-s 0.02 -F 50 -f 40)
OMP_NUM_THREADS=2 "$bin/sph-idorder" "${flow[@]}" -o "$work/flow.out" >/dev/null || fail "sph-idorder flow failed"
for spec in "2 2" "3 1" "4 1" "8 1"; do
  set -- $spec
  run "flow_r$1" "$1" "$2" "${flow[@]}"
  [ "$rc" -eq 0 ] || fail "flow at $1 ranks: exit $rc"
  same_bytes flow "flow_r$1" "dam at h = 0.02, $1 ranks: IdOrder's bytes"
  migrated=$(json_field "$work/flow_r$1.json" 'd["counters"]["migrated_total"]')
  rebuilds=$(json_field "$work/flow_r$1.json" 'd["counters"]["rebuilds_total"]')
  [ "$migrated" -gt 0 ] && [ "$rebuilds" -gt 20 ] ||
    fail "flow at $1 ranks: expected particles to migrate at many rebuilds, got $migrated over $rebuilds"
  # Neighbours only, but for the migration after each re-planning of the slabs (and the first).
  neighbour=$(json_field "$work/flow_r$1.json" 'int(d["counters"]["neighbour_exchanges_total"])')
  global=$(json_field "$work/flow_r$1.json" 'int(d["counters"]["global_exchanges_total"])')
  plans=$(json_field "$work/flow_r$1.json" 'int(d["counters"]["repartitions_total"])')
  [ "$global" -le "$plans" ] && [ "$neighbour" -gt $((100 * global)) ] ||
    fail "flow at $1 ranks: $global all-to-all exchanges for $plans slab plans, $neighbour among neighbours"
done

# --- fixed slabs: rank 1 owns no column at all, so particles leaving rank 0 go straight to rank 2 (past a slab);
# --- and rank 2 of the second cut starts with no particles -----------------------------------------------------
run empty_middle 4 1 "${flow[@]}" --slabs 0.3,0.3,0.6
[ "$rc" -eq 0 ] || fail "an empty middle slab: exit $rc: $(tail -3 "$work/empty_middle.err")"
same_bytes flow empty_middle "4 ranks, rank 1 with no column: IdOrder's bytes"
[ "$(json_field "$work/empty_middle.json" 'd["counters"]["first_column_1"] == d["counters"]["first_column_2"]')" = True ] ||
  fail "--slabs 0.3,0.3,0.6 did not leave rank 1 without columns"
[ "$(json_field "$work/empty_middle.json" 'd["counters"]["migrated_past_a_slab_total"]')" -gt 0 ] ||
  fail "no particle was carried past the empty slab"
run empty_right 4 1 "${flow[@]}" --slabs 0.2,0.9,0.95
[ "$rc" -eq 0 ] || fail "empty right slabs: exit $rc"
same_bytes flow empty_right "4 ranks, the two right slabs empty at the start: IdOrder's bytes"

# --- a state check failing on one rank stops every rank: exit 3, whole frames, the twin's bytes and message -----
blow=(-k 1e6 -f 10)
OMP_NUM_THREADS=1 "$bin/sph-idorder" "${blow[@]}" -o "$work/blow.out" >/dev/null 2>"$work/blow.err"
[ $? -eq 3 ] || fail "the twin's blow-up did not exit 3"
run blow_r2 2 1 "${blow[@]}"
[ "$rc" -eq 3 ] || fail "a blow-up under 2 ranks: exit $rc, expected 3"
same_bytes blow blow_r2 "a failed check at 2 ranks: the twin's frames, whole"
twin_message=$(grep -o 'state check failed at step [^:]*: particle [0-9]*' "$work/blow.err")
mpi_message=$(grep -o 'state check failed at step [^:]*: particle [0-9]*' "$work/blow_r2.err")
if [ -z "$twin_message" ] || [ "$twin_message" != "$mpi_message" ]; then
  fail "the failure message differs: twin '$twin_message', 2 ranks '$mpi_message'"
fi

# --- checkpoint and restart across rank counts: a checkpoint written by N ranks, the output cut after it (as a kill
# --- leaves it), continued on M ranks, ends as the twin's file (IdOrder's bits do not depend on the rank count) -----
OMP_NUM_THREADS=1 "$bin/sph-idorder" -F 12 -f 50 -o "$work/ck_twin.out" >/dev/null || fail "sph-idorder -F 12 failed"
for spec in "4 1" "1 3" "2 4" "3 2"; do
  set -- $spec
  name="ck_$1_$2"
  run "$name" "$1" 1 -F 12 -f 50 --checkpoint "$work/$name.ckpt" --checkpoint-every 235
  [ "$rc" -eq 0 ] || fail "checkpointing at $1 ranks: exit $rc: $(tail -3 "$work/$name.err")"
  grep -q "^steps 470$" "$work/$name.ckpt" || fail "the checkpoint at $1 ranks is not the one after step 470"
  truncate -s $((18 + 10 * 169 * 12 + 100)) "$work/$name.out"
  run "$name" "$2" 1 -F 12 -f 50 --restart "$work/$name.ckpt"
  [ "$rc" -eq 0 ] || fail "restarting on $2 ranks: exit $rc: $(tail -3 "$work/$name.err")"
  same_bytes ck_twin "$name" "a checkpoint from $1 ranks restarted on $2: the uninterrupted twin's bytes"
done
# The comparison can fail: a restart without its checkpoint's frames (the file cut before them) is refused, exit 2.
truncate -s 1000 "$work/ck_4_1.out"
run ck_4_1 2 1 -F 12 -f 50 --restart "$work/ck_4_1.ckpt"
[ "$rc" -eq 2 ] || fail "a restart with an output cut before its checkpoint's frames: exit $rc, expected 2"
[ "$(stat -c %s "$work/ck_4_1.out")" -eq 1000 ] || fail "the refused restart changed the output"

# --- bad input: exit 2 on every rank, before any output is created ---------------------------------------------
for bad in "-s -1" "--slabs 0.5,0.4,0.9" "--slabs 0.5" "--slabs 0.2,x,0.9" "--scene nowhere"; do
  rm -f "$work/bad.out"
  # shellcheck disable=SC2086
  "${mpi[@]}" -np 4 -x OMP_NUM_THREADS=1 "$bin/sph-mpi" $bad -o "$work/bad.out" >"$work/bad.txt" 2>&1
  code=$?
  [ "$code" -eq 2 ] || fail "'$bad' under 4 ranks: exit $code, expected 2"
  [ ! -e "$work/bad.out" ] || fail "'$bad' created the output file"
  [ "$(grep -c 'error:' "$work/bad.txt")" -eq 1 ] || fail "'$bad': expected one error line (from rank 0)"
done

# --- the defaults fit the node: a plain mpirun of 4 ranks on this machine, no OpenMP or binding settings, finishes
# in seconds with IdOrder's bytes (each rank takes the node's cores over its ranks: before, 8 threads on 2 cores
# did not finish in 300 s); 1 rank unbound takes every core; OMP_NUM_THREADS that oversubscribes is one warning
root=()
[ "$(id -u)" -eq 0 ] && root=(--allow-run-as-root)
plain=(timeout 60 env -u OMP_NUM_THREADS -u OMP_WAIT_POLICY mpirun --oversubscribe "${root[@]}")
OMP_NUM_THREADS=1 "$bin/sph-idorder" -o "$work/plain_twin.out" >/dev/null || fail "sph-idorder failed"
start=$(date +%s)
"${plain[@]}" -np 4 "$bin/sph-mpi" -o "$work/plain4.out" --json >"$work/plain4.json" 2>"$work/plain4.err"
code=$? took=$(($(date +%s) - start))
[ "$code" -eq 0 ] || fail "plain mpirun -np 4: exit $code (124: over 60 s)"
[ "$took" -le 30 ] || fail "plain mpirun -np 4 took $took s"
cmp -s "$work/plain4.out" "$work/plain_twin.out" || fail "plain mpirun -np 4: not IdOrder's bytes"
cores=$(nproc)
[ "$(json_field "$work/plain4.json" 'd["threads"]')" -eq $((cores >= 4 ? cores / 4 : 1)) ] \
  || fail "plain mpirun -np 4: $(json_field "$work/plain4.json" 'd["threads"]') threads per rank on $cores cores"
"${plain[@]}" --bind-to none -np 1 "$bin/sph-mpi" --no-output -F 2 --json >"$work/plain1.json" 2>/dev/null
[ "$(json_field "$work/plain1.json" 'd["threads"]')" -eq "$cores" ] || fail "one unbound rank does not take all $cores cores"
timeout 60 mpirun --oversubscribe "${root[@]}" -x OMP_NUM_THREADS="$cores" -np 4 "$bin/sph-mpi" --no-output -F 2 \
  >/dev/null 2>"$work/over.err"
[ "$(grep -c 'sph-mpi: warning: 4 ranks x' "$work/over.err")" -eq 1 ] || fail "no single oversubscription warning"

# --- a failure on one rank alone ends every rank within seconds, in one line naming the rank and the cause ------
# (SPH_MPI_FAULT, read by variants/mpi_main.cpp: rank 2 of 4 fails in its 5th max(), about its 5th step; before
# RunRole::abort_all such a rank returned alone and the other three waited in a collective until the timeout)
for kind in throw oom; do
  start=$(date +%s)
  "${mpi[@]}" -np 4 -x OMP_NUM_THREADS=1 -x SPH_MPI_FAULT="2:5:$kind" "$bin/sph-mpi" -s 0.02 -F 400 --no-output \
    >"$work/fault.txt" 2>&1
  code=$? took=$(($(date +%s) - start))
  [ "$code" -eq 2 ] || fail "a '$kind' fault on rank 2 of 4: exit $code, expected 2 (124: the ranks hung)"
  [ "$took" -le 30 ] || fail "a '$kind' fault on rank 2 of 4 took $took s to end every rank"
  [ "$(grep -c '^sph-mpi: rank ' "$work/fault.txt")" -eq 1 ] || fail "'$kind': expected one line naming the rank"
  case $kind in
    throw) grep -q "^sph-mpi: rank 2: injected fault" "$work/fault.txt" || fail "'throw': the line lacks the cause" ;;
    oom) grep -q "^sph-mpi: rank 2: out of memory for" "$work/fault.txt" || fail "'oom': the line lacks the cause" ;;
  esac
done
# SIGTERM to one rank: mpirun ends the others and names the rank and the signal
"${mpi[@]}" -np 4 -x OMP_NUM_THREADS=1 "$bin/sph-mpi" -s 0.01 -F 100000 --no-output >"$work/term.txt" 2>&1 &
launcher=$!
victim=""
for _ in $(seq 100); do  # up to 10 s for the four ranks to start
  pids=$(pgrep -P "$(pgrep -P "$launcher" -x mpirun || echo 0)" -x sph-mpi | sort -n)
  [ "$(echo "$pids" | grep -c .)" -eq 4 ] && victim=$(echo "$pids" | sed -n 3p) && break
  sleep 0.1
done
if [ -z "$victim" ]; then
  fail "SIGTERM: the four ranks did not start"
  kill "$launcher" 2>/dev/null
else
  sleep 1
  start=$(date +%s)
  kill -TERM "$victim"
  wait "$launcher"
  code=$? took=$(($(date +%s) - start))
  [ "$code" -ne 0 ] && [ "$code" -ne 124 ] || fail "SIGTERM to one rank: exit $code"
  [ "$took" -le 30 ] || fail "SIGTERM to one rank took $took s to end every rank"
  grep -q "exited on signal 15" "$work/term.txt" || fail "SIGTERM to one rank: mpirun did not name it"
fi

if [ "$failures" -gt 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "all MPI checks passed"
