#!/usr/bin/env bash
# Puts the table in TABLE.md between the README's "<!-- table" and "<!-- end table -->" lines
# (make results). Usage: readme-table.sh TABLE.md README.md
set -euo pipefail
table=$1 readme=$2
awk -v table="$table" '
  /^<!-- table/ { print; while ((getline line < table) > 0) print line; skip = 1; next }
  /^<!-- end table -->/ { skip = 0 }
  !skip { print }
' "$readme" > "$readme.tmp"
mv "$readme.tmp" "$readme"
