#!/usr/bin/env bash
# What `make` writes where, end to end at tiny sizes: a default `make sweep` and `make sweep SWEEP=large` write their
# data, run page and figures under OUT and leave every curated file (README.md, docs/, results/, plots/) as it was;
# `make plots` draws every figure from the committed results; plots/movie.py writes a GIF of several frames; and
# plots/view.py and plots/movie.py refuse bad files with one line and exit 2, and take the run's h, dt and steps per
# frame from its sidecar (RUN.out.json), a flag winning with a one-line warning.
# Usage: make_outputs.sh BUILD_DIR SOURCE_DIR   (BUILD_DIR is passed to make as BUILD: nothing else is built)
set -euo pipefail
build=$1
src=$2
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
export PYTHONDONTWRITEBYTECODE=1

curated() {  # every curated file, with its sha256
  if git -C "$src" rev-parse --is-inside-work-tree > /dev/null 2>&1; then
    (cd "$src" && git ls-files -- README.md docs results plots && \
      git ls-files --others --exclude-standard -- README.md docs results plots) | sort -u
  else
    (cd "$src" && find README.md docs results plots -type f 2> /dev/null | sort)
  fi | (cd "$src" && while read -r f; do [ -f "$f" ] && sha256sum "$f"; done)
}
curated > "$work/before.sha"
[ -s "$work/before.sha" ] || fail "no curated files found under $src"

run_make() {  # run_make LOG ARGS...: make in the source tree on this build (-o all: ctest built it already, so it is
  local log=$1; shift  # neither reconfigured nor rebuilt under the running tests), output kept for a failure
  make -C "$src" --no-print-directory -o all BUILD="$build" VIEW_DIR="$work/view" "$@" > "$work/$log" 2>&1 \
    || { tail -40 "$work/$log"; fail "make $*"; }
}

# a default sweep, tiny
out="$work/out"
run_make sweep.log sweep OUT="$out" SWEEP_SIZES=0.1 SWEEP_REPS=1 SWEEP_RUNGS=naive,nostate,loadbal SWEEP_MIN_TIME=0.01
grep -q "^sweep: tables in $out/README.md, figures in $out/plots/" "$work/sweep.log" || fail "sweep did not say where"
for f in sweep.json sweep.csv registry.tsv README.md plots/dam_break.png plots/fig2_serial_time.png \
         plots/fig3_speedup_naive.png plots/fig5_parallel_speedup_nostate.png plots/fig6_parallel_time.png \
         plots/scaling.png plots/phases.png; do
  [ -s "$out/$f" ] || fail "make sweep wrote no $f"
done
grep -q "^loadbal,49,0.1,[^,]*,2,[0-9]*,median," "$out/sweep.csv" || fail "no 2-thread median row in sweep.csv"
grep -q "^simdpar	SimdPar	parallel	" "$out/registry.tsv" || fail "registry.tsv lacks simdpar"
head -1 "$out/README.md" | grep -q "^<!-- run page written by make" || fail "the run page has no header"
grep -q '| `nostate` |' "$out/README.md" && grep -q '| `loadbal` |' "$out/README.md" || fail "run page tables"

# the large sweep into the same run page: its table is appended, the ladder tables stay
run_make large.log sweep SWEEP=large OUT="$out" LIMIT_SIZES=0.1 LIMIT_RUNGS=nostate,simd,simdpar LIMIT_REPS=1 \
  LIMIT_MIN_TIME=0.01
[ -s "$out/limit.csv" ] && [ -s "$out/limit_cores.json" ] && [ -s "$out/plots/limit.png" ] || fail "large sweep outputs"
for m in ladder parallel limit; do
  [ "$(grep -c "<!-- $m-table:begin" "$out/README.md")" = 1 ] || fail "run page has not exactly one $m table"
done
grep -q "Against the targets, in this run" "$out/README.md" || fail "no limit findings in the run page"

# every figure from the committed results, nothing run
run_make plots.log plots FROM="$src/results" TO="$work/figs"
for f in fig2_serial_time fig3_speedup_naive fig4_speedup_singlealloc fig5_parallel_speedup_nostate \
         fig6_parallel_time fig7_speedup_static scaling phases limit work_precision work_precision_t0.03 \
         work_precision_limit_t0.03 validation_dam_mm validation_still cachegrind \
         validation_simdpar/validation_dam_mm validation_simdpar/validation_still \
         validation_rows/validation_dam_mm validation_rows/validation_still stability_seeds; do
  [ -s "$work/figs/$f.png" ] || fail "make plots drew no $f.png"
done
! grep -q "not drawn" "$work/plots.log" || { grep "not drawn" "$work/plots.log"; fail "make plots skipped a figure"; }

