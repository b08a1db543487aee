#include "apps/command.h"

#include <gflags/gflags.h>

#include <algorithm>
#include <iostream>

#include "io/excerpt.h"

namespace fls3d {
namespace {

void PrintHelp(const Command& command) {
  std::cout << "fls3d " << command.name << ": " << command.summary << "\n\n"
            << "usage: " << command.usage << "\n\nflags:\n";
  // In the order of the command's list.
  for (const std::string& name : command.flags) {
    gflags::CommandLineFlagInfo flag;
    if (!gflags::GetCommandLineFlagInfo(name.c_str(), &flag)) continue;
    std::cout << "  --" << flag.name << " (" << flag.description << ")\n"
              << "      type: " << flag.type << "  default: \""
              << flag.default_value << "\"\n";
  }
}

// False (with the message) when a flag the command takes is out of bounds.
bool CheckFlagBounds(const Command& command, std::string* error) {
  for (const FlagBound& bound : FlagBounds()) {
    gflags::CommandLineFlagInfo flag;
    if (!gflags::GetCommandLineFlagInfo(bound.name, &flag) ||
        !TakesFlag(command, flag.name)) {
      continue;
    }
    if (!CheckFlagBound(bound, flag.current_value, error)) return false;
  }
  return true;
}

}  // namespace

bool TakesFlag(const Command& command, const std::string& flag) {
  return std::find(command.flags.begin(), command.flags.end(), flag) !=
         command.flags.end();
}

bool ParseCommandFlags(const Command& command, int* argc, char*** argv,
                       int* exit_code) {
  for (int i = 1; i < *argc; ++i) {
    const std::string arg = (*argv)[i];
    if (arg == "--help" || arg == "-help" || arg == "-h" ||
        arg == "--helpfull") {
      PrintHelp(command);
      *exit_code = 0;
      return false;
    }
  }
  gflags::SetUsageMessage(command.usage);
  gflags::ParseCommandLineNonHelpFlags(argc, argv, /*remove_flags=*/true);
  if (*argc > 1) {
    *exit_code =
        ReportError(command.name, std::string("unexpected argument '") +
                                      Excerpt((*argv)[1]) + "'");
    return false;
  }
  std::vector<gflags::CommandLineFlagInfo> flags;
  gflags::GetAllFlags(&flags);
  for (const auto& flag : flags) {
    if (flag.is_default || TakesFlag(command, flag.name)) continue;
    // glog's own flags (--v, --logtostderr, ...) are accepted everywhere.
    if (flag.filename.find("glog") != std::string::npos ||
        flag.filename.find("logging") != std::string::npos) {
      continue;
    }
    *exit_code = ReportError(command.name, "flag --" + flag.name +
                                               " does not apply to this command"
                                               " (see fls3d " +
                                               command.name + " --help)");
    return false;
  }
  std::string error;
  if (!CheckFlagBounds(command, &error)) {
    *exit_code = ReportError(command.name, error);
    return false;
  }
  return true;
}

int ReportError(const std::string& command, const std::string& message) {
  std::cerr << "fls3d " << command << ": error: " << message << std::endl;
  return 2;
}

void ReportFrameError(const std::string& command, const std::string& frame,
                      const std::string& message) {
  std::cerr << "fls3d " << command << ": error: frame " << frame << ": "
            << message << std::endl;
}

int FramesExitCode(int failures) { return failures == 0 ? 0 : 1; }

}  // namespace fls3d
