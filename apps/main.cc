// fls3d: one binary, `fls3d <command> --flags` (COLMAP's pattern). `main`
// only dispatches; each command lives in its own file.
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cstring>
#include <iostream>

#include "apps/command.h"

namespace {

void PrintCommands() {
  std::cout << "usage: fls3d <command> [--flags]\n"
               "       fls3d <command> --help   (the command's flags)\n\n"
               "commands:\n";
  for (const fls3d::Command& command : fls3d::AllCommands()) {
    std::cout << "  " << command.name;
    for (size_t i = std::strlen(command.name); i < 16; ++i) std::cout << ' ';
    std::cout << command.summary << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  if (argc < 2 || std::strcmp(argv[1], "help") == 0 ||
      std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    if (argc >= 3 && std::strcmp(argv[1], "help") == 0) {
      for (const fls3d::Command& command : fls3d::AllCommands()) {
        if (std::strcmp(argv[2], command.name) == 0) {
          char help[] = "--help";
          char* args[] = {argv[2], help};
          int n = 2;
          char** a = args;
          int code = 0;
          fls3d::ParseCommandFlags(command, &n, &a, &code);
          return code;
        }
      }
    }
    PrintCommands();
    return argc < 2 ? 2 : 0;
  }
  for (const fls3d::Command& command : fls3d::AllCommands()) {
    if (std::strcmp(argv[1], command.name) != 0) continue;
    int sub_argc = argc - 1;
    char** sub_argv = argv + 1;
    int exit_code = 0;
    if (!fls3d::ParseCommandFlags(command, &sub_argc, &sub_argv, &exit_code)) {
      return exit_code;
    }
    return command.run(sub_argc, sub_argv);
  }
  std::cerr << "fls3d: error: unknown command '" << argv[1]
            << "' (fls3d help lists the commands)" << std::endl;
  return 2;
}
