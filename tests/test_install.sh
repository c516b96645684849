#!/usr/bin/env bash
# Installs the suite into a temporary prefix, builds examples/custom-method against it with
# find_package(rrbench), and runs its executable: the out-of-tree method appears beside the suite's
# and runs through the same runner. Usage: test_install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S "$src/examples/custom-method" -B "$tmp/example" -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/example" -j 2 >/dev/null
list=$("$tmp/example/my-bench" list)
grep -q "example-damped-pinv  \[approximate tracking\]" <<<"$list" || { echo "method not listed"; exit 1; }
grep -q "lambda = 0.05" <<<"$list" || { echo "option default not listed"; exit 1; }
grep -q "hs-pinv" <<<"$list" || { echo "suite methods missing"; exit 1; }
"$tmp/example/my-bench" run -p paper-3r -m example-damped-pinv:lambda=0.01 -m hs-pinv --out "$tmp/r.json" >"$tmp/table.md"
grep -q "| paper-3r | example-damped-pinv:lambda=0.01 | ok |" "$tmp/table.md" || { cat "$tmp/table.md"; exit 1; }
grep -q '"lambda": 0.01' "$tmp/r.json" || { echo "options not recorded"; exit 1; }
# The same suites run through the example's executable: "*" takes the out-of-tree method too, from
# the installed suite folder, with a grid over its option; the report draws it.
cat >"$tmp/mine.json" <<'JSON'
{"name": "mine", "experiments": [{"problems": ["paper-3r"], "methods": ["example-damped-pinv:lambda=[0.01,0.1]", "hs-pinv"]}]}
JSON
"$tmp/example/my-bench" suite "$tmp/mine.json" --out "$tmp/s.json" >"$tmp/suite.md"
grep -q "| paper-3r | example-damped-pinv:lambda=0.1 | ok |" "$tmp/suite.md" || { cat "$tmp/suite.md"; exit 1; }
RRB_SUITE_DIR="$tmp/prefix/share/rrbench/suites" "$tmp/example/my-bench" suite baselines --dry-run >"$tmp/dry.txt"
grep -q "paper-3r  example-damped-pinv " "$tmp/dry.txt" || { echo "baselines suite lacks the method"; cat "$tmp/dry.txt"; exit 1; }
"$tmp/example/my-bench" report "$tmp/s.json" --out "$tmp/report" 2>/dev/null
grep -q "example-damped-pinv" "$tmp/report/index.md" || { echo "report lacks the method"; exit 1; }
# The installed rrbench runs on its own too, with the installed catalogue.
installed=$(RRB_CATALOGUE_DIR="$tmp/prefix/share/rrbench/catalogue" "$tmp/prefix/bin/rrbench" list)
grep -q "paper-3r" <<<"$installed" || { echo "installed rrbench has no catalogue"; exit 1; }
echo "install test: 1 passed, 0 failed"
