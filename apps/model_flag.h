// --model, taken by two commands with one meaning each: import-aris (the
// ARIS model) and infer (the network file). gflags has one namespace, so the
// flag is defined once here.
#ifndef FLS3D_APPS_MODEL_FLAG_H_
#define FLS3D_APPS_MODEL_FLAG_H_

#include <gflags/gflags.h>

DECLARE_string(model);

#endif  // FLS3D_APPS_MODEL_FLAG_H_
