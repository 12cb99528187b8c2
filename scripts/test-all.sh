#!/usr/bin/env bash
# Every test of cdock, from a fresh clone: sets up what it needs, then runs formatting,
# lints, the Rust tests and the bare-metal (no_std) build.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== set-up: rust components and the thumbv7em-none-eabihf target"
rustup component add rustfmt clippy >/dev/null 2>&1 || true
rustup target add thumbv7em-none-eabihf

echo "== cargo fmt --check"
cargo fmt --all --check

echo "== cargo clippy (all targets and features, warnings are errors)"
cargo clippy --workspace --all-targets --all-features -- -D warnings

echo "== no_std build of cdock-core for thumbv7em-none-eabihf"
cargo build -p cdock-core --no-default-features --features libm --target thumbv7em-none-eabihf
cargo build -p cdock-core --no-default-features --features libm,serde --target thumbv7em-none-eabihf
cargo build -p cdock-core --features serde

echo "== cargo test (all features: the clarabel reference allocator too)"
cargo test --workspace --all-features
