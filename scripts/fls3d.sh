#!/usr/bin/env bash
# One entry point for setting up, building and running fls3d on Debian 12.
#   bash scripts/fls3d.sh demo      install what is missing, build, run the demo
#   bash scripts/fls3d.sh test      install what is missing, build, run all tests
#   bash scripts/fls3d.sh sanitize  ASan + UBSan build (build-asan/), unit tests
#   bash scripts/fls3d.sh format    check clang-format on every C++ file
#   bash scripts/fls3d.sh build     install what is missing and build
#   bash scripts/fls3d.sh torch-test  the optional LibTorch build (build-torch/):
#                                   also installs libtorch-dev, python3-torch
#   bash scripts/fls3d.sh slurm-test  label on a real one-node Slurm cluster
#                                   (as root): also installs slurm-wlm, munge
# Packages are installed with apt-get (as root) only when missing.
set -euo pipefail

cd "$(dirname "$0")/.."
ROOT=$(pwd)
JOBS=$(nproc 2>/dev/null || echo 2)
BUILD=${FLS3D_BUILD_DIR:-$ROOT/build}

PACKAGES=(build-essential cmake pkg-config libceres-dev libeigen3-dev
  libopencv-dev libsuitesparse-dev libgflags-dev libgoogle-glog-dev
  libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev)
# The k-d tree of the evaluation metrics (eval/cloud_metrics.cc).
PACKAGES+=(libnanoflann-dev)
# The test of the README's Python snippet (tests/label_readme_test.cc).
PACKAGES+=(python3-numpy)
# Only for the optional network (distill/, -DFLS3D_WITH_TORCH=ON): LibTorch,
# and PyTorch for the test that loads the exported model in Python.
TORCH_PACKAGES=(libtorch-dev python3-torch)
# Only for the real-Slurm test of `fls3d label` (tests/label_slurm_test.sh);
# scripts/slurm_local.sh also uses ss (iproute2) and pgrep (procps).
SLURM_PACKAGES=(slurm-wlm munge iproute2 procps)

log() { printf '[fls3d] %s\n' "$*" >&2; }

ensure_packages() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
      missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    log "missing Debian packages: ${missing[*]}"
    log "run as root, or: sudo apt-get install ${missing[*]}"
    exit 1
  fi
  log "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

configure_and_build() {  # $1 = build dir, rest = extra cmake args
  local dir=$1
  shift
  cmake -S "$ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON "$@" >/dev/null
  cmake --build "$dir" -j"$JOBS"
}

demo() {
  local out=$ROOT/out/demo
  local fls3d=$BUILD/apps/fls3d
  rm -rf "$out"
  mkdir -p "$out"
  log "1/4 simulate: the built-in sample recipe (one w_x and one t_x triplet, 128 x 32)"
  "$fls3d" simulate --recipe "$ROOT/datasets/recipes/sample.json" --split test \
    --output "$out/sequence"
  log "2/4 solve: every triplet (elevation .npy, report .json, .ply, picture .png)"
  "$fls3d" solve --dataset "$out/sequence" --output "$out/solve"
  log "3/4 diagnose: is elevation observable? (verdict .json, sigma .npy, heat maps .png)"
  "$fls3d" diagnose --dataset "$out/sequence" --solution "$out/solve" \
    --output "$out/diagnose"
  log "4/4 motion field of the paper's Fig. 4 (w_x = 10 deg, t_z = 0.1745 m, w_y = 10 deg)"
  "$fls3d" motion-field --range_m 3.5 --elevation_deg 3.5 --wx 10 \
    --output "$out/motion_field_wx" >/dev/null
  "$fls3d" motion-field --range_m 3.5 --elevation_deg 3.5 --tz 0.1745 \
    --output "$out/motion_field_tz" >/dev/null
  "$fls3d" motion-field --range_m 3.5 --elevation_deg 3.5 --wy 10 \
    --output "$out/motion_field_wy" >/dev/null
  log "demo outputs in $out: pictures are $out/solve/*.solve.png, " \
    "$out/diagnose/*.diagnosis.png, $out/sequence/preview/*.png and " \
    "$out/motion_field_*/motion_field.png"
}

case "${1:-}" in
  build)
    ensure_packages "${PACKAGES[@]}"
    configure_and_build "$BUILD"
    ;;
  demo)
    ensure_packages "${PACKAGES[@]}"
    configure_and_build "$BUILD"
    demo
    ;;
  test)
    ensure_packages "${PACKAGES[@]}"
    configure_and_build "$BUILD"
    ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" -LE slurm
    ;;
  slurm-test)
    ensure_packages "${PACKAGES[@]}" "${SLURM_PACKAGES[@]}"
    configure_and_build "$BUILD"
    ctest --test-dir "$BUILD" --output-on-failure -L slurm
    ;;
  torch-test)
    ensure_packages "${PACKAGES[@]}" "${TORCH_PACKAGES[@]}"
    configure_and_build "$ROOT/build-torch" -DFLS3D_WITH_TORCH=ON
    FLS3D_REQUIRE_PYTHON_TORCH=1 \
      ctest --test-dir "$ROOT/build-torch" --output-on-failure -j"$JOBS"
    ;;
  sanitize)
    ensure_packages "${PACKAGES[@]}"
    configure_and_build "$ROOT/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DFLS3D_SANITIZE=ON
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
      UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --test-dir "$ROOT/build-asan" --output-on-failure -j"$JOBS" -L unit
    ;;
  format)
    ensure_packages clang-format
    bad=$(git ls-files '*.cc' '*.h' | xargs clang-format --dry-run -Werror 2>&1 | grep -c warning || true)
    if [ "$bad" != "0" ]; then
      git ls-files '*.cc' '*.h' | xargs clang-format --dry-run -Werror
      exit 1
    fi
    log "clang-format: clean"
    ;;
  *)
    sed -n '2,12p' "$0"
    exit 2
    ;;
esac
