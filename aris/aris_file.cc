#include "aris/aris_file.h"

#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace fls3d {
namespace {

// Frame header field offsets (testdata/aris/README.md).
constexpr int kFrameIndexOffset = 0;
constexpr int kFrameTimeOffset = 4;
constexpr int kVersionOffset = 12;
constexpr int kDepthOffset = 128;
constexpr int kPitchOffset = 136;
constexpr int kRollOffset = 144;
constexpr int kHeadingOffset = 152;
constexpr int kSonarPanOffset = 244;
constexpr int kSonarTiltOffset = 248;
constexpr int kSonarRollOffset = 252;
constexpr int kPingModeOffset = 436;
constexpr int kSamplePeriodOffset = 452;
constexpr int kSoundSpeedOffset = 464;
constexpr int kSamplesPerBeamOffset = 468;
constexpr int kSampleStartDelayOffset = 476;
constexpr int kLargeLensOffset = 480;
constexpr int kReorderedSamplesOffset = 516;

uint32_t U32(const unsigned char* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}
uint64_t U64(const unsigned char* p) {
  return static_cast<uint64_t>(U32(p)) | static_cast<uint64_t>(U32(p + 4))
                                             << 32;
}
float F32(const unsigned char* p) {
  const uint32_t bits = U32(p);
  float value;
  std::memcpy(&value, &bits, sizeof(value));
  return value;
}

std::string Hex(uint32_t value) {
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "0x%08X", value);
  return buffer;
}

std::string FramePrefix(const std::string& path, int64_t position) {
  return path + ": frame " + std::to_string(position) + ": ";
}

// Reads exactly `n` bytes at `offset`; false when the file is shorter.
bool ReadAt(std::ifstream& stream, uint64_t offset, size_t n,
            unsigned char* buffer) {
  stream.clear();
  stream.seekg(static_cast<std::streamoff>(offset), std::ios::beg);
  if (!stream) return false;
  stream.read(reinterpret_cast<char*>(buffer), static_cast<std::streamsize>(n));
  return stream.gcount() == static_cast<std::streamsize>(n);
}

bool OpenStream(const std::string& path, std::ifstream* stream,
                std::string* error) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    *error = path + ": not a readable file";
    return false;
  }
  stream->open(path, std::ios::binary);
  if (!*stream) {
    *error = path + ": cannot open for reading";
    return false;
  }
  return true;
}

