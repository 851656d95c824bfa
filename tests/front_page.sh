#!/usr/bin/env bash
# The curated pages hold together on a fresh clone: the front page's ladder table is what the committed
# results give (and the check rejects a page that differs), the front page stays short, and every link and
# image in README.md and docs/ exists. (That each table's markers live in exactly one page is
# Pages.EachTableInExactlyOnePage.)
# Usage: front_page.sh SOURCE_DIR
set -euo pipefail
src=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$src"
# the run the front page reads is the Makefile's (HEADLINE_RUN), so the test checks what make writes
run=$(sed -n 's/^HEADLINE_RUN *?= *//p' Makefile)
[ -n "$run" ] || { echo "no HEADLINE_RUN in the Makefile"; exit 1; }
headline=(env PYTHONPATH="$PWD/bench" /usr/bin/python3 -m study.headline --registry results/registry.tsv --run "$run")

"${headline[@]}" --readme README.md --check
# the check must fail on a page whose table is not the results': change one figure
sed 's/| `simd` | \([^|]*\)|\([^|]*\)|\([^|]*\)|\([^|]*\)| [0-9.]* |/| `simd` |\1|\2|\3|\4| 99.9 |/' README.md \
  > "$work/README.md"
! cmp -s README.md "$work/README.md" || { echo "could not alter the simd row"; exit 1; }
if "${headline[@]}" --readme "$work/README.md" --check 2> /dev/null; then
  echo "headline --check accepted a page with a wrong figure"; exit 1
fi

# the headline reads one run: a CSV mixing two commits, or lacking a rung, must be refused
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "git_commit") c = i } NR > 1 && NR % 2 == 0 { $c = "0000000" } 1' \
  OFS=, "$run" > "$work/two_runs.csv"
if "${headline[@]/$run/$work/two_runs.csv}" --readme README.md --check 2> "$work/err"; then
  echo "headline accepted a CSV of two runs"; exit 1
fi
grep -q "holds 2 runs" "$work/err" || { echo "headline's refusal of two runs does not say why:"; cat "$work/err"; exit 1; }
grep -v '^simd,' "$run" > "$work/no_simd.csv"
if "${headline[@]/$run/$work/no_simd.csv}" --readme README.md --check 2> "$work/err"; then
  echo "headline accepted a run without simd"; exit 1
fi
grep -q "simd at n = 16,900" "$work/err" || { echo "headline's refusal of a missing rung does not name it:"; cat "$work/err"; exit 1; }

lines=$(wc -l < README.md)
[ "$lines" -le 250 ] || { echo "README.md has $lines lines; the front page is kept to 250"; exit 1; }

# every relative link and image target exists (anchors and web addresses are not checked)
for page in README.md docs/*.md; do
  dir=$(dirname "$page")
  targets=$(grep -o '](\([^)#]*\)' "$page" | sed 's/^](//' | grep -v '^https\?:' || true)
  for target in $targets; do
    [ -e "$dir/$target" ] || { echo "$page links to $target, which does not exist"; exit 1; }
  done
done
# the scripts the pages tell a reader to run directly (the figures; the studies run as modules) can be run directly
for script in plots/*.py; do
  head -1 "$script" | grep -q '^#!' || continue
  [ -x "$script" ] || { echo "$script has a #! line but is not executable"; exit 1; }
done
echo "front page ok"
