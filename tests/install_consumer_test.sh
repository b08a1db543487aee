#!/usr/bin/env bash
# The library as a user gets it: `cmake --install` into a fresh prefix, then
# examples/consumer built against it with find_package(fls3d) and run on
# the sample sequence (it prints the MAE), the installed command and the
# installed Python package. Also checks that every installed header's
# includes are installed (the public API may not lean on internal headers).
#   install_consumer_test.sh <fls3d build dir> <fls3d source dir> [launcher]
set -euo pipefail
build=$1
source=$2
launcher=${3:-}
prefix=$(mktemp -d "${TMPDIR:-/tmp}/fls3d_install_XXXXXX")
trap 'rm -rf "$prefix"' EXIT

cmake --install "$build" --prefix "$prefix" >/dev/null

include=$prefix/include/fls3d
missing=0
while IFS= read -r header; do
  for inc in $(sed -n 's/^#include "\([^"]*\)".*/\1/p' "$header"); do
    if [ ! -f "$include/$inc" ]; then
      echo "FAIL: installed ${header#"$include"/} includes $inc, which is not installed"
      missing=1
    fi
  done
done < <(find "$include" -name '*.h')
[ "$missing" = 0 ]

cmake -S "$source/examples/consumer" -B "$prefix/consumer" \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  ${launcher:+-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher"} >/dev/null
cmake --build "$prefix/consumer" >/dev/null
output=$("$prefix/consumer/solve_sample" "$source/datasets/sample")
echo "$output"
# The README's example measured 0.018 rad on this triplet; a constant guess
# is about 0.06.
mae=$(echo "$output" | sed -n 's/.*: MAE \([0-9.e+-]*\) rad.*/\1/p')
awk -v m="$mae" 'BEGIN { exit !(m != "" && m < 0.03) }' ||
  { echo "FAIL: MAE '$mae' is not below 0.03 rad"; exit 1; }

"$prefix/bin/fls3d" help >/dev/null ||
  { echo "FAIL: the installed fls3d command does not run"; exit 1; }

package=$(find "$prefix" -path '*-packages/fls3d/__init__.py' | head -1)
if [ -n "$package" ]; then
  PYTHONPATH=$(dirname "$(dirname "$package")") /usr/bin/python3 -c "
import fls3d, sys
assert fls3d.__file__.startswith('$prefix'), fls3d.__file__
print('python:', fls3d.__file__[len('$prefix') + 1:])"
fi
echo "PASS"
