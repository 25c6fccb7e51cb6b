#!/usr/bin/env bash
# Everything CI runs, from a fresh machine with only the Rust toolchain and python3:
# formatting, every Rust test, the benchmarks' build, then the Python package
# built into .venv and its pytest suite (with the Pinocchio cross-check).
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo fmt --check"
cargo fmt --all -- --check

echo "== Rust tests (release: shares the optimised dependency builds with maturin)"
cargo test --release --workspace --exclude icub-walk-py

echo "== benches build"
cargo bench --workspace --exclude icub-walk-py --no-run

echo "== Python package and tests"
bash scripts/py-test.sh
