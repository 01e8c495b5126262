#!/usr/bin/env bash
# Installs what is missing (scripts/setup.sh), then configures and builds
# rigcook in build/ (Release).
#   RIGCOOK_JOBS        parallel build jobs (default 2)
#   RIGCOOK_CMAKE_ARGS  extra configure arguments, split on spaces,
#                       e.g. "-DRIGCOOK_SANITIZE=address,undefined"
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "${repo_root}"

jobs="${RIGCOOK_JOBS:-2}"
if [[ ! "${jobs}" =~ ^[1-9][0-9]*$ ]]; then
  echo "build: error: RIGCOOK_JOBS must be a positive integer, got '${jobs}'" >&2
  exit 2
fi

bash scripts/setup.sh
read -r -a extra_cmake_args <<<"${RIGCOOK_CMAKE_ARGS:-}"

# Configuring every time is cheap once the cache exists, and it applies any new
# RIGCOOK_CMAKE_ARGS and any CMakeLists.txt change.
echo "build: configuring build/${extra_cmake_args[*]:+ with ${extra_cmake_args[*]}}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${extra_cmake_args[@]}"

echo "build: building with ${jobs} jobs"
cmake --build build -j"${jobs}"
echo "build: done; executables are in build/bin"
