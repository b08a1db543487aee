// NumPy .npy files of dtype <f4, 2-D, C order (FORMAT.md elevation maps and
// every per-pixel output), read and written without NumPy.
#ifndef FLS3D_IO_NPY_FILE_H_
#define FLS3D_IO_NPY_FILE_H_

#include <string>

#include "solver/image.h"

namespace fls3d {

// Reads a (rows, cols) '<f4' array. A bad magic, version, header, dtype
// (e.g. '<f8'), Fortran order, shape different from the expected one (when
// expected_rows/cols > 0) or truncated data is an error naming file and field.
bool ReadNpyFloat32(const std::string& path, int expected_rows,
                    int expected_cols, Image* array, std::string* error);
// Writes format version 1.0, '<f4', C order, atomically.
bool WriteNpyFloat32(const std::string& path, const Image& array,
                     std::string* error);

}  // namespace fls3d

#endif  // FLS3D_IO_NPY_FILE_H_
