#!/usr/bin/env bash
# A README table from a report (make results): the first table of the section "## HEADING" of a
# report of RESULTS.json alone, between the README's "<!-- NAME" and "<!-- end NAME -->" lines.
# With PROBLEMS (names joined by |), only the rows of those problems (the first column) are kept.
# Usage: readme-section.sh RRBENCH RESULTS.json README.md HEADING NAME [PROBLEMS]
set -euo pipefail
rrbench=$1 results=$2 readme=$3 heading=$4 name=$5 problems=${6:-}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$rrbench" report "$results" --out "$dir/report" > "$dir/log" 2>&1 || { cat "$dir/log" >&2; exit 1; }
awk -v heading="## $heading" -v problems="$problems" '
  $0 == heading { in_section = 1; next }
  in_section && /^\|/ {
    rows++
    # the header and the separator, then the rows (of the problems asked for, when given)
    if (rows <= 2 || problems == "") { print; in_table = 1; next }
    split($0, cell, "|"); gsub(/^ +| +$/, "", cell[2])
    if (index("|" problems "|", "|" cell[2] "|")) print
    in_table = 1; next
  }
  in_table { exit }' "$dir/report/index.md" > "$dir/table.md"
[ "$(wc -l < "$dir/table.md")" -gt 2 ] || { echo "readme-section.sh: no table rows under \"## $heading\" in the report of $results" >&2; exit 1; }
bash "$(dirname "$0")/readme-table.sh" "$dir/table.md" "$readme" "$name"
