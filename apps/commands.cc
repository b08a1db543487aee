// The command table of `fls3d`. Add a command: write `<name>_command.cc`
// with a `Run<Name>(int, char**)` function, declare it here, add a row.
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

const std::vector<Command>& AllCommands() {
  static const std::vector<Command> commands = {
      {"motion-field",
       "the motion field of Eq. 9/10 for a motion (CSV + Fig. 4-style plot)",
       "fls3d motion-field [--sonar sonar.json] --range_m 3.5 "
       "--elevation_deg 3.5 --wx 10 [--tx ... --wz ...] [--verdict] "
       "--output DIR",
       {"motion_field_command.cc"},
       {"output"},
       &RunMotionField},
      {"import-aris",
       "convert a Sound Metrics ARIS .aris recording into a sequence folder",
       "fls3d import-aris --input FILE.aris --output SEQ [--range-bins N] "
       "[--frames a:b] [--poses poses.tum] [--beam-table CSV] "
       "[--elevation-aperture-deg X] [--model 1200|1800|3000]",
       {"import_aris_command.cc", "model_flag.cc"},
       {"output"},
       &RunImportAris},
      {"solve",
       "solve the elevation map of one triplet or all of them (Ceres)",
       "fls3d solve --dataset SEQ [--frame NAME] --output OUT [--ssim=false] "
       "[--sweep=false] [--refine=false] [--linear_solver cgnr]",
       {"solve_command.cc", "motion_flags.cc"},
       {"dataset", "frame", "output", "threads"},
       &RunSolve},
      {"diagnose",
       "observability of each triplet's elevation: sigma maps, rank, "
       "observable fraction, degenerate verdict",
       "fls3d diagnose --dataset SEQ [--frame NAME] --output OUT "
       "[--solution SOLVE_OUT] [--posterior=false]",
       {"diagnose_command.cc", "motion_flags.cc"},
       {"dataset", "frame", "output", "threads"},
       &RunDiagnose},
      {"filter",
       "score every triplet's elevation observability: filter.csv with "
       "the verdict and the dominant motion",
       "fls3d filter --dataset SEQ --output OUT [--solution SOLVE_OUT] "
       "[--observable_sigma_fraction 0.2]",
       {"filter_command.cc", "diagnose_command.cc"},
       {"dataset", "frame", "output", "threads"},
       &RunFilter},
      {"simulate",
       "render a dataset recipe (Table I motions) into a sequence folder",
       "fls3d simulate --recipe datasets/recipes/wx.json [--split test|train|"
       "val|all] [--scale default|table1] [--seed N] [--triplets N] "
       "[--threads N] --output DIR",
       {"simulate_command.cc"},
       {"output", "threads"},
       &RunSimulate},
      {"eval",
       "Table II metrics (MAE, chamfer, f-score) of predictions vs truth",
       "fls3d eval --dataset SEQ --predictions OUT [--frame NAME] --output "
       "DIR",
       {"eval_command.cc"},
       {"dataset", "frame", "output"},
       &RunEval},
      {"label",
       "pseudo-labels for training: solve every triplet in parallel, "
       "resumably, with confidence, masks and a manifest.csv",
       "fls3d label --dataset SEQ --output OUT [--threads N] [--shard i/N] "
       "[solver flags of fls3d solve] [--observable_sigma_fraction 0.5] "
       "[--degenerate_below 0.02]\n"
       "       fls3d label --merge OUT0,OUT1,... --output OUT",
       {"label_command.cc", "solve_command.cc", "diagnose_command.cc",
        "motion_flags.cc"},
       {"dataset", "frame", "output", "threads"},
       &RunLabel},
#ifdef FLS3D_WITH_TORCH
      {"distill",
       "train the LibTorch network on fls3d label outputs (optional build)",
       "fls3d distill --labels OUT[,OUT2...] --output model.pt [--epochs 40] "
       "[--finetune_epochs N] [--base_channels 16] [--levels 4] "
       "[--dataset SEQ] [--threads N]",
       {"distill_command.cc"},
       {"dataset", "output", "threads"},
       &RunDistill},
      {"infer",
       "elevation maps of a sequence from a distilled network (optional "
       "build)",
       "fls3d infer --model model.pt --dataset SEQ [--frame NAME] --output "
       "OUT [--threads N]",
       {"infer_command.cc", "model_flag.cc"},
       {"dataset", "frame", "output", "threads"},
       &RunInfer},
#endif
  };
  return commands;
}

}  // namespace fls3d
