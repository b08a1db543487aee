// A JSON number as an int, checked. nlohmann's get<int>() truncates an
// integer beyond int's range and is undefined behaviour for a float beyond
// it (fuzz/label_record_fuzzer.cc found "index": 1.1e83), so every int read
// from a file goes through IntFromJson.
#ifndef FLS3D_IO_JSON_INT_H_
#define FLS3D_IO_JSON_INT_H_

#include <nlohmann/json.hpp>

namespace fls3d {

enum class JsonIntError { kNone, kNotANumber, kNotAnInteger, kOutOfRange };

// `value` as an int in *out (written only on kNone). A whole float (128.0)
// is an integer; 12.5 is not.
JsonIntError IntFromJson(const nlohmann::json& value, int* out);

// "is a string, expected an integer", "is not an integer", ... for an error
// message that quotes the value before it; empty for kNone.
const char* JsonIntErrorText(JsonIntError error);

}  // namespace fls3d

#endif  // FLS3D_IO_JSON_INT_H_
