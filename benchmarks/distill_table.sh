#!/usr/bin/env bash
# Issue 9's accuracy and speed goals in one run: the distilled network
# against the solver on simulated w_x data.
#
#   bash benchmarks/distill_table.sh [WORK_DIR] [TRAIN_TRIPLETS] [TEST_TRIPLETS]
#
# Simulates the w_x recipe's train split (120 triplets by default) and test
# split (10), labels the train split with the solver (fls3d label), distills
# the network (fls3d distill, defaults), solves the test split (fls3d solve)
# and runs the network on it (fls3d infer), evaluates both against the
# ground truth (fls3d eval) and prints the medians and the ratios: test MAE
# network / solver (goal <= 1.5) and per-frame time solver / network (goal
# >= 50; the solver's wall_time_s against the network's forward pass, both
# from the reports of this run). Needs the torch build (scripts/fls3d.sh
# torch-test builds build-torch/). Extra flags for fls3d distill may be given
# in DISTILL_FLAGS.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
FLS3D=${FLS3D:-$ROOT/build-torch/apps/fls3d}
WORK=${1:-$ROOT/out/distill_table}
TRAIN=${2:-120}
TEST=${3:-10}
RECIPE=$ROOT/datasets/recipes/wx.json
[ -x "$FLS3D" ] || { echo "build the torch build first: bash scripts/fls3d.sh torch-test" >&2; exit 1; }

start=$(date +%s)
mkdir -p "$WORK"
[ -f "$WORK/train/triplets.csv" ] ||
  "$FLS3D" simulate --recipe "$RECIPE" --split train --triplets "$TRAIN" --output "$WORK/train"
[ -f "$WORK/test/triplets.csv" ] ||
  "$FLS3D" simulate --recipe "$RECIPE" --split test --triplets "$TEST" --output "$WORK/test"
"$FLS3D" label --dataset "$WORK/train" --output "$WORK/labels"
# shellcheck disable=SC2086
"$FLS3D" distill --labels "$WORK/labels" --output "$WORK/model.pt" ${DISTILL_FLAGS:-}
"$FLS3D" solve --dataset "$WORK/test" --output "$WORK/solve" >/dev/null
"$FLS3D" infer --model "$WORK/model.pt" --dataset "$WORK/test" --output "$WORK/infer" >/dev/null
"$FLS3D" eval --dataset "$WORK/test" --predictions "$WORK/solve" --output "$WORK/eval_solve" >/dev/null
"$FLS3D" eval --dataset "$WORK/test" --predictions "$WORK/infer" --output "$WORK/eval_infer" >/dev/null

python3 - "$WORK" "$(($(date +%s) - start))" <<'PY'
import csv, glob, json, statistics, sys
work, seconds = sys.argv[1], int(sys.argv[2])
def median_mae(folder):
    with open(f"{work}/{folder}/eval_frames.csv") as f:
        return statistics.median(float(r["mae_rad"]) for r in csv.DictReader(f))
def median_report(folder, key):
    return statistics.median(json.load(open(p))[key]
                             for p in glob.glob(f"{work}/{folder}/*.report.json"))
solver, network = median_mae("eval_solve"), median_mae("eval_infer")
t_solve = median_report("solve", "wall_time_s")
t_net = median_report("infer", "inference_seconds")
t_net_frame = median_report("infer", "wall_time_s")
print("| per test frame (median) | solver | network | ratio | goal |")
print("|---|---|---|---|---|")
print(f"| MAE vs ground truth [rad] | {solver:.4f} | {network:.4f} | {network / solver:.2f} | <= 1.5 |")
print(f"| time [s] (solver wall / network forward) | {t_solve:.3f} | {t_net:.4f} | {t_solve / t_net:.0f}x | >= 50x |")
print(f"| time [s] (network with scoring and writes) | | {t_net_frame:.4f} | {t_solve / t_net_frame:.0f}x | |")
print(f"\nwhole run (simulate, label, distill, solve, infer, eval): {seconds} s")
PY
