// The command table against the flags: every flag of fls3d is taken by a
// command (a flag no list names would be rejected by every command, and
// missing from every --help), every listed flag exists, and the flag ->
// options conversion names flags in its errors.
#include "apps/command.h"

#include <gflags/gflags.h>
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <thread>

#include "apps/flag_options.h"

namespace fls3d {
namespace {

// Ours are defined in apps/ (flags.cc); glog's and gflags' own (--v,
// --flagfile, ...) are not.
bool LibraryFlag(const gflags::CommandLineFlagInfo& flag) {
  return flag.filename.find("apps/") == std::string::npos;
}

TEST(CommandTest, EveryFlagIsTakenByACommand) {
  std::vector<gflags::CommandLineFlagInfo> flags;
  gflags::GetAllFlags(&flags);
  int ours = 0;
  for (const gflags::CommandLineFlagInfo& flag : flags) {
    if (LibraryFlag(flag)) continue;
    ++ours;
    bool taken = false;
    for (const Command& command : AllCommands()) {
      taken |= TakesFlag(command, flag.name);
    }
    EXPECT_TRUE(taken) << "--" << flag.name << " (" << flag.filename
                       << ") is taken by no command: add it to a list in "
                          "apps/commands.cc";
  }
  // The common flags and at least the solver's are there.
  EXPECT_GT(ours, 40);
}

TEST(CommandTest, EveryListedFlagExistsOnce) {
  for (const Command& command : AllCommands()) {
    std::set<std::string> seen;
    for (const std::string& name : command.flags) {
      gflags::CommandLineFlagInfo info;
      EXPECT_TRUE(gflags::GetCommandLineFlagInfo(name.c_str(), &info))
          << command.name << ": --" << name << " is not defined";
      EXPECT_TRUE(seen.insert(name).second)
          << command.name << ": --" << name << " listed twice";
    }
  }
  for (const FlagBound& bound : FlagBounds()) {
    gflags::CommandLineFlagInfo info;
    EXPECT_TRUE(gflags::GetCommandLineFlagInfo(bound.name, &info))
        << "bound of an undefined flag --" << bound.name;
  }
}

TEST(CommandTest, SharedGroupsReachEveryCommandThatNeedsThem) {
  std::set<std::string> names;
  for (const Command& command : AllCommands()) names.insert(command.name);
  for (const char* name : {"solve", "diagnose", "filter", "label", "eval",
                           "simulate", "motion-field", "import-aris"}) {
    EXPECT_EQ(names.count(name), 1u) << name;
  }
  for (const Command& command : AllCommands()) {
    const std::string name = command.name;
    if (name == "solve" || name == "label") {
      EXPECT_TRUE(TakesFlag(command, "sweep_hypotheses")) << name;
      EXPECT_TRUE(TakesFlag(command, "refine_motion")) << name;
    }
    if (name == "diagnose" || name == "filter" || name == "label") {
      EXPECT_TRUE(TakesFlag(command, "degenerate_below")) << name;
    }
    // Only distill and infer (LibTorch builds) take the network's flags.
    EXPECT_EQ(TakesFlag(command, "epochs"), name == "distill") << name;
  }
}

// Sets a flag for one test and restores it.
class FlagSaver {
 public:
  FlagSaver(const char* name, const char* value) : name_(name) {
    gflags::CommandLineFlagInfo info;
    EXPECT_TRUE(gflags::GetCommandLineFlagInfo(name, &info));
    old_ = info.current_value;
    EXPECT_FALSE(gflags::SetCommandLineOption(name, value).empty());
  }
  ~FlagSaver() { gflags::SetCommandLineOption(name_, old_.c_str()); }

 private:
  const char* name_;
  std::string old_;
};

TEST(FlagOptionsTest, ErrorsNameTheFlagNotTheField) {
  ElevationSolverOptions solver;
  std::string error;
  ASSERT_TRUE(SolverOptionsFromFlags(&solver, &error)) << error;
  {
    FlagSaver saver("sweep_hypotheses", "1");
    EXPECT_FALSE(SolverOptionsFromFlags(&solver, &error));
    EXPECT_EQ(error, "flag --sweep_hypotheses = 1 must be >= 2");
  }
  {
    FlagSaver saver("sweep_cost", "census");
    EXPECT_FALSE(SolverOptionsFromFlags(&solver, &error));
    EXPECT_EQ(error, "flag --sweep_cost = 'census' must be 'l1' or 'zncc'");
  }
  {
    // In the flag's units (deg), not the field's (rad).
    FlagSaver saver("motion_prior_rot_deg", "0");
    EXPECT_FALSE(SolverOptionsFromFlags(&solver, &error));
    EXPECT_EQ(error, "flag --motion_prior_rot_deg = 0 must be > 0");
  }
  {
    FlagSaver saver("refine_motion", "true");
    FlagSaver window("ssim_constant_window", "false");
    EXPECT_FALSE(SolverOptionsFromFlags(&solver, &error));
    EXPECT_EQ(error.rfind("flag --refine_motion needs", 0), 0u) << error;
    EXPECT_NE(error.find("--ssim_constant_window"), std::string::npos) << error;
  }
  DiagnosisOptions diagnosis;
  {
    FlagSaver saver("degenerate_below", "0.5");
    EXPECT_FALSE(DiagnosisOptionsFromFlags(&diagnosis, &error));
    EXPECT_EQ(error,
              "flag --effective_from = 0.25 must be in [--degenerate_below, "
              "1]");
  }
  // A message that names no field of the table is kept as it is.
  EXPECT_EQ(FlagError({{"beta", "beta"}}, "x = 1 must be > 2"),
            "x = 1 must be > 2");
}

TEST(FlagOptionsTest, ZeroThreadsIsOnePerCore) {
  {
    FlagSaver saver("threads", "0");
    EXPECT_EQ(
        ThreadsFromFlags(),
        std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  }
  FlagSaver saver("threads", "3");
  EXPECT_EQ(ThreadsFromFlags(), 3);
  ElevationSolverOptions solver;
  std::string error;
  ASSERT_TRUE(SolverOptionsFromFlags(&solver, &error)) << error;
  EXPECT_EQ(solver.num_threads, 3);
}

}  // namespace
}  // namespace fls3d
