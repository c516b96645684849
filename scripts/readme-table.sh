#!/usr/bin/env bash
# Puts the table in TABLE.md between the README's "<!-- NAME" and "<!-- end NAME -->" lines
# (make results; NAME is "table" unless given). Usage: readme-table.sh TABLE.md README.md [NAME]
set -euo pipefail
table=$1 readme=$2 name=${3:-table}
awk -v table="$table" -v start="<!-- $name" -v stop="<!-- end $name -->" '
  index($0, start) == 1 && index($0, stop) != 1 { print; while ((getline line < table) > 0) print line; skip = 1; next }
  index($0, stop) == 1 { skip = 0 }
  !skip { print }
' "$readme" > "$readme.tmp"
mv "$readme.tmp" "$readme"
