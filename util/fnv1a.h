// 64-bit FNV-1a: the fingerprints fls3d writes to disk (label inputs,
// distill checkpoints) must read the same on every platform and build, which
// std::hash does not promise.
#ifndef FLS3D_UTIL_FNV1A_H_
#define FLS3D_UTIL_FNV1A_H_

#include <cstdint>
#include <cstdio>
#include <string>

namespace fls3d {

class Fnv1a {
 public:
  void Add(const std::string& bytes) {
    for (unsigned char c : bytes) {
      hash_ ^= c;
      hash_ *= 0x100000001b3ULL;
    }
  }
  // A tag and the length first, so that fields cannot run into each other.
  void AddField(const std::string& tag, const std::string& bytes) {
    Add(tag + ":" + std::to_string(bytes.size()) + ":");
    Add(bytes);
  }
  uint64_t value() const { return hash_; }
  // 16 lower-case hex digits.
  std::string Hex() const {
    char text[17];
    std::snprintf(text, sizeof(text), "%016llx",
                  static_cast<unsigned long long>(hash_));
    return text;
  }

 private:
  uint64_t hash_ = 0xcbf29ce484222325ULL;  // the offset basis
};

}  // namespace fls3d

#endif  // FLS3D_UTIL_FNV1A_H_