# the animation of a tiny run
"$build/bin/sph-naive" -s 0.1 -F 8 -f 20 -o "$work/tiny.out" > /dev/null
$py "$src/plots/movie.py" "$work/tiny.out" -o "$work/tiny.gif" --every 2 --dpi 40 > /dev/null || fail "movie.py"
frames=$($py -c 'import sys; from PIL import Image; print(Image.open(sys.argv[1]).n_frames)' "$work/tiny.gif")
[ "$frames" -gt 1 ] || fail "the GIF has $frames frame(s)"
$py "$src/plots/view.py" "$work/tiny.out" -o "$work/tiny.png" > /dev/null && [ -s "$work/tiny.png" ] || fail "view.py"

# bad files: one line on stderr naming the file, exit 2, no traceback, from both readers
head -c 40 "$work/tiny.out" > "$work/truncated.out"                                # a partial first frame
head -c 14 "$work/tiny.out" > "$work/header.out"                                   # a truncated header
printf 'SPHView01\n\377\377\377\377\0\0\0\0' > "$work/huge.out"                    # n = 2^32 - 1
printf 'SPHView01\n\0\0\3\350\0\0\0\0xxxxxxxxxxxx' > "$work/short.out"             # n = 1000, one particle's bytes
printf 'SPHView01\n\0\0\0\0\0\0\0\0' > "$work/zero.out"                            # n = 0
printf 'not a view file at all' > "$work/magic.out"
: > "$work/empty.out"
mkdir "$work/dir.out"
for bad in truncated header huge short zero magic empty dir; do
  for tool in view movie; do
    set +e
    $py "$src/plots/$tool.py" "$work/$bad.out" -o "$work/bad.gif" > /dev/null 2> "$work/err.txt"
    rc=$?
    set -e
    [ "$rc" = 2 ] || { cat "$work/err.txt"; fail "$tool.py exited $rc on $bad.out, not 2"; }
    [ "$(wc -l < "$work/err.txt")" = 1 ] || { cat "$work/err.txt"; fail "$tool.py: not one line on $bad.out"; }
    grep -q "$work/$bad.out: " "$work/err.txt" || { cat "$work/err.txt"; fail "$tool.py's line does not name $bad.out"; }
  done
