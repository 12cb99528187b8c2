#!/usr/bin/env bash
# Bit-identity check for refactors: every shipped scenario, sweep and example, run by one
# build, compared file by file with the same runs of another build.
#
#   scripts/compare-results.sh record DIR    # before the change: write DIR
#   scripts/compare-results.sh compare DIR   # after it: rerun, compare with DIR
#
# Uses target/release/cdock (override with CDOCK_BIN) and, for the examples, the Python of
# .venv with the package installed from this tree (skipped with a note when absent). The
# manifest (files.json) and stats.json hold no times or paths, so every file is compared
# byte for byte; examples are compared by their printed output.
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-}
dir=${2:-}
if [[ ( $mode != record && $mode != compare ) || -z $dir ]]; then
    echo "usage: $0 record|compare DIR" >&2
    exit 2
fi
bin=${CDOCK_BIN:-target/release/cdock}
[[ -x $bin ]] || { echo "no $bin: run cargo build --release -p cdock-cli" >&2; exit 2; }
python=.venv/bin/python

out=$dir
if [[ $mode == compare ]]; then
    out=$(mktemp -d)
    trap 'rm -rf "$out"' EXIT
else
    rm -rf "$dir"
    mkdir -p "$dir"
fi

# run NAME ARGS...: one cdock run or sweep into $out/NAME.
run() {
    local name=$1
    shift
    "$bin" "$@" --out "$out/$name" > "$out/$name.log" 2>&1 \
        || { echo "FAILED: cdock $* (see $out/$name.log)" >&2; cat "$out/$name.log" >&2; exit 1; }
    rm "$out/$name.log"
}

for f in scenarios/*.toml; do run "$(basename "$f" .toml)" run "$f"; done
run builtin run
for f in scenarios/sweeps/*.toml; do run "sweep_$(basename "$f" .toml)" sweep "$f"; done
if [[ -x $python ]]; then
    mkdir -p "$out/examples"
    "$python" examples/compare_variants.py --fast > "$out/examples/compare_variants.txt"
    "$python" examples/dispersion_classes.py --cases 40 > "$out/examples/dispersion_classes.txt"
else
    echo "note: no $python, the examples are not run" >&2
fi

if [[ $mode == compare ]]; then
    if diff -r "$dir" "$out" > /dev/null; then
        echo "identical: every file of $dir"
    else
        diff -rq "$dir" "$out" || true
        echo "DIFFERENT" >&2
        exit 1
    fi
else
    echo "recorded $(find "$dir" -type f | wc -l) files in $dir"
fi
