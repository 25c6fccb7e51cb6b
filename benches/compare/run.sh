#!/usr/bin/env bash
# Peer comparison, one command: bash benches/compare/run.sh
#
# Builds the planar 6-DOF iCub from our parameter file in Pinocchio (C++,
# header-only against the headers of the `pin` wheel) and MuJoCo (C API of
# the `mujoco` wheel), checks both agree with our M(q) and forward dynamics,
# times them, times SciPy / python-control (and Drake, if DRAKE_PYTHON points
# at a python with pydrake) on our 18-state DARE, runs our criterion benches
# in the same run, and prints the ratio table.
#
#   PARAMS=path/to/params.{json,toml}   parameter file (default: the embedded iCub 2.5)
#   VENV=.venv                          python environment with pin (made by scripts/test.sh)
#   DRAKE=1                             also time Drake: installs drake==1.51.1 into
#                                       build/drake-venv once (about 250 MB); reused after
#   DRAKE_PYTHON=/path/to/python        or use a python that has pydrake
#   CXXFLAGS="-O3 -DNDEBUG"             compiler flags of the peers (default: baseline
#                                       x86-64, as our Rust build; try -march=native)
#   QUICK=1                             shorter criterion runs
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$ROOT"
HERE=benches/compare
BUILD=$HERE/build
VENV=${VENV:-$ROOT/.venv}
PY=$VENV/bin/python
CXXFLAGS=${CXXFLAGS:-"-O3 -DNDEBUG"}
mkdir -p "$BUILD"

if [ ! -x "$PY" ]; then
  echo "no python environment at $VENV: run ./scripts/test.sh first (it makes .venv with pin)" >&2
  exit 1
fi
SITE=$("$PY" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
"$PY" -c 'import pinocchio' 2>/dev/null || "$PY" -m pip install -q pin==4.1.0
"$PY" -c 'import mujoco' 2>/dev/null || "$PY" -m pip install -q mujoco==4.0.1
"$PY" -c 'import scipy, control, slycot' 2>/dev/null || "$PY" -m pip install -q scipy control slycot
CMEEL=$SITE/cmeel.prefix
MJ=$SITE/mujoco
# Eigen headers (the pin wheel links them in but does not ship them).
if [ ! -d "$BUILD/eigen/cmeel.prefix/include/eigen3" ]; then
  "$PY" -m pip download -q --no-deps -d "$BUILD/wheels" cmeel-eigen==3.4.1
  "$PY" -c "import zipfile,glob; zipfile.ZipFile(glob.glob('$BUILD/wheels/cmeel_eigen-*.whl')[0]).extractall('$BUILD/eigen')"
fi

echo "== machine"
lscpu | grep -E 'Model name|^CPU\(s\)|L2 cache' | sed 's/  */ /g'
rustc --version
g++ --version | head -1
echo "peers built with: $CXXFLAGS; our Rust: release/bench profile, baseline x86-64"

echo "== export the model (compare-export)"
cargo build -q --release -p icub-benches --bin compare-export
target/release/compare-export "$BUILD" ${PARAMS:-}

echo "== build the peers"
FLAGS_STAMP="$BUILD/flags.txt"
if [ ! -x "$BUILD/pinocchio_bench" ] || [ "$HERE/pinocchio_bench.cpp" -nt "$BUILD/pinocchio_bench" ] \
  || [ "$(cat "$FLAGS_STAMP" 2>/dev/null)" != "$CXXFLAGS" ]; then
  echo "compiling pinocchio_bench (header-only Pinocchio, about 3 minutes on 2 cores)"
  # shellcheck disable=SC2086
  g++ -std=c++17 $CXXFLAGS -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
    -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 \
    -I "$BUILD/eigen/cmeel.prefix/include/eigen3" -I "$CMEEL/include" \
    "$HERE/pinocchio_bench.cpp" -o "$BUILD/pinocchio_bench"
fi
# shellcheck disable=SC2086
gcc $CXXFLAGS -I "$MJ/include" "$HERE/mujoco_bench.c" -o "$BUILD/mujoco_bench" \
  "$(ls "$MJ"/libmujoco.so.* | head -1)" -Wl,-rpath,"$MJ" -lm
echo "$CXXFLAGS" > "$FLAGS_STAMP"

echo "== Pinocchio $("$PY" -c 'import pinocchio; print(pinocchio.__version__)') (C++)"
"$BUILD/pinocchio_bench" "$BUILD" | tee "$BUILD/pinocchio.out"
echo "== MuJoCo (C)"
"$BUILD/mujoco_bench" "$BUILD" | tee "$BUILD/mujoco.out"
echo "== DARE in Python (OPENBLAS_NUM_THREADS=1; OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE unset: they slow current numpy here)"
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OPENBLAS_NUM_THREADS=1 "$PY" "$HERE/dare_bench.py" "$BUILD" | tee "$BUILD/dare.out"
rm -f "$BUILD/drake.out"
if [ -z "${DRAKE_PYTHON:-}" ] && [ -n "${DRAKE:-}" ] && [ ! -x "$BUILD/drake-venv/bin/python" ]; then
  python3 -m venv "$BUILD/drake-venv" && "$BUILD/drake-venv/bin/pip" install -q drake==1.51.1
fi
if [ -z "${DRAKE_PYTHON:-}" ] && [ -x "$BUILD/drake-venv/bin/python" ]; then DRAKE_PYTHON=$BUILD/drake-venv/bin/python; fi
if [ -n "${DRAKE_PYTHON:-}" ]; then
  echo "== Drake ($DRAKE_PYTHON)"
  env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OPENBLAS_NUM_THREADS=1 "$DRAKE_PYTHON" "$HERE/drake_bench.py" "$BUILD" | tee "$BUILD/drake.out"
fi

echo "== ours (criterion)"
if [ -n "${QUICK:-}" ]; then CRIT=(--warm-up-time 1 --measurement-time 2); else CRIT=(--warm-up-time 2 --measurement-time 4); fi
cargo bench -q -p icub-benches --bench dynamics -- "${CRIT[@]}" \
  'sagittal_6dof/(mass_matrix|bias_forces|forward_dynamics|inverse_dynamics|linearize|step_rk4_1ms|step_euler_1ms)$' 2>&1 \
  | grep -E '^sagittal|time:' || true
cargo bench -q -p icub-benches --bench control -- "${CRIT[@]}" 'control/' 2>&1 | grep -E '^control|time:' || true
cargo bench -q -p icub-benches --bench sim -- "${CRIT[@]}" 'hybrid_walk_10s/' 2>&1 | grep -E '^hybrid|time:' || true

echo "== ratios (one run)"
"$PY" "$HERE/table.py" "$BUILD" target/criterion | tee "$BUILD/table.md"
