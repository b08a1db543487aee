#include "io/npy_file.h"

#include <cctype>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>

#include "io/atomic_file.h"
#include "io/excerpt.h"

namespace fls3d {
namespace {

// The .npy format (NumPy's format.py): the magic "\x93NUMPY", a major and a
// minor version byte, a little-endian header length (uint16 in version 1,
// uint32 in versions 2 and 3), then an ASCII Python dict literal with keys
// 'descr', 'fortran_order' and 'shape', padded with spaces and ending in
// '\n', so that the data starts at a multiple of 64 bytes.
constexpr char kMagic[] = "\x93NUMPY";
constexpr size_t kMagicSize = 6;
constexpr size_t kAlignment = 64;

// A value of the header's Python literal: str, bool, int or tuple/list.
struct PyValue {
  enum class Kind { kString, kBool, kInt, kNone, kTuple };
  Kind kind = Kind::kNone;
  std::string text;  // kString; the literal as written for all kinds
  bool boolean = false;
  int64_t integer = 0;
  std::vector<PyValue> items;  // kTuple
};

// Recursive-descent parser for the small subset of Python literals that
// NumPy writes (and hand-written headers might use: either quote, trailing
// commas, extra spaces).
class HeaderParser {
 public:
  explicit HeaderParser(const std::string& text) : text_(text) {}

  bool ParseDict(std::map<std::string, PyValue>* dict, std::string* error) {
    SkipSpace();
    if (!Consume('{')) return Fail("expected '{'", error);
    while (true) {
      SkipSpace();
      if (Consume('}')) break;
      PyValue key;
      if (!ParseValue(&key, error)) return false;
      if (key.kind != PyValue::Kind::kString) {
        return Fail("dict key " + Excerpt(key.text) + " is not a string",
                    error);
      }
      SkipSpace();
      if (!Consume(':')) return Fail("expected ':' after a key", error);
      PyValue value;
      if (!ParseValue(&value, error)) return false;
      if (!dict->emplace(key.text, value).second) {
        return Fail("key '" + Excerpt(key.text) + "' appears twice", error);
      }
      SkipSpace();
      if (Consume('}')) break;
      if (!Consume(',')) return Fail("expected ',' or '}'", error);
    }
    SkipSpace();
    if (pos_ != text_.size()) return Fail("text after the dict", error);
    return true;
  }

 private:
  bool ParseValue(PyValue* value, std::string* error) {
    SkipSpace();
    const size_t start = pos_;
    if (pos_ >= text_.size()) return Fail("unexpected end", error);
    const char c = text_[pos_];
    if (c == '\'' || c == '"') {
      ++pos_;
      const size_t end = text_.find(c, pos_);
      if (end == std::string::npos) return Fail("unterminated string", error);
      value->kind = PyValue::Kind::kString;
      value->text = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      return true;
    }
    if (c == '(' || c == '[') {
      const char close = c == '(' ? ')' : ']';
      ++pos_;
      value->kind = PyValue::Kind::kTuple;
      while (true) {
        SkipSpace();
        if (Consume(close)) break;
        PyValue item;
        if (!ParseValue(&item, error)) return false;
        value->items.push_back(item);
        SkipSpace();
        if (Consume(close)) break;
        if (!Consume(',')) {
          return Fail(std::string("expected ',' or '") + close + "'", error);
        }
      }
      value->text = text_.substr(start, pos_ - start);
      return true;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '-') {
      ++pos_;
      while (pos_ < text_.size() &&
             std::isdigit(static_cast<unsigned char>(text_[pos_]))) {
        ++pos_;
      }
      // Python 2 NumPy wrote shapes like (3L, 4L).
      value->text = text_.substr(start, pos_ - start);
      if (pos_ < text_.size() && (text_[pos_] == 'L' || text_[pos_] == 'l')) {
        ++pos_;
      }
      if (value->text == "-") return Fail("bad number", error);
      if (value->text.size() > 18) {
        return Fail("integer " + Excerpt(value->text) + " is too large", error);
      }
      value->kind = PyValue::Kind::kInt;
      value->integer = std::stoll(value->text);
      return true;
    }
    for (const char* word : {"True", "False", "None"}) {
      const size_t n = std::strlen(word);
      if (text_.compare(pos_, n, word) == 0) {
        pos_ += n;
        value->text = word;
        value->kind =
            word[0] == 'N' ? PyValue::Kind::kNone : PyValue::Kind::kBool;
        value->boolean = word[0] == 'T';
        return true;
      }
    }
    return Fail("unexpected character '" + Excerpt(std::string(1, c)) + "'",
                error);
  }

