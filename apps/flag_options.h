// The one way from flags (apps/flags.h) to the options of the layers below:
// every command's conversion lives here, each one fills the options from
// the flags, checks them with the options' own Check() and, on failure,
// returns that message with the struct's field names replaced by the flags
// that set them (apps/flag_errors.h: "flag --sweep_hypotheses = 1 must be
// >= 2", not "sweep.num_hypotheses = 1 ...").
#ifndef FLS3D_APPS_FLAG_OPTIONS_H_
#define FLS3D_APPS_FLAG_OPTIONS_H_

#include <string>
#include <utility>
#include <vector>

#include "apps/flag_errors.h"
#include "aris/aris_import.h"
#include "datasets/dataset_generator.h"
#include "datasets/recipe.h"
#include "label/label_run.h"
#include "solver/elevation_diagnosis.h"
#include "solver/elevation_solver.h"
#include "solver/motion_field_sweep.h"

#ifdef FLS3D_WITH_TORCH
#include "distill/distill_trainer.h"
#include "distill/label_set.h"
#endif

namespace fls3d {

// The threads --threads asks for: 0 = one per core. The one rule for every
// command; its bounds, [0, MaxThreads()], are checked for every command that
// takes --threads before the command runs (apps/command.h, FlagBounds).
int ThreadsFromFlags();

// solve (and label): every solver flag and --threads. Checked.
bool SolverOptionsFromFlags(ElevationSolverOptions* options,
                            std::string* error);

// diagnose: the solver's defaults with the motion flags and --threads (the
// options an earlier solve recorded replace them with --solution). Checked.
bool DiagnoseSolverOptionsFromFlags(ElevationSolverOptions* options,
                                    std::string* error);

// diagnose, filter and label: the diagnosis thresholds and --posterior.
// Checked.
bool DiagnosisOptionsFromFlags(DiagnosisOptions* options, std::string* error);

// label: solver, diagnosis, --shard, --frame, --threads (workers) and the
// progress flags. Checked.
bool LabelRunOptionsFromFlags(LabelRunOptions* options, std::string* error);

// motion-field: the motion (--tx .. --wz) and the sweep (--range_m,
// --elevation_deg, --azimuth_*). Checked.
bool MotionFieldFromFlags(MotionFlags* motion, MotionFieldSweepOptions* sweep,
                          std::string* error);

// simulate: --recipe, --output and the overrides checked, and the generate
// options of every split but its name (--scale, --triplets, --threads).
bool GenerateOptionsFromFlags(GenerateOptions* options, std::string* error);
// simulate: the recipe with --seed, --speckle_sigma and --gaussian_sigma
// applied, and the splits --split names (all of the recipe's for "all").
bool ApplyRecipeFlags(Recipe* recipe, std::vector<std::string>* splits,
                      std::string* error);

// import-aris: --input, --output and the import's flags. Checked.
bool ArisImportOptionsFromFlags(ArisImportOptions* options, std::string* error);

#ifdef FLS3D_WITH_TORCH
// distill: the network, the training and --dataset (the label set's
// sequence). Checked.
bool DistillOptionsFromFlags(DistillOptions* options,
                             LabelSetOptions* set_options, std::string* error);
#endif

// A comma-separated flag (--labels, --merge) as its non-empty items.
std::vector<std::string> SplitFlagList(const std::string& text);

// The flags every command that reads and writes a sequence folder requires,
// in the order given: "--NAME is required" for the first one empty.
bool RequireFlags(const std::vector<std::string>& names, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_APPS_FLAG_OPTIONS_H_
