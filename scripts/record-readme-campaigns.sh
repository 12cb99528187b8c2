#!/usr/bin/env bash
# Records the README's campaigns that are too long for the test command into
# tests/data/readme/ (tests/data/readme/README.md): the 1000-case dispersion, its error
# classes (examples/dispersion_classes.py, in full and on its first 5 cases) and the
# horizon design. About an hour on two cores. Run it from an environment that has the
# Python package (`pip install .`), after any change that moves their figures (the test
# command fails then: tests/python/test_readme_figures.py), then update the README.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p cdock-cli
cdock=target/release/cdock
out=tests/data/readme
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$cdock" sweep scenarios/sweeps/dispersion.toml --out "$work/dispersion"
python examples/dispersion_classes.py > "$work/classes.txt"
python examples/dispersion_classes.py --cases 5 > "$work/classes_5.txt"
"$cdock" design scenarios/sweeps/dispersion.toml --out "$work/design"
# Only once all of them ran: the records are replaced together or not at all.
cp "$work/dispersion/cases.csv" "$out/dispersion_cases.csv"
cp "$work/classes.txt" "$out/dispersion_classes.txt"
cp "$work/classes_5.txt" "$out/dispersion_classes_5.txt"
cp "$work/design/design.json" "$out/design.json"
echo "recorded into $out: now update the README's dispersion section from them"
