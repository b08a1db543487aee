// Dataset recipes (datasets/recipe.h): parse and check, nothing rendered.
#include "datasets/recipe.h"
#include "fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fls3d;
  Recipe recipe;
  std::string error;
  if (!ReadRecipe(WriteFuzzFile("recipe.json", data, size), &recipe, &error)) {
    CheckOneLine(error);
    return 0;
  }
  if (!recipe.Check(&error)) std::abort();  // accepted means valid
  return 0;
}
