#!/usr/bin/env bash
# fls3d as a subproject: configures tests/subproject (add_subdirectory of
# this source tree, linking fls3d::io and fls3d::solver), which fails when a
# target or an ALIAS is missing, and checks that no CMake file of fls3d
# resolves paths from CMAKE_SOURCE_DIR / CMAKE_BINARY_DIR (the parent's
# folders when fls3d is a subproject; PROJECT_SOURCE_DIR is fls3d's own).
# Configure only: building fls3d a second time would cost minutes of CI.
#   subproject_test.sh <fls3d source dir> [launcher]
set -euo pipefail
source=$1
launcher=${2:-}
dir=$(mktemp -d "${TMPDIR:-/tmp}/fls3d_subproject_XXXXXX")
trap 'rm -rf "$dir"' EXIT

cmake_files() {  # fls3d's own CMake files, not a build tree's
  if git -C "$source" rev-parse --git-dir >/dev/null 2>&1; then
    git -C "$source" ls-files 'CMakeLists.txt' '*/CMakeLists.txt' '*.cmake'
  else
    (cd "$source" && find . -maxdepth 2 \( -name CMakeLists.txt -o -name '*.cmake' \) \
      -not -path './build*' -not -path './out*')
  fi
}
bad=$(cd "$source" && cmake_files | grep -v 'tests/subproject/' |
  xargs grep -n 'CMAKE_SOURCE_DIR\|CMAKE_BINARY_DIR' || true)
if [ -n "$bad" ]; then
  echo "FAIL: use PROJECT_SOURCE_DIR / PROJECT_BINARY_DIR instead of:"
  echo "$bad"
  exit 1
fi

cmake -S "$source/tests/subproject" -B "$dir" -DFLS3D_SOURCE="$source" \
  -DCMAKE_BUILD_TYPE=Release \
  ${launcher:+-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher"} >"$dir/configure.log" 2>&1 ||
  { cat "$dir/configure.log"; echo "FAIL: configure"; exit 1; }
echo "PASS"