done
# a run killed while writing a frame: its whole frames are drawn with one warning line; --strict refuses it
head -c $((18 + 3 * 49 * 12 + 7)) "$work/tiny.out" > "$work/killed.out"                # 3 frames of 49 particles
cp "$work/tiny.out.json" "$work/killed.out.json"  # written before frame 0, so a killed run has its sidecar
for tool in view:png movie:gif; do
  ext=${tool#*:} tool=${tool%:*}
  $py "$src/plots/$tool.py" "$work/killed.out" -o "$work/killed.$ext" > /dev/null 2> "$work/err.txt" \
    || { cat "$work/err.txt"; fail "$tool.py refused a file with a partial last frame"; }
  [ "$(wc -l < "$work/err.txt")" = 1 ] && grep -q "warning: $work/killed.out: ends in a partial frame .*read its 3 whole frames" \
    "$work/err.txt" || { cat "$work/err.txt"; fail "$tool.py's warning on killed.out"; }
  set +e
  $py "$src/plots/$tool.py" "$work/killed.out" -o "$work/killed.$ext" --strict > /dev/null 2> "$work/err.txt"; rc=$?
  set -e
  [ "$rc" = 2 ] && grep -q "partial last frame: 3 whole frames" "$work/err.txt" \
    || { cat "$work/err.txt"; fail "$tool.py --strict: rc $rc on killed.out"; }
done
# the run's sidecar, RUN.out.json: view.py and movie.py take h, dt and steps per frame from it and say so in one line
# on stdout; a flag wins, with one warning line where the sidecar says otherwise; no sidecar, no flag and n not the
# default dam's 169: one warning line; a sidecar that is not one: one line naming it and exit 2
"$build/bin/sph-naive" -s 0.02 -F 3 -f 10 -t 5e-5 -o "$work/fine.out" > /dev/null               # n = 1089
[ -s "$work/fine.out.json" ] || fail "sph-naive wrote no sidecar fine.out.json"
used="scene dam, h = 0.02, spacing ratio 1.3, dt = 5e-05, 10 steps per frame, 0.0005 s a frame"
sidecar_run() {  # sidecar_run TOOL FILE ARGS...: TOOL.py on FILE, stdout in out.txt, stderr in err.txt, which must
  local tool=$1 file=$2; shift 2  # succeed
  local out=("$work/side.png"); [ "$tool" = movie ] && out=("$work/side.gif" --dpi 30)
  $py "$src/plots/$tool.py" "$work/$file" -o "${out[@]}" "$@" > "$work/out.txt" 2> "$work/err.txt" \
    || { cat "$work/err.txt"; fail "$tool.py $file $*"; }
}
for tool in view movie; do
  sidecar_run "$tool" fine.out
  grep -qF "$tool.py: $work/fine.out: $used ($work/fine.out.json)" "$work/out.txt" && [ ! -s "$work/err.txt" ] \
    || { cat "$work/out.txt" "$work/err.txt"; fail "$tool.py did not take h, dt, steps per frame from fine.out.json"; }
done
sidecar_run view fine.out -s 0.02 --dt 2e-4  # -s agrees with the sidecar, --dt does not
grep -qF "h = 0.02, spacing ratio 1.3, dt = 0.0002, 10 steps per frame, 0.002 s a frame ($work/fine.out.json; -s, \
--dt given)" "$work/out.txt" && [ "$(wc -l < "$work/err.txt")" = 1 ] \
  && grep -qF "view.py: warning: --dt 0.0002 was given, but $work/fine.out.json says 5e-05: using the flag" \
  "$work/err.txt" \
  || { cat "$work/out.txt" "$work/err.txt"; fail "view.py --dt against the sidecar"; }
sidecar_run movie fine.out --every 2 --steps-per-frame 20 -s 0.03
[ "$(wc -l < "$work/err.txt")" = 1 ] && grep -qF "movie.py: warning: -s 0.03 was given, but $work/fine.out.json says \
0.02; --steps-per-frame 20 was given, but $work/fine.out.json says 10: using the flags" "$work/err.txt" \
  && grep -qF "h = 0.03, spacing ratio 1.3, dt = 5e-05, 20 steps per frame" "$work/out.txt" \
  || { cat "$work/out.txt" "$work/err.txt"; fail "movie.py's flags against the sidecar"; }
cp "$work/fine.out" "$work/bare.out"  # the frames without their sidecar
sidecar_run view bare.out
[ "$(wc -l < "$work/err.txt")" = 1 ] && grep -qF "view.py: warning: no sidecar ($work/bare.out.json) and n = 1089 is \
not the default dam's 169" "$work/err.txt" \
  && grep -qF "dt = 1e-04, 100 steps per frame, 0.01 s a frame (the defaults: no " "$work/out.txt" \
  || { cat "$work/out.txt" "$work/err.txt"; fail "view.py on a run of another n without a sidecar"; }
sidecar_run movie bare.out --every 2 -s 0.02 --dt 5e-5 --steps-per-frame 10  # its parameters given: no warning
grep -qF "$used (the defaults: no $work/bare.out.json; -s, --dt, --steps-per-frame given)" "$work/out.txt" \
  && [ ! -s "$work/err.txt" ] || { cat "$work/out.txt" "$work/err.txt"; fail "movie.py with flags and no sidecar"; }
for bad in 'json:{"format": "sph-run 1", "h": 0.02' 'format:{"format": "sph-run 2", "h": 0.02}'; do
  printf '%s' "${bad#*:}" > "$work/bare.out.json"
  for tool in view movie; do
    set +e
    $py "$src/plots/$tool.py" "$work/bare.out" -o "$work/bad.gif" > /dev/null 2> "$work/err.txt"; rc=$?
    set -e
    [ "$rc" = 2 ] && [ "$(wc -l < "$work/err.txt")" = 1 ] && grep -q "^$work/bare.out.json: not a run sidecar" \
      "$work/err.txt" || { cat "$work/err.txt"; fail "$tool.py on a sidecar that is not one (${bad%%:*}): rc $rc"; }
  done
done
# without numpy (python -S: no site packages) a plots script says so in one line, or reruns itself with /usr/bin/python3
set +e
$py -S "$src/plots/view.py" "$work/tiny.out" -o "$work/s.png" > /dev/null 2> "$work/err.txt"; rc=$?
set -e
[ "$rc" = 2 ] && [ "$(wc -l < "$work/err.txt")" = 1 ] && grep -q "make deps-plots" "$work/err.txt" \
  || { cat "$work/err.txt"; fail "view.py without numpy: rc $rc"; }
ln -s "$py" "$work/python3"
"$work/python3" -S "$src/plots/view.py" "$work/tiny.out" -o "$work/s.png" > /dev/null || fail "no rerun with $py"
[ -s "$work/s.png" ] || fail "the rerun drew nothing"
$py -S "$src/plots/movie.py" "$work/tiny.out" -o "$work/x.mp4" > /dev/null 2>&1 && fail "movie.py -S succeeded"

# and no curated file changed
curated > "$work/after.sha"
diff "$work/before.sha" "$work/after.sha" || fail "a curated file changed or appeared (above)"
echo "make outputs ok"
