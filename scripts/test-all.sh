#!/usr/bin/env bash
# Every test of cdock, from a fresh clone: sets up what it needs, then runs formatting,
# lints, the Rust tests and the bare-metal (no_std) build, the firmware in QEMU on two
# emulated Cortex-M boards (installing qemu-system-arm if it is missing), then the Python
# package: a virtual environment in .venv, an editable (maturin, release-profile) install, ruff,
# mypy (the package, tests and examples, strict), mypy.stubtest on the hand-written
# stubs, and pytest (which compares Python's runs with the release `cdock` binary's).
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== set-up: rust components and the thumbv7em-none-eabihf target"
rustup component add rustfmt clippy >/dev/null 2>&1 || true
rustup target add thumbv7em-none-eabihf

echo "== cargo fmt --check"
cargo fmt --all --check

echo "== cargo clippy (all targets and features, warnings are errors)"
cargo clippy --workspace --all-targets --all-features -- -D warnings

echo "== no_std build of cdock-core and cdock-onboard for thumbv7em-none-eabihf"
cargo build -p cdock-core --no-default-features --features libm --target thumbv7em-none-eabihf
cargo build -p cdock-core --no-default-features --features libm,serde --target thumbv7em-none-eabihf
cargo build -p cdock-core --no-default-features --features libm,alloc --target thumbv7em-none-eabihf
cargo build -p cdock-core --features serde
# The onboard C library's static library for the boards (libcdock_onboard.a).
cargo build -p cdock-onboard --no-default-features --features libm --target thumbv7em-none-eabihf

echo "== cargo test"
cargo test --workspace --all-features

echo "== firmware: the PTSMC step and the allocator on emulated Cortex-M4F and Cortex-M7 (QEMU)"
# crates/cdock-firmware (bare metal) and crates/cdock-firmware-reference (its host twin
# with libm) are their own workspaces: formatted and linted here, built and run by the
# runner, which fails on any panic, hard fault, stack overflow, timeout or difference.
firmware_start=$SECONDS
if ! command -v qemu-system-arm >/dev/null 2>&1; then
    echo "qemu-system-arm is missing: installing the Debian package qemu-system-arm"
    sudo_cmd=""
    if [ "$(id -u)" -ne 0 ] && command -v sudo >/dev/null 2>&1; then sudo_cmd="sudo"; fi
    if ! { $sudo_cmd apt-get update && DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y qemu-system-arm; }; then
        echo "ERROR: the firmware test needs qemu-system-arm and it could not be installed;" >&2
        echo "       install the Debian package qemu-system-arm (apt-get install -y qemu-system-arm)" >&2
        exit 1
    fi
fi
qemu-system-arm --version | head -n 1
for crate in cdock-firmware cdock-firmware-reference; do
    (cd "crates/$crate" && cargo fmt --check)
done
(cd crates/cdock-firmware && cargo clippy --locked --release --target thumbv7em-none-eabihf \
    --target-dir ../../target/firmware/clippy -- -D warnings)
(cd crates/cdock-firmware-reference && cargo clippy --locked --release \
    --target-dir ../../target/firmware/reference -- -D warnings)
cargo run --release -p cdock-firmware-host
echo "== firmware part took $((SECONDS - firmware_start)) s"

echo "== python: virtual environment .venv and its tools (tests/python/requirements.txt)"
python_start=$SECONDS
if ! .venv/bin/python -c "import sys" >/dev/null 2>&1; then
    rm -rf .venv
    python3 -m venv .venv
fi
export VIRTUAL_ENV="$PWD/.venv"
export PATH="$VIRTUAL_ENV/bin:$PATH"
python -m pip install --quiet -r tests/python/requirements.txt

echo "== python: pip install -e . (maturin, release profile, target/release)"
# --no-build-isolation: build with the maturin just installed instead of fetching one
# into a throw-away environment on every run. Cargo rebuilds only what changed.
python -m pip install --quiet --no-build-isolation --editable .

echo "== python: ruff (lint and format)"
ruff check python tests/python examples
ruff format --check python tests/python examples

echo "== python: mypy (strict) and stubtest of the hand-written stubs"
mypy python/cdock tests/python examples
python -m mypy.stubtest cdock._cdock

echo "== python: cargo build --release -p cdock-cli (the binary the parity tests run)"
cargo build --release -p cdock-cli
export CDOCK_BIN="$PWD/target/release/cdock"

echo "== python: pytest"
# A run that collects no test exits 5 and fails this script like any other failure.
python -m pytest tests/python
echo "== python part took $((SECONDS - python_start)) s"
