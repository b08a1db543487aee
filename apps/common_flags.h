// Flags shared by every command that reads a sequence folder (FORMAT.md).
#ifndef FLS3D_APPS_COMMON_FLAGS_H_
#define FLS3D_APPS_COMMON_FLAGS_H_

#include <gflags/gflags.h>

DECLARE_string(dataset);
DECLARE_string(frame);
DECLARE_string(output);
DECLARE_int32(threads);

#endif  // FLS3D_APPS_COMMON_FLAGS_H_
