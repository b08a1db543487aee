#include "apps/common_flags.h"

DEFINE_string(dataset, "", "Sequence folder to read (FORMAT.md layout).");
DEFINE_string(frame, "",
              "Target frame NAME to process; empty = every triplet.");
DEFINE_string(output, "", "Folder for the outputs (created if missing).");
DEFINE_int32(threads, 0,
             "Threads to use; 0 = all cores (results do not depend on it).");
