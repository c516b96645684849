#!/usr/bin/env bash
# The README's gap table (make results): the table of the section "Gap to the optimum" of a report
# of RESULTS.json alone, between the README's "<!-- gaps" and "<!-- end gaps -->" lines.
# Usage: readme-gaps.sh RRBENCH RESULTS.json README.md
set -euo pipefail
rrbench=$1 results=$2 readme=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$rrbench" report "$results" --out "$dir/report" > "$dir/log" 2>&1 || { cat "$dir/log" >&2; exit 1; }
awk '/^## Gap to the optimum/ { in_section = 1 } in_section && /^\|/ { print; in_table = 1; next } in_table { exit }' \
  "$dir/report/index.md" > "$dir/gaps.md"
[ -s "$dir/gaps.md" ] || { echo "readme-gaps.sh: no gap table in the report of $results" >&2; exit 1; }
bash "$(dirname "$0")/readme-table.sh" "$dir/gaps.md" "$readme" gaps
