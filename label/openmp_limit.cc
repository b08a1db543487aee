#include "label/openmp_limit.h"

#include <unistd.h>

#include <cstdlib>

namespace fls3d {

void RestartWithOpenMpThreadLimit(const std::vector<std::string>& argv) {
  if (std::getenv("OMP_THREAD_LIMIT") != nullptr || argv.empty()) return;
  if (::setenv("OMP_THREAD_LIMIT", "1", /*overwrite=*/0) != 0) return;
  std::vector<char*> args;
  for (const std::string& a : argv)
    args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  ::execv("/proc/self/exe", args.data());
  // exec failed (no /proc): carry on without the cap.
}

}  // namespace fls3d
