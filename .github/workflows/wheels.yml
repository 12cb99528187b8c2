# Build the two wheels on every platform and publish them to PyPI on a version tag:
# `cdock` (the package; its extension built once per platform for the stable ABI, abi3,
# Python 3.10 and later) and `cdock-cli` (the `cdock` command, maturin's bin bindings).
# Checked by actionlint in scripts/test-all.sh; the same wheels are built and tested on
# Linux by that script.
name: wheels

on:
  push:
    tags: ["v*"]
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

jobs:
  wheels:
    name: ${{ matrix.package }} on ${{ matrix.os }} ${{ matrix.target }}
    runs-on: ${{ matrix.os }}
    strategy:
      fail-fast: false
      matrix:
        os: [ubuntu-latest, macos-latest, windows-latest]
        package: [".", "crates/cdock-cli"]
        include:
          - os: ubuntu-latest
            target: x86_64
          - os: macos-latest
            target: universal2-apple-darwin
          - os: windows-latest
            target: x64
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.12"
      - name: Build the wheel
        uses: PyO3/maturin-action@v1
        with:
          working-directory: ${{ matrix.package }}
          target: ${{ matrix.target }}
          args: --release --out ${{ github.workspace }}/dist
          manylinux: auto
      - name: Install the wheels and run the command
        if: matrix.package == 'crates/cdock-cli'
        shell: bash
        run: |
          python -m pip install --find-links dist cdock-cli
          cdock --version
          cdock check scenarios/hybrid.toml
      - uses: actions/upload-artifact@v4
        with:
          name: wheels-${{ matrix.os }}-${{ strategy.job-index }}
          path: dist

  sdist:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: PyO3/maturin-action@v1
        with:
          command: sdist
          args: --out dist
      - uses: actions/upload-artifact@v4
        with:
          name: sdist
          path: dist

  publish:
    if: startsWith(github.ref, 'refs/tags/v')
    needs: [wheels, sdist]
    runs-on: ubuntu-latest
    environment: pypi
    permissions:
      id-token: write
    steps:
      - uses: actions/download-artifact@v4
        with:
          path: dist
          merge-multiple: true
      - uses: pypa/gh-action-pypi-publish@release/v1
        with:
          packages-dir: dist
