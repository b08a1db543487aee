// libpng's error and warning handlers for fls3d's PNG reader and encoder.
// libpng's own print "libpng error: ..." to stderr before we can say which
// file it was (issue 21, case 17). These keep the message for the one-line
// error that names the file, and drop warnings. The error pointer given to
// png_create_*_struct must be a PngMessage.
#ifndef FLS3D_IO_PNG_MESSAGES_H_
#define FLS3D_IO_PNG_MESSAGES_H_

#include <png.h>

#include <cstdio>

namespace fls3d {

struct PngMessage {
  char text[128] = "";
};

// Keeps the message and returns to the caller's setjmp.
inline void KeepPngError(png_structp png, png_const_charp message) {
  auto* kept = static_cast<PngMessage*>(png_get_error_ptr(png));
  std::snprintf(kept->text, sizeof(kept->text), "%s", message);
  png_longjmp(png, 1);
}

inline void DropPngWarning(png_structp, png_const_charp) {}

}  // namespace fls3d

#endif  // FLS3D_IO_PNG_MESSAGES_H_
