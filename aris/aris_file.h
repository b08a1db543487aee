// Sound Metrics ARIS recordings (.aris), read without the vendor SDK. The
// facts used (testdata/aris/README.md): little-endian; a 1024-byte file
// header, then frames of a 1024-byte frame header plus beams × samples uint8
// samples stored sample-major (for each range sample, every beam); ARIS beam 0
// is the right-most beam (beams are numbered right to left).
//
// Frame FI (0-based) starts at 1024 + FI·(1024 + beams·samples), computed in
// 64 bits; the frame count comes from the file size (the header's FrameCount
// is ignored) and a trailing partial frame is reported, not read.
//
// Beam order in our images (docs/aris_import.md): column j holds ARIS beam
// (beams − 1 − j), so the right-most beam is the right-most column and a fan
// view (x up, positive azimuth to the right) shows the scene unmirrored.
#ifndef FLS3D_ARIS_ARIS_FILE_H_
#define FLS3D_ARIS_ARIS_FILE_H_

#include <cstdint>
#include <string>

#include "solver/image.h"

namespace fls3d {

constexpr uint32_t kArisSignature = 0x05464444;  // "DDF\x05"
constexpr int kArisFileHeaderBytes = 1024;
constexpr int kArisFrameHeaderBytes = 1024;

// Beams of a PingMode: 1-2 -> 48, 3-5 -> 96, 6-8 -> 64, 9-12 -> 128; 0 for
// any other value (invalid).
int ArisBeamsFromPingMode(uint32_t ping_mode);

// The frame header fields fls3d uses (offsets in the README).
struct ArisFrameHeader {
  int64_t position = 0;           // 0-based frame position in the file (FI)
  uint32_t frame_index = 0;       // FrameIndex @0, as recorded
  uint64_t frame_time_us = 0;     // FrameTime @4 [µs since 1970]
  uint32_t ping_mode = 0;         // PingMode @436
  int num_beams = 0;              // from PingMode
  uint32_t sample_period_us = 0;  // SamplePeriod @452 [µs]
  float sound_speed_mps = 0.0f;   // SoundSpeed @464 [m/s]
  uint32_t samples_per_beam = 0;  // SamplesPerBeam @468
  uint32_t sample_start_delay_us = 0;  // SampleStartDelay @476 [µs]
  uint32_t large_lens = 0;             // LargeLens @480
  uint32_t reordered_samples = 0;      // ReorderedSamples @516
  float depth_m = 0.0f;                // Depth @128
  float pitch_deg = 0.0f;              // @136
  float roll_deg = 0.0f;               // @144
  float heading_deg = 0.0f;            // @152
  float sonar_pan_deg = 0.0f;          // @244
  float sonar_tilt_deg = 0.0f;         // @248
  float sonar_roll_deg = 0.0f;         // @252

  // Range of sample i is WindowStart + i·SampleLength (two-way travel time
  // halved): WindowStart = SampleStartDelay·1e-6·c/2, SampleLength =
  // SamplePeriod·1e-6·c/2 [m].
  double window_start_m() const;
  double sample_length_m() const;
  double frame_time_s() const { return frame_time_us * 1e-6; }
};

// The layout of a file, from its size, the file header and frame 0's header.
struct ArisFile {
  std::string path;
  uint64_t file_size_bytes = 0;
  uint32_t ping_mode = 0;             // frame 0's; every frame must agree
  int num_beams = 0;                  // image columns W
  int samples_per_beam = 0;           // image rows H
  uint64_t frame_bytes = 0;           // 1024 + beams·samples
  int64_t num_frames = 0;             // complete frames
  bool truncated_last_frame = false;  // a trailing partial frame was skipped
  uint64_t trailing_bytes = 0;        // its size
  ArisFrameHeader first_frame;        // frame 0's header

  // Byte offset of frame `position`'s header (64-bit arithmetic).
  uint64_t FrameOffset(int64_t position) const;
};

// Checks the file header signature, reads and validates frame 0's header and
// derives the frame count. Errors are one line naming the file, the frame and
// the field: a missing or short file, a bad signature, an unknown PingMode,
// zero samples, a SoundSpeed outside [1300, 1800] m/s (water's physical
// range, with margin), a zero SamplePeriod,
// ReorderedSamples 0 (raw hardware order is not supported), or no complete
// frame. Nothing is allocated from declared sizes before they are checked
// against the file size.
bool OpenArisFile(const std::string& path, ArisFile* file, std::string* error);

// The SoundSpeed a frame header may declare [m/s].
constexpr float kMinSoundSpeedMps = 1300.0f;
constexpr float kMaxSoundSpeedMps = 1800.0f;

// Reads and validates the header of frame `position` (0 <= position <
// num_frames): signature, PingMode and the geometry fields as above, and the
// same PingMode and SamplesPerBeam as frame 0 (the layout must not change).
bool ReadArisFrameHeader(const ArisFile& file, int64_t position,
                         ArisFrameHeader* header, std::string* error);

// Reads frame `position`'s samples as an Image of samples_per_beam rows (near
// to far) × num_beams columns, column j = ARIS beam (beams − 1 − j), intensity
// = sample / 255 (0..255 is 0..80 dB).
bool ReadArisFrameImage(const ArisFile& file, int64_t position, Image* image,
                        std::string* error);

}  // namespace fls3d

#endif  // FLS3D_ARIS_ARIS_FILE_H_
