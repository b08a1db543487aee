// The command table of `fls3d`. Add a command: write `<name>_command.cc`
// with a `Run<Name>(int, char**)` function, declare it here, and add a
// function returning its row to AllCommands(); its flags go into flags.cc
// and, by name, into the row's list (apps/command_test.cc checks that every
// flag is taken by a command and that every listed flag exists).
#include "apps/command.h"

namespace fls3d {

int RunMotionField(int argc, char** argv);
int RunImportAris(int argc, char** argv);
int RunSimulate(int argc, char** argv);
int RunSolve(int argc, char** argv);
int RunDiagnose(int argc, char** argv);
int RunFilter(int argc, char** argv);
int RunEval(int argc, char** argv);
int RunLabel(int argc, char** argv);
#ifdef FLS3D_WITH_TORCH
int RunDistill(int argc, char** argv);
int RunInfer(int argc, char** argv);
#endif

namespace {

using Flags = std::vector<std::string>;

// The lists joined, in order.
Flags Join(std::initializer_list<Flags> lists) {
  Flags all;
  for (const Flags& list : lists)
    all.insert(all.end(), list.begin(), list.end());
  return all;
}

// Flag groups that several commands take.
const Flags kSequenceFlags = {"dataset", "frame", "output", "threads"};
const Flags kSolverFlags = {"beta",
                            "lambda_r",
                            "lambda_s",
                            "ssim",
                            "ssim_constant_window",
                            "pyramid_levels",
                            "sweep",
                            "refine",
                            "sweep_hypotheses",
                            "sweep_cost",
                            "compensation",
                            "photometric_model",
                            "speckle_smoothing_px",
                            "speckle_min_relative_noise",
                            "finer_level_rounds",
                            "max_iterations",
                            "reweighted_steps",
                            "linear_solver"};
const Flags kMotionFlags = {"refine_motion", "motion_prior_rot_deg",
                            "motion_prior_trans_m"};
// --solution and --posterior: label takes them only to refuse them.
const Flags kDiagnosisFlags = {"solution",
                               "observable_sigma_fraction",
                               "degenerate_below",
                               "effective_from",
                               "posterior",
                               "scale_discrepancy",
                               "scale_discrepancy_iterations"};

Command MotionFieldCommand() {
  return {"motion-field",
          "the motion field of Eq. 9/10 for a motion (CSV + Fig. 4-style plot)",
          "fls3d motion-field [--sonar sonar.json] --range_m 3.5 "
          "--elevation_deg 3.5 --wx 10 [--tx ... --wz ...] [--verdict] "
          "--output DIR",
          {"sonar", "range_m", "elevation_deg", "tx", "ty", "tz", "wx", "wy",
           "wz", "azimuth_min_deg", "azimuth_max_deg", "azimuth_step_deg",
           "verdict", "output"},
          &RunMotionField};
}

Command ImportArisCommand() {
  return {"import-aris",
          "convert a Sound Metrics ARIS .aris recording into a sequence folder",
          "fls3d import-aris --input FILE.aris --output SEQ [--range-bins N] "
          "[--frames a:b] [--poses poses.tum] [--beam-table CSV] "
          "[--elevation-aperture-deg X] [--model 1200|1800|3000]",
          {"input", "range_bins", "frames", "poses", "pose_tolerance_s",
           "beam_table", "elevation_aperture_deg", "preview_width_px", "model",
           "output"},
          &RunImportAris};
}

Command SolveCommand() {
  return {
      "solve", "solve the elevation map of one triplet or all of them (Ceres)",
      "fls3d solve --dataset SEQ [--frame NAME] --output OUT [--ssim=false] "
      "[--sweep=false] [--refine=false] [--linear_solver cgnr]",
      Join({kSolverFlags, kMotionFlags, kSequenceFlags}), &RunSolve};
}

Command DiagnoseCommand() {
  return {"diagnose",
          "observability of each triplet's elevation: sigma maps, rank, "
          "observable fraction, degenerate verdict",
          "fls3d diagnose --dataset SEQ [--frame NAME] --output OUT "
          "[--solution SOLVE_OUT] [--posterior=false]",
          Join({kDiagnosisFlags, kMotionFlags, kSequenceFlags}), &RunDiagnose};
}

Command FilterCommand() {
  return {"filter",
          "score every triplet's elevation observability: filter.csv with "
          "the verdict and the dominant motion",
          "fls3d filter --dataset SEQ --output OUT [--solution SOLVE_OUT] "
          "[--observable_sigma_fraction 0.2]",
          Join({kDiagnosisFlags, kSequenceFlags}), &RunFilter};
}

Command SimulateCommand() {
  return {
      "simulate",
      "render a dataset recipe (Table I motions) into a sequence folder",
      "fls3d simulate --recipe datasets/recipes/wx.json [--split test|train|"
      "val|all] [--scale default|table1] [--seed N] [--triplets N] "
      "[--threads N] --output DIR",
      {"recipe", "split", "scale", "seed", "triplets", "speckle_sigma",
       "gaussian_sigma", "pose_noise_rot_deg", "pose_noise_trans_m", "output",
       "threads"},
      &RunSimulate};
}

Command EvalCommand() {
  return {"eval",
          "Table II metrics (MAE, chamfer, f-score) of predictions vs truth",
          "fls3d eval --dataset SEQ --predictions OUT [--frame NAME] --output "
          "DIR",
          {"predictions", "dataset", "frame", "output"},
          &RunEval};
}

Command LabelCommand() {
  return {"label",
          "pseudo-labels for training: solve every triplet in parallel, "
          "resumably, with confidence, masks and a manifest.csv",
          "fls3d label --dataset SEQ --output OUT [--threads N] [--shard i/N] "
          "[solver flags of fls3d solve] [--observable_sigma_fraction 0.5] "
          "[--degenerate_below 0.02]\n"
          "       fls3d label --merge OUT0,OUT1,... --output OUT",
          Join({{"shard", "merge", "progress_interval_s"},
                kSolverFlags,
                kDiagnosisFlags,
                kMotionFlags,
                kSequenceFlags}),
          &RunLabel};
}

#ifdef FLS3D_WITH_TORCH
Command DistillCommand() {
  return {
      "distill",
      "train the LibTorch network on fls3d label outputs (optional build)",
      "fls3d distill --labels OUT[,OUT2...] --output model.pt [--epochs 40] "
      "[--finetune_epochs N] [--base_channels 16] [--levels 4] "
      "[--dataset SEQ] [--threads N]",
      {"labels", "epochs", "finetune_epochs", "batch_size", "learning_rate",
       "finetune_learning_rate", "val_fraction", "base_channels", "levels",
       "inputs", "hypotheses", "input_stride", "train_seed",
       "max_epochs_this_run", "dataset", "output", "threads"},
      &RunDistill};
}

Command InferCommand() {
  return {"infer",
          "elevation maps of a sequence from a distilled network (optional "
          "build)",
          "fls3d infer --model model.pt --dataset SEQ [--frame NAME] --output "
          "OUT [--threads N]",
          {"model", "dataset", "frame", "output", "threads"},
          &RunInfer};
}
#endif

}  // namespace

const std::vector<Command>& AllCommands() {
  static const std::vector<Command> commands = {
      MotionFieldCommand(), ImportArisCommand(), SolveCommand(),
      DiagnoseCommand(),    FilterCommand(),     SimulateCommand(),
      EvalCommand(),        LabelCommand(),
#ifdef FLS3D_WITH_TORCH
      DistillCommand(),     InferCommand(),
#endif
  };
  return commands;
}

}  // namespace fls3d
