#!/usr/bin/env bash
# Builds the icub_walk Python module into ./.venv and runs its tests.
#
#   ./scripts/py-test.sh            # from anywhere; works on a fresh machine
#   ./scripts/py-test.sh -k pinocchio   # extra arguments go to pytest
#
# Needs only python3 (>= 3.9, with venv) and the Rust toolchain. Idempotent:
# reuses .venv, and pip skips packages already at the pinned versions.
# PYTHON=python3.X picks the interpreter that creates the venv.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

# Versions that work together here (shared/TOOLCHAIN.md): maturin 1.16 builds
# the abi3 wheel; pin is Pinocchio, used only by py/tests/test_pinocchio.py;
# mypy provides stubtest, which checks _native.pyi against the built module; mcap (the
# official reader) and jsonschema check the simulator's MCAP logs (test_mcap_logs.py);
# scipy and control (python-control, with slycot's SLICOT wrappers from a wheel) are the
# references of iw.c2d and iw.dlqr (test_control.py); matplotlib and pillow draw the
# figures and the walk GIF of `python -m icub_walk.figures` (test_figures.py); dask and
# distributed run sweeps on a LocalCluster and pandas gives their results as a DataFrame
# (test_sweep.py; without pandas iw.sweep returns a dict of numpy arrays, also tested);
# gymnasium runs icub_walk.envs, the Gymnasium environments (test_envs.py, check_env).
PY_DEPS=(
    "maturin==1.16.0"
    "numpy==2.4.6"
    "pytest==9.2.0"
    "pin==4.1.0"
    "mypy==2.4.1"
    "mcap==1.6.0"
    "jsonschema==4.26.0"
    "scipy==1.17.1"
    "control==0.10.2"
    "slycot==0.7.1"
    "matplotlib==3.11.2"
    "pillow==13.0.0"
    "dask==2026.11.0"
    "distributed==2026.11.0"
    "pandas==3.1.2"
    "gymnasium==1.4.0"
)

if [ ! -x .venv/bin/python ]; then
    echo "py-test: creating .venv with ${PYTHON:-python3}"
    "${PYTHON:-python3}" -m venv .venv
fi
# shellcheck disable=SC1091
source .venv/bin/activate

echo "py-test: installing ${PY_DEPS[*]}"
python -m pip install --quiet --disable-pip-version-check "${PY_DEPS[@]}"

# maturin 1.16 wants the Cargo.toml here (`-m py/pyproject.toml` is rejected); it reads
# py/pyproject.toml beside it.
echo "py-test: maturin develop --release"
maturin develop --release -m py/Cargo.toml

echo "py-test: stubtest icub_walk._native"
python -m mypy.stubtest icub_walk._native

echo "py-test: mypy py/python/icub_walk (the Python layer against the stubs)"
python -m mypy py/python/icub_walk --ignore-missing-imports

echo "py-test: pytest py/tests"
pytest py/tests -q "$@"

# Packaging: the wheel that `pip install ./py` builds, installed into a fresh throwaway
# venv (only numpy beside it) and used once. Reuses the cargo build of `maturin develop`.
echo "py-test: wheel into a fresh venv"
wheel_tmp="$(mktemp -d)"
trap 'rm -rf "$wheel_tmp"' EXIT
maturin build --release -m py/Cargo.toml --out "$wheel_tmp/dist"
"${PYTHON:-python3}" -m venv "$wheel_tmp/venv"
"$wheel_tmp/venv/bin/python" -m pip install --quiet --disable-pip-version-check "numpy==2.4.6" "$wheel_tmp"/dist/icub_walk-*.whl
(cd "$wheel_tmp" && "$wheel_tmp/venv/bin/python" -c '
import numpy as np, icub_walk as iw
m = iw.Model()
q = np.array([0.05, -0.2, 0.15, 0.0, 0.1, -0.3])
assert np.allclose(m.forward_dynamics(q, np.zeros(6), m.gravity(q)), 0.0, atol=1e-9)
r = iw.simulate("fast_static_pd")
assert r.summary["completed"] and r.q.shape == (1500, 6)
print("py-test: fresh-venv wheel OK:", iw.__file__)
')
