#!/usr/bin/env bash
# Regenerates the key reference of docs/scenario.md (between its GENERATED markers) from
# `cdock keys`. The CLI test `docs_scenario_md_matches_the_generated_key_reference`
# fails until this has been run after a change to the scenario keys.
set -euo pipefail
cd "$(dirname "$0")/.."
keys="$(mktemp)"
trap 'rm -f "$keys"' EXIT
cargo run -q -p cdock-cli -- keys > "$keys"
awk -v keys="$keys" '
  /<!-- BEGIN GENERATED: cdock keys -->/ { print; while ((getline line < keys) > 0) print line; skip = 1; next }
  /<!-- END GENERATED: cdock keys -->/ { skip = 0 }
  !skip { print }
' docs/scenario.md > docs/scenario.md.new
mv docs/scenario.md.new docs/scenario.md
echo "docs/scenario.md updated"
