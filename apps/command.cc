#include "apps/command.h"

#include <gflags/gflags.h>

#include <algorithm>
#include <iostream>

#include "io/excerpt.h"

namespace fls3d {
namespace {

std::string Basename(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool Contains(const std::vector<std::string>& list, const std::string& s) {
  return std::find(list.begin(), list.end(), s) != list.end();
}

bool Owned(const Command& command, const gflags::CommandLineFlagInfo& flag) {
  const std::string base = Basename(flag.filename);
  return Contains(command.flag_files, base) ||
         (base == "common_flags.cc" &&
          Contains(command.common_flags, flag.name));
}

void PrintHelp(const Command& command) {
  std::cout << "fls3d " << command.name << ": " << command.summary << "\n\n"
            << "usage: " << command.usage << "\n\nflags:\n";
  std::vector<gflags::CommandLineFlagInfo> flags;
  gflags::GetAllFlags(&flags);
  for (const auto& flag : flags) {
    if (!Owned(command, flag)) continue;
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
        !Owned(command, flag)) {
      continue;
    }
    if (!CheckFlagBound(bound, flag.current_value, error)) return false;
  }
  return true;
}

}  // namespace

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
    if (flag.is_default || Owned(command, flag)) continue;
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

}  // namespace fls3d