// Decodes a frame header and checks the fields every frame must carry.
bool DecodeFrameHeader(const unsigned char* bytes, const std::string& path,
                       int64_t position, ArisFrameHeader* header,
                       std::string* error) {
  const std::string prefix = FramePrefix(path, position);
  const uint32_t version = U32(bytes + kVersionOffset);
  if (version != kArisSignature) {
    *error = prefix + "frame header Version " + Hex(version) +
             " is not the ARIS signature " + Hex(kArisSignature);
    return false;
  }
  ArisFrameHeader h;
  h.position = position;
  h.frame_index = U32(bytes + kFrameIndexOffset);
  h.frame_time_us = U64(bytes + kFrameTimeOffset);
  h.ping_mode = U32(bytes + kPingModeOffset);
  h.num_beams = ArisBeamsFromPingMode(h.ping_mode);
  h.sample_period_us = U32(bytes + kSamplePeriodOffset);
  h.sound_speed_mps = F32(bytes + kSoundSpeedOffset);
  h.samples_per_beam = U32(bytes + kSamplesPerBeamOffset);
  h.sample_start_delay_us = U32(bytes + kSampleStartDelayOffset);
  h.large_lens = U32(bytes + kLargeLensOffset);
  h.reordered_samples = U32(bytes + kReorderedSamplesOffset);
  h.depth_m = F32(bytes + kDepthOffset);
  h.pitch_deg = F32(bytes + kPitchOffset);
  h.roll_deg = F32(bytes + kRollOffset);
  h.heading_deg = F32(bytes + kHeadingOffset);
  h.sonar_pan_deg = F32(bytes + kSonarPanOffset);
  h.sonar_tilt_deg = F32(bytes + kSonarTiltOffset);
  h.sonar_roll_deg = F32(bytes + kSonarRollOffset);

  if (h.num_beams == 0) {
    *error = prefix + "PingMode " + std::to_string(h.ping_mode) +
             " is not a known ping mode (1-12)";
    return false;
  }
  if (h.samples_per_beam == 0) {
    *error = prefix + "SamplesPerBeam is 0";
    return false;
  }
  // The image must be addressable with int rows × cols.
  if (h.samples_per_beam > static_cast<uint32_t>(INT_MAX / h.num_beams)) {
    *error = prefix + "SamplesPerBeam " + std::to_string(h.samples_per_beam) +
             " is too large for " + std::to_string(h.num_beams) + " beams";
    return false;
  }
  // Sound in water travels at 1400-1600 m/s (fresh water near 0 C to warm
  // sea water); anything outside [kMinSoundSpeedMps, kMaxSoundSpeedMps] is a
  // corrupt header, whose ranges would be nonsense (1e-33 m, 1e36 m).
  if (!std::isfinite(h.sound_speed_mps) ||
      h.sound_speed_mps < kMinSoundSpeedMps ||
      h.sound_speed_mps > kMaxSoundSpeedMps) {
    std::ostringstream value;
    value << h.sound_speed_mps;
    *error = prefix + "SoundSpeed " + value.str() +
             " m/s is outside the speed of sound in water [" +
             std::to_string(static_cast<int>(kMinSoundSpeedMps)) + ", " +
             std::to_string(static_cast<int>(kMaxSoundSpeedMps)) + "] m/s";
    return false;
  }
  if (h.sample_period_us == 0) {
    *error = prefix + "SamplePeriod is 0 us";
    return false;
  }
  if (h.reordered_samples == 0) {
    *error = prefix +
             "ReorderedSamples is 0 (samples in raw hardware beam order are "
             "not supported; re-export the file with ARIScope)";
    return false;
  }
  *header = h;
  return true;
}

}  // namespace

int ArisBeamsFromPingMode(uint32_t ping_mode) {
  if (ping_mode >= 1 && ping_mode <= 2) return 48;
  if (ping_mode >= 3 && ping_mode <= 5) return 96;
  if (ping_mode >= 6 && ping_mode <= 8) return 64;
  if (ping_mode >= 9 && ping_mode <= 12) return 128;
  return 0;
}

double ArisFrameHeader::window_start_m() const {
  return sample_start_delay_us * 1e-6 * sound_speed_mps / 2.0;
}

double ArisFrameHeader::sample_length_m() const {
  return sample_period_us * 1e-6 * sound_speed_mps / 2.0;
}

uint64_t ArisFile::FrameOffset(int64_t position) const {
  return static_cast<uint64_t>(kArisFileHeaderBytes) +
         static_cast<uint64_t>(position) * frame_bytes;
}

bool OpenArisFile(const std::string& path, ArisFile* file, std::string* error) {
  std::ifstream stream;
  if (!OpenStream(path, &stream, error)) return false;
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) {
    *error = path + ": cannot read the file size (" + ec.message() + ")";
    return false;
  }
  std::vector<unsigned char> bytes(kArisFileHeaderBytes);
  if (size < static_cast<uint64_t>(kArisFileHeaderBytes) ||
      !ReadAt(stream, 0, bytes.size(), bytes.data())) {
    *error = path + ": file header truncated (" + std::to_string(size) +
             " bytes, the header alone is " +
             std::to_string(kArisFileHeaderBytes) + ")";
    return false;
  }
  const uint32_t signature = U32(bytes.data());
  if (signature != kArisSignature) {
    *error = path + ": file header signature " + Hex(signature) +
             " is not the ARIS signature " + Hex(kArisSignature) +
             " (not an .aris file?)";
    return false;
  }
  if (size <
          static_cast<uint64_t>(kArisFileHeaderBytes) + kArisFrameHeaderBytes ||
      !ReadAt(stream, kArisFileHeaderBytes, bytes.size(), bytes.data())) {
    *error = FramePrefix(path, 0) + "frame header truncated (the file has " +
             std::to_string(size) + " bytes, frame 0 needs at least " +
             std::to_string(kArisFileHeaderBytes + kArisFrameHeaderBytes) + ")";
    return false;
  }
  ArisFile f;
  f.path = path;
  f.file_size_bytes = size;
  if (!DecodeFrameHeader(bytes.data(), path, 0, &f.first_frame, error)) {
    return false;
  }
  f.ping_mode = f.first_frame.ping_mode;
  f.num_beams = f.first_frame.num_beams;
  f.samples_per_beam = static_cast<int>(f.first_frame.samples_per_beam);
  // Both factors are bounded (128 beams, < 2^31 samples): no overflow.
  f.frame_bytes =
      static_cast<uint64_t>(kArisFrameHeaderBytes) +
      static_cast<uint64_t>(f.num_beams) * f.first_frame.samples_per_beam;
  const uint64_t body = size - kArisFileHeaderBytes;
  f.num_frames = static_cast<int64_t>(body / f.frame_bytes);
  f.trailing_bytes = body % f.frame_bytes;
  f.truncated_last_frame = f.trailing_bytes > 0;
  if (f.num_frames == 0) {
    *error = FramePrefix(path, 0) + "frame truncated (" +
             std::to_string(f.num_beams) + " beams × " +
             std::to_string(f.samples_per_beam) + " samples need " +
             std::to_string(f.frame_bytes) + " bytes, the file has " +
             std::to_string(body) + " after its header): no complete frame";
    return false;
  }
  *file = f;
  return true;
}

