// The subcommands of the `fls3d` binary. Each command is one short function
// (parse -> check -> read -> run -> write -> report) in its own file,
// `<name>_command.cc`; every flag is defined in flags.cc, converted to
// options in flag_options.cc, and taken by the commands whose list in
// commands.cc names it.
#ifndef FLS3D_APPS_COMMAND_H_
#define FLS3D_APPS_COMMAND_H_

#include <cstdint>
#include <string>
#include <vector>

namespace fls3d {

struct Command {
  const char* name;     // as typed: `fls3d <name>`
  const char* summary;  // one line for `fls3d help`
  const char* usage;    // the synopsis for `fls3d <name> --help`
  // The flags this command takes, by name: `--help` lists them, a flag of
  // another command is rejected, and only these are bound-checked.
  std::vector<std::string> flags;
  int (*run)(int argc, char** argv);  // argv[0] is the command name
};

// Every command, in the order `fls3d help` lists them.
const std::vector<Command>& AllCommands();

// Whether `flag` (a gflags name) is one of the command's.
bool TakesFlag(const Command& command, const std::string& flag);

// Parses the command line for `command` (gflags), handles --help, and rejects
// flags that belong to other commands. Returns false when the caller should
// return `*exit_code` at once (help shown, or a bad flag reported).
bool ParseCommandFlags(const Command& command, int* argc, char*** argv,
                       int* exit_code);

// The most --threads any command accepts: 8 per core (so 16 on 2 cores).
// One rule for every command (issue 21, cases 5 and 16): 0 = one per core,
// 1 .. MaxThreads() as given, anything else (also -1) an error.
int MaxThreads();

// Upper bounds of the flags that size allocations, checked before anything
// is allocated (issue 21, cases 5-7; docs/hostile_input.md): a flag a command
// takes outside its bounds is an error naming the flag, its value and the
// bounds.
struct FlagBound {
  const char* name;
  int64_t min;
  int64_t max;
  const char* meaning;  // appended to the message, e.g. "(0 = keep)"
};
const std::vector<FlagBound>& FlagBounds();
// False, with "flag --NAME = TEXT must be in [MIN, MAX] MEANING", unless
// `text` is an integer within the bound (apps/flag_bounds.cc: no gflags, so
// the Python module checks its keywords with the same rule and message).
bool CheckFlagBound(const FlagBound& bound, const std::string& text,
                    std::string* error);

// Prints "fls3d <command>: error: <message>" on one line to stderr; returns
// the exit code for bad input (2).
int ReportError(const std::string& command, const std::string& message);

// The bad-frame policy of every command that loops over frames (solve,
// diagnose, filter, eval, infer, label; docs/bad_frames.md): every frame is
// processed; each one that fails is reported on one line, "fls3d <command>:
// error: frame NAME: <message>", and the others go on; at the end the exit
// code is 1 if any failed. Errors before the loop (flags, the sequence, the
// output folder) stop at once with 2.
void ReportFrameError(const std::string& command, const std::string& frame,
                      const std::string& message);
// 0 when no frame failed, else 1.
int FramesExitCode(int failures);

}  // namespace fls3d

#endif  // FLS3D_APPS_COMMAND_H_