  void SkipSpace() {
    while (pos_ < text_.size() &&
           std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      ++pos_;
    }
  }
  bool Consume(char c) {
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  bool Fail(const std::string& message, std::string* error) const {
    *error = message + " at header offset " + std::to_string(pos_);
    return false;
  }

  const std::string& text_;
  size_t pos_ = 0;
};

uint32_t ReadLittleEndian(const unsigned char* p, int bytes) {
  uint32_t value = 0;
  for (int i = bytes - 1; i >= 0; --i) value = (value << 8) | p[i];
  return value;
}

std::string ShapeText(int64_t rows, int64_t cols) {
  return "(" + std::to_string(rows) + ", " + std::to_string(cols) + ")";
}

}  // namespace

namespace {

// The magic, the version and the header length: `*header` gets the header's
// text and `*data_start` the offset of the array's bytes.
bool ReadNpyPreamble(const std::string& bytes, const std::string& path,
                     std::string* header, size_t* data_start,
                     std::string* error) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < kMagicSize + 2 ||
      bytes.compare(0, kMagicSize, kMagic, kMagicSize) != 0) {
    *error = path + ": not a .npy file (bad magic)";
    return false;
  }
  const int major = data[kMagicSize];
  const int minor = data[kMagicSize + 1];
  if (major < 1 || major > 3) {
    *error = path + ": unsupported .npy version " + std::to_string(major) +
             "." + std::to_string(minor);
    return false;
  }
  const size_t length_bytes = major == 1 ? 2 : 4;
  const size_t header_start = kMagicSize + 2 + length_bytes;
  if (bytes.size() < header_start) {
    *error = path + ": truncated .npy header";
    return false;
  }
  const size_t header_length =
      ReadLittleEndian(data + kMagicSize + 2, static_cast<int>(length_bytes));
  if (bytes.size() < header_start + header_length) {
    *error = path + ": truncated .npy header (" +
             std::to_string(header_length) + " bytes announced, " +
             std::to_string(bytes.size() - header_start) + " present)";
    return false;
  }
  *header = bytes.substr(header_start, header_length);
  *data_start = header_start + header_length;
  return true;
}

// The header dictionary's keys: little-endian float32, C order, a 2-D shape
// small enough that its byte count fits in 64 bits.
bool CheckNpyHeader(std::map<std::string, PyValue>& dict,
                    const std::string& path, int64_t* rows, int64_t* cols,
                    std::string* error) {
  for (const char* key : {"descr", "fortran_order", "shape"}) {
    if (dict.count(key) == 0) {
      *error = path + ": .npy header is missing key '" + key + "'";
      return false;
    }
  }
  const PyValue& descr = dict["descr"];
  if (descr.kind != PyValue::Kind::kString || descr.text != "<f4") {
    const std::string shown = descr.kind == PyValue::Kind::kString
                                  ? "'" + Excerpt(descr.text) + "'"
                                  : Excerpt(descr.text);
    *error = path + ": key 'descr': " + shown +
             " is not '<f4' (little-endian float32)";
    return false;
  }
  const PyValue& fortran_order = dict["fortran_order"];
  if (fortran_order.kind != PyValue::Kind::kBool || fortran_order.boolean) {
    *error = path + ": key 'fortran_order': " + Excerpt(fortran_order.text) +
             ", expected False (C order)";
    return false;
  }
  const PyValue& shape = dict["shape"];
  if (shape.kind != PyValue::Kind::kTuple || shape.items.size() != 2 ||
      shape.items[0].kind != PyValue::Kind::kInt ||
      shape.items[1].kind != PyValue::Kind::kInt) {
    *error = path + ": key 'shape': " + Excerpt(shape.text) +
             " is not 2-D (rows, cols)";
    return false;
  }
  *rows = shape.items[0].integer;
  *cols = shape.items[1].integer;
  const int64_t kMaxSide = std::numeric_limits<int>::max();
  if (*rows < 0 || *cols < 0 || *rows > kMaxSide || *cols > kMaxSide ||
      (*rows > 0 &&
       *cols > (std::numeric_limits<int64_t>::max() / 4) / *rows)) {
    *error =
        path + ": key 'shape': " + Excerpt(shape.text) + " is out of range";
    return false;
  }
  return true;
}

// rows × cols little-endian float32 values from `values`.
Image DecodeFloat32(const unsigned char* values, int rows, int cols) {
  Image result(rows, cols);
  for (size_t i = 0; i < result.size(); ++i) {
    const uint32_t word = ReadLittleEndian(values + 4 * i, 4);
    float value;
    std::memcpy(&value, &word, sizeof(value));
    result.data()[i] = value;
  }
  return result;
}

}  // namespace