bool ReadArisFrameHeader(const ArisFile& file, int64_t position,
                         ArisFrameHeader* header, std::string* error) {
  if (position < 0 || position >= file.num_frames) {
    *error = FramePrefix(file.path, position) + "no such frame (the file has " +
             std::to_string(file.num_frames) + " complete frames)";
    return false;
  }
  std::ifstream stream;
  if (!OpenStream(file.path, &stream, error)) return false;
  std::vector<unsigned char> bytes(kArisFrameHeaderBytes);
  if (!ReadAt(stream, file.FrameOffset(position), bytes.size(), bytes.data())) {
    *error = FramePrefix(file.path, position) +
             "frame header truncated (the file shrank while reading?)";
    return false;
  }
  ArisFrameHeader h;
  if (!DecodeFrameHeader(bytes.data(), file.path, position, &h, error)) {
    return false;
  }
  const std::string prefix = FramePrefix(file.path, position);
  if (h.ping_mode != file.ping_mode) {
    *error = prefix + "PingMode " + std::to_string(h.ping_mode) +
             " differs from frame 0's " + std::to_string(file.ping_mode) +
             " (the frame layout must not change within a file)";
    return false;
  }
  if (h.samples_per_beam != static_cast<uint32_t>(file.samples_per_beam)) {
    *error = prefix + "SamplesPerBeam " + std::to_string(h.samples_per_beam) +
             " differs from frame 0's " +
             std::to_string(file.samples_per_beam) +
             " (the frame layout must not change within a file)";
    return false;
  }
  *header = h;
  return true;
}

bool ReadArisFrameImage(const ArisFile& file, int64_t position, Image* image,
                        std::string* error) {
  if (position < 0 || position >= file.num_frames) {
    *error = FramePrefix(file.path, position) + "no such frame (the file has " +
             std::to_string(file.num_frames) + " complete frames)";
    return false;
  }
  std::ifstream stream;
  if (!OpenStream(file.path, &stream, error)) return false;
  const int beams = file.num_beams;
  const int samples = file.samples_per_beam;
  // The size was checked against the file size in OpenArisFile.
  std::vector<unsigned char> bytes(static_cast<size_t>(beams) * samples);
  if (!ReadAt(stream, file.FrameOffset(position) + kArisFrameHeaderBytes,
              bytes.size(), bytes.data())) {
    *error = FramePrefix(file.path, position) +
             "frame data truncated (the file shrank while reading?)";
    return false;
  }
  Image result(samples, beams);
  for (int s = 0; s < samples; ++s) {
    const unsigned char* row = bytes.data() + static_cast<size_t>(s) * beams;
    for (int j = 0; j < beams; ++j) {
      result(s, j) = row[beams - 1 - j] / 255.0f;
    }
  }
  *image = std::move(result);
  return true;
}

}  // namespace fls3d
