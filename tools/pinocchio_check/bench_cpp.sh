#!/usr/bin/env bash
# Builds bench.cpp against the Pinocchio of the pip wheel (`pin`, headers and libraries under
# its cmeel.prefix) and Eigen 3.4 (Debian: libeigen3-dev), exports the bench models with
# bench.py and prints Pinocchio's C++ times per call.
# Usage: tools/pinocchio_check/bench_cpp.sh [NUMBER] [REPEAT]
# PIN_MARCH=x86-64 builds for the baseline instruction set, as rustc builds Exoforge by
# default (SSE2, no AVX/FMA); the default is -march=native (Pinocchio at its best here).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
prefix="$(python3 -c 'import os, pinocchio; p = os.path.dirname(pinocchio.__file__); print(p[: p.index("cmeel.prefix") + len("cmeel.prefix")])')"
eigen="${EIGEN_INCLUDE:-/usr/include/eigen3}"
root="$(cd "$here/../.." && pwd)"
march="${PIN_MARCH:-native}"
build="${CARGO_TARGET_DIR:-$root/target}/pinocchio_bench/$march"
mkdir -p "$build"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
python3 "$here/bench.py" --export-models "$out"
# Rebuilt only when bench.cpp changed (the compile takes minutes).
if [ ! -x "$build/pinocchio_bench" ] || [ "$here/bench.cpp" -nt "$build/pinocchio_bench" ]; then
  # The Boost.MPL limits are those of pinocchio's CMake target (its joint variant has 25
  # types); templates are instantiated here (no PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION), for
  # this CPU.
  g++ -O3 -march="$march" -DNDEBUG -DBENCH_MARCH="\"$march\"" -std=c++17 -DBOOST_MPL_LIMIT_LIST_SIZE=30 \
    -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS \
    -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -I"$prefix/include" -I"$eigen" "$here/bench.cpp" \
    -o "$build/pinocchio_bench" -L"$prefix/lib" -Wl,-rpath,"$prefix/lib" \
    -lpinocchio_default -lboost_serialization -lboost_filesystem
fi
"$build/pinocchio_bench" "$out" "${1:-1000000}" "${2:-7}"