bool ReadNpyFloat32(const std::string& path, int expected_rows,
                    int expected_cols, Image* array, std::string* error) {
  std::string bytes;
  if (!ReadFileToString(path, &bytes, error)) return false;
  std::string header;
  size_t data_start = 0;
  if (!ReadNpyPreamble(bytes, path, &header, &data_start, error)) {
    return false;
  }
  std::map<std::string, PyValue> dict;
  std::string parse_error;
  if (!HeaderParser(header).ParseDict(&dict, &parse_error)) {
    *error = path + ": malformed .npy header: " + parse_error;
    return false;
  }
  int64_t rows = 0, cols = 0;
  if (!CheckNpyHeader(dict, path, &rows, &cols, error)) return false;
  if (expected_rows > 0 && expected_cols > 0 &&
      (rows != expected_rows || cols != expected_cols)) {
    *error = path + ": key 'shape': " + ShapeText(rows, cols) + ", expected " +
             ShapeText(expected_rows, expected_cols);
    return false;
  }
  const size_t data_size = static_cast<size_t>(rows * cols * 4);
  const size_t present = bytes.size() - data_start;
  if (present != data_size) {
    *error = path + ": " +
             std::string(present < data_size ? "truncated" : "trailing") +
             " data: " + std::to_string(present) + " bytes, shape " +
             ShapeText(rows, cols) + " needs " + std::to_string(data_size);
    return false;
  }
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  *array = DecodeFloat32(data + data_start, static_cast<int>(rows),
                         static_cast<int>(cols));
  return true;
}

bool WriteNpyFloat32(const std::string& path, const Image& array,
                     std::string* error) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': " +
                       ShapeText(array.rows(), array.cols()) + ", }";
  // Pad with spaces so that magic + version + length + header + '\n' is a
  // multiple of kAlignment.
  const size_t prefix = kMagicSize + 2 + 2;
  const size_t unpadded = prefix + header.size() + 1;
  header.append((kAlignment - unpadded % kAlignment) % kAlignment, ' ');
  header += '\n';
  if (header.size() > std::numeric_limits<uint16_t>::max()) {
    *error = path + ": .npy header too long";
    return false;
  }
  std::string bytes(kMagic, kMagicSize);
  bytes += static_cast<char>(1);  // version 1.0
  bytes += static_cast<char>(0);
  bytes += static_cast<char>(header.size() & 0xff);
  bytes += static_cast<char>((header.size() >> 8) & 0xff);
  bytes += header;
  bytes.reserve(bytes.size() + 4 * array.size());
  for (size_t i = 0; i < array.size(); ++i) {
    uint32_t word;
    std::memcpy(&word, array.data() + i, sizeof(word));
    for (int b = 0; b < 4; ++b) {
      bytes += static_cast<char>((word >> (8 * b)) & 0xff);
    }
  }
  return WriteFileAtomically(path, bytes, error);
}

}  // namespace fls3d
