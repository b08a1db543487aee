#!/usr/bin/env bash
# One entry point for setting up, building and running fls3d on Debian 12.
#   bash scripts/fls3d.sh demo      install what is missing, build, run the demo
#   bash scripts/fls3d.sh test      install what is missing, build, run all tests
#   bash scripts/fls3d.sh sanitize  ASan + UBSan build (build-asan/), unit tests
#   bash scripts/fls3d.sh format    check clang-format on every C++ file
#   bash scripts/fls3d.sh fuzz      libFuzzer on every parser (build-fuzz/),
#                                   FLS3D_FUZZ_SECONDS (20) each; fails on a find
#   bash scripts/fls3d.sh build     install what is missing and build
#   bash scripts/fls3d.sh torch-test  the optional LibTorch network in build/:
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
# PNG decoding and encoding with our own error handlers (io/png_image.cc).
PACKAGES+=(libpng-dev)
# The program's allocator: freed buffers kept for reuse instead of faulted
# in again at every level and frame (apps/jemalloc_config.cc).
PACKAGES+=(libjemalloc-dev)
# The test of the README's Python snippet (tests/label_readme_test.cc).
PACKAGES+=(python3-numpy)
# The Python module `fls3d` (python/) and its pytest tests.
PACKAGES+=(pybind11-dev python3-dev python3-pytest)
# Only for the optional network (distill/, -DFLS3D_WITH_TORCH=ON): LibTorch,
# and PyTorch for the test that loads the exported model in Python.
TORCH_PACKAGES=(libtorch-dev python3-torch)
# Only for the real-Slurm test of `fls3d label` (tests/label_slurm_test.sh);
# scripts/slurm_local.sh also uses ss (iproute2) and pgrep (procps).
SLURM_PACKAGES=(slurm-wlm munge iproute2 procps)
# Only for the fuzzers (fuzz/, `fls3d.sh fuzz`): clang and its libFuzzer.
FUZZ_PACKAGES=(clang libfuzzer-14-dev libclang-rt-14-dev)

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

# Each harness of fuzz/ for FLS3D_FUZZ_SECONDS under ASan + UBSan: first the
# kept regressions, then from the seeds (fuzz/corpus/NAME and the
# repository's own files). A crash, leak or UB report fails the step and
# leaves the input in build-fuzz/findings/NAME/ (keep it in
# fuzz/regressions/NAME/ with the fix).
fuzz() {
  local dir=$ROOT/build-fuzz seconds=${FLS3D_FUZZ_SECONDS:-20}
  cmake -S "$ROOT/fuzz" -B "$dir" -DCMAKE_CXX_COMPILER=clang++ >/dev/null
  cmake --build "$dir" -j"$JOBS"
  declare -A seeds=(
    [sonar_json]="datasets/sample/sonar.json"
    [frames_csv]="datasets/sample/frames.csv"
    [triplets_csv]="datasets/sample/triplets.csv"
    [recipe]="datasets/recipes/sample.json datasets/recipes/wx.json"
    [npy]="datasets/sample/elevation/000000.npy"
    [png]="datasets/sample/masks/000000.png datasets/sample/images/000000.png"
    [aris]="" [tum_poses]="" [label_record]="")
  local failed=0
  for name in aris frames_csv label_record npy png recipe sonar_json \
    triplets_csv tum_poses; do
    local corpus=$dir/corpus/$name findings=$dir/findings/$name
    mkdir -p "$corpus" "$findings"
    for f in ${seeds[$name]}; do cp "$ROOT/$f" "$corpus/"; done
    [ -d "$ROOT/fuzz/corpus/$name" ] && cp "$ROOT/fuzz/corpus/$name/"* "$corpus/"
    local regressions=()
    [ -d "$ROOT/fuzz/regressions/$name" ] &&
      regressions=("$ROOT/fuzz/regressions/$name"/*)
    log "fuzz $name: ${seconds} s"
    if [ ${#regressions[@]} -gt 0 ] &&
      ! "$dir/${name}_fuzzer" "${regressions[@]}" >"$findings/log" 2>&1; then
      log "fuzz $name: a kept regression fails again (see $findings/log)"
      failed=1
      continue
    fi
    if ! "$dir/${name}_fuzzer" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="$findings/" \
      -print_final_stats=1 "$corpus" >"$findings/log" 2>&1; then
      log "fuzz $name: FOUND a problem, input in $findings/ (log: $findings/log)"
      tail -n 30 "$findings/log" >&2
      failed=1
    else
      grep -h "stat::number_of_executed_units" "$findings/log" >&2 || true
    fi
  done
  return $failed
}

case "${1:-}" in
  fuzz)
    ensure_packages "${PACKAGES[@]}" "${FUZZ_PACKAGES[@]}"
    fuzz
    ;;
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
    # The default build directory with the network switched on: only
    # distill/, the fls3d binary and their tests are compiled again (a
    # build directory of its own compiled everything a second time, about
    # a quarter of CI). It runs the tests labelled torch; the rest ran in
    # `test`. The switch stays on in build/ (later `test` runs include the
    # torch tests; -DFLS3D_WITH_TORCH=OFF turns it off).
    configure_and_build "$BUILD" -DFLS3D_WITH_TORCH=ON
    FLS3D_REQUIRE_PYTHON_TORCH=1 \
      ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" -L torch
    ;;
  sanitize)
    ensure_packages "${PACKAGES[@]}"
    # -O1 -g1 (line tables, enough for ASan's reports) instead of
    # RelWithDebInfo's -O2 -g: the Ceres cost files compile in half the CPU
    # time (elevation_objective.cc 39 s against 81 s under ASan), and the
    # sanitizer build is the longest step of CI.
    configure_and_build "$ROOT/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
      -DFLS3D_SANITIZE=ON -DFLS3D_WITH_PYTHON=OFF
    # Every unit test but the two label soaks: they check that 20 SIGKILLs
    # leave byte-identical labels (crash consistency, which `test` covers;
    # the resume path stays here in LabelCliTest.KilledPartWayAndResumed...),
    # and under ASan they took 478 s and 501 s of the step's 709 s.
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
      UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --test-dir "$ROOT/build-asan" --output-on-failure -j"$JOBS" -L unit \
      -E '^LabelSoakTest\.'
    ;;
  format)
    ensure_packages clang-format
    bad=$(git ls-files '*.cc' '*.h' | xargs clang-format --dry-run -Werror 2>&1 | grep -c 'clang-format-violations' || true)
    if [ "$bad" != "0" ]; then
      git ls-files '*.cc' '*.h' | xargs clang-format --dry-run -Werror
      exit 1
    fi
    log "clang-format: clean"
    ;;
  *)
    sed -n '2,14p' "$0"
    exit 2
    ;;
esac
