#!/usr/bin/env bash
# Every generated block of README.md and docs/*.md that the committed results can give again is what they give:
# each study's table-only mode rewrites its blocks, from results/ alone (nothing runs), into a copy of the pages,
# and the copy must equal the committed pages byte for byte. The negative control: a page with one figure changed
# by hand must be caught.
# Every study has a table-only mode, so every block is regenerated. Blocks in OLDER_TEXT were written by an
# earlier version of their study (the committed run predates a change to the table's wording or columns): they are
# regenerated like the rest, then put back as committed before the comparison, so that they are named, not hidden;
# a rerun of their study takes them off the list.
# Usage: pages_from_results.sh SOURCE_DIR    (PAGES_KEEP=DIR keeps the regenerated pages and CSVs there)
set -euo pipefail
src=$(cd "$1" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export PYTHONDONTWRITEBYTECODE=1
# narrow-ab: the % of capacity column came after the table was written; evict: the curated table's date is its
# first run's, the table-only mode's the first file's by name
OLDER_TEXT="narrow-ab evict"
study() { PYTHONPATH="$src/bench" /usr/bin/python3 -m "study.$1" "${@:2}"; }

# regenerate PAGES_DIR: every block that results/ gives, written into the pages under PAGES_DIR
regenerate() {
  local dir=$1 r="$src/results" tmp="$work/csv"
  local pages=("$dir/README.md" "$dir"/docs/*.md)
  mkdir -p "$tmp"
  local run
  run=$(sed -n 's/^HEADLINE_RUN *?= *//p' "$src/Makefile")
  (cd "$src" && study headline --registry results/registry.tsv --run "$run" --readme "$dir/README.md")
  (cd "$src" && study findings --registry results/registry.tsv --run "$run" --models results --readme "${pages[@]}")
  study summarise "$r/sweep.json" --registry "$r/registry.tsv" --csv "$tmp/sweep.csv" --readme "${pages[@]}"
  study limit "$r/limit.json" --probe "$r/limit_probe.json" --cores "$r/limit_cores.json" --csv "$tmp/limit.csv" \
    --readme "${pages[@]}"
  study accuracy - --from-csv "$r/accuracy.csv" --readme "${pages[@]}"
  study accuracy - --from-csv "$r/accuracy_wcsph.csv" --readme "${pages[@]}"
  study cachegrind --table "$r/cachegrind/summary.csv" --readme "${pages[@]}"
  study convergence --from-csv "$r/convergence.csv" --readme "${pages[@]}"
  study evict --table "$r"/evict_K*_M*.json --csv "$tmp/evict.csv" --readme "${pages[@]}"
  study curves "$r/curves.json" --cachegrind "$r/curves_cachegrind/summary.csv" --csv "$tmp/curves.csv" \
    --readme "${pages[@]}"
  study ab_tables kdtree "$r/kdtree_dam.json" "$r/kdtree_dam-mm.json" "$r"/kdtree_leaf_{2,4,8,16,32}.json \
    --csv "$tmp/kdtree.csv" --readme "${pages[@]}"
  study boxsize "$r"/boxsize_{1,1.25,1.5,2,2.5,3}.json --csv "$tmp/boxsize.csv" --readme "${pages[@]}"
  study ab_tables bbox "$r/bbox_dam-mm.json" "$r/bbox_dam.json" --csv "$tmp/bbox.csv" --readme "${pages[@]}"
  study ab_tables physics "$r/physics_cost.json" --csv "$tmp/physics_cost.csv" --readme "${pages[@]}"
  study skin "$r"/skin_{0.1,0.2,0.3,0.5,0.8}.json --csv "$tmp/skin.csv" --readme "${pages[@]}"
  study mpi - --from-csv "$r/mpi.csv" --readme "${pages[@]}"
  study balance - --from-csv "$r/balance.csv" --readme "${pages[@]}"
  study stability - --from-csv "$r/stability.csv" --readme "${pages[@]}"
  study stability - --from-csv "$r/stability_seeds.csv" --readme "${pages[@]}"
  study validation - --from-csv "$r/validation_dam_mm.csv" --readme "${pages[@]}"
  study spacing - --from-csv "$r/spacing.csv" --readme "${pages[@]}"
  study wcsph --tables "$r" --readme "${pages[@]}"
  # the soak: until its first curated run is committed, the block must say that none is recorded
  if [ -e "$r/soak.json" ]; then study soak - --from-json "$r/soak.json" --readme "${pages[@]}"
  else grep -q '^No soak is recorded in results/ yet' "$dir/docs/soak.md" \
    || { echo "docs/soak.md: no results/soak.json, yet its soak block is not the placeholder"; return 1; }; fi
  study wcsph_limit "$r/wcsph_limit.json" --probe "$r/wcsph_limit_probe.json" --cores "$r/wcsph_limit_cores.json" \
    --csv "$tmp/wcsph_limit.csv" --readme "${pages[@]}"
  study skin "$r"/wcsph_skin_{0.15,0.3,0.5}.json --name wcsph-skin --csv "$tmp/wcsph_skin.csv" --readme "${pages[@]}"
  study models_cost "$r" --csv "$tmp/work_precision_models.csv" --readme "${pages[@]}"
  study ab_tables rounds "$r"/narrow_ab/before_{1,2,3}.json --after "$r"/narrow_ab/after_{1,2,3}.json \
    --name narrow-ab --csv "$tmp/narrow_ab.csv" --readme "${pages[@]}"
  study ab_tables rounds "$r"/rebuild_ab/before_{1,2,3}.json --after "$r"/rebuild_ab/after_{1,2,3}.json \
    --name rebuild-ab --csv "$tmp/rebuild_ab.csv" --readme "${pages[@]}"
  study ab_tables repeats "$r"/rows_capacity/run_{1,2,3,4,5,6}.json --name rows-capacity \
    --csv "$tmp/rows_capacity.csv" --readme "${pages[@]}"
  study ab_tables rounds "$r"/refactor_ab/before_{1,2,3}.json --after "$r"/refactor_ab/after_{1,2,3}.json \
    --name refactor-ab --csv "$tmp/refactor_ab.csv" --readme "${pages[@]}"
  study ab_tables rounds "$r"/refactor_ab_report/before_{1,2,3}.json --after "$r"/refactor_ab_report/after_{1,2,3}.json \
    --name refactor-ab-report --csv "$tmp/refactor_ab_report.csv" --readme "${pages[@]}"
}

# put_back FROM TO NAME...: the blocks NAME of the pages under FROM, as they stand there, into the same pages under TO
put_back() {
  /usr/bin/python3 - "$@" <<'EOF'
import glob, os, re, sys
src, dst, names = sys.argv[1], sys.argv[2], sys.argv[3:]
for page in ["README.md"] + sorted(os.path.relpath(p, src) for p in glob.glob(os.path.join(src, "docs", "*.md"))):
    with open(os.path.join(src, page)) as f:
        before = f.read()
    with open(os.path.join(dst, page)) as f:
        after = f.read()
    for name in names:
        pair = re.compile(r"<!-- " + re.escape(name) + r"-table:begin\b.*?<!-- " + re.escape(name) + r"-table:end -->",
                          re.S)
        old = pair.search(before)
        if old:
            after = pair.sub(lambda _: old.group(0), after, count=1)
    with open(os.path.join(dst, page), "w") as f:
        f.write(after)
EOF
}

# check PAGES_DIR: regenerate a copy of its pages and compare; prints the differences, returns 1 on any
check() {
  local dir=$1 copy="$work/copy" same=0
  rm -rf "$copy" "$work/csv" && mkdir -p "$copy/docs"
  cp "$dir/README.md" "$copy/" && cp "$dir"/docs/*.md "$copy/docs/"
  regenerate "$copy" > "$work/regenerate.log" 2>&1 || { cat "$work/regenerate.log"; echo "regeneration failed"; return 1; }
  if [ -n "${PAGES_KEEP:-}" ]; then mkdir -p "$PAGES_KEEP" && cp -r "$copy/." "$work/csv" "$PAGES_KEEP/"; fi
  put_back "$dir" "$copy" $OLDER_TEXT
  diff -u "$dir/README.md" "$copy/README.md" || same=1
  diff -ru "$dir/docs" "$copy/docs" || same=1
  return $same
}

check "$src" || { echo "the pages are not what the committed results give (above: committed -> regenerated)"; exit 1; }

# the negative controls: one figure changed by hand in a docs table, and one in the front page's findings
edited() {  # edited NAME PAGE SED: a copy of the pages with SED applied to PAGE, which must change it
  rm -rf "$work/edited" && mkdir -p "$work/edited/docs"
  cp "$src/README.md" "$work/edited/" && cp "$src"/docs/*.md "$work/edited/docs/"
  sed -i "$3" "$work/edited/$2"
  ! cmp -s "$src/$2" "$work/edited/$2" || { echo "could not alter the $1"; exit 1; }
  if check "$work/edited" > /dev/null 2>&1; then echo "a hand-edited figure in the $1 was not caught"; exit 1; fi
}
edited "skin table" docs/limit.md '/<!-- skin-table:begin/,/<!-- skin-table:end/ s/^| `simd` | 0.3 | [0-9.]* |/| `simd` | 0.3 | 99.9 |/'
edited "findings" README.md '/<!-- findings-table:begin/,/<!-- findings-table:end/ s/is [0-9.]*x faster than the starter/is 99.9x faster than the starter/'
echo "pages from results ok (older text put back: ${OLDER_TEXT:-none})"
