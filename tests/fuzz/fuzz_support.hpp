#pragma once
// What the fuzz targets share: a reader that turns the fuzzer's bytes into values, the
// property check that makes a broken promise a crash (libFuzzer saves the input), and a
// scratch file for the loaders that read files. Test code: not real-time safe.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace legd::fuzz {

/// The source tree (for config/legd.yaml and the URDF); LEGD_SOURCE_DIR overrides.
inline std::filesystem::path source_dir() {
  if (const char* dir = std::getenv("LEGD_SOURCE_DIR")) return dir;
  return LEGD_FUZZ_SOURCE_DIR;
}

/// A promise of the code under test does not hold: print it and abort (a crash, so
/// libFuzzer keeps the input; the corpus replay fails).
[[noreturn]] inline void violated(const char* what, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: property violated: %s\n", file, line, what);
  std::abort();
}
#define LEGD_FUZZ_CHECK(cond) \
  ((cond) ? (void)0 : ::legd::fuzz::violated(#cond, __FILE__, __LINE__))

/// Reads values off the front of the input; past its end everything is zero.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  [[nodiscard]] bool empty() const { return pos_ >= size_; }
  [[nodiscard]] std::size_t left() const { return empty() ? 0 : size_ - pos_; }
  std::uint8_t u8() { return empty() ? 0 : data_[pos_++]; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | u8() << 8); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(u16()) | static_cast<std::uint32_t>(u16()) << 16; }
  std::uint64_t u64() { return static_cast<std::uint64_t>(u32()) | static_cast<std::uint64_t>(u32()) << 32; }
  bool flag() { return (u8() & 1U) != 0; }
  /// Any double, NaN and infinities included (raw bits), or, half the time, a small
  /// value in [-range, range] so that valid inputs are reached too.
  double number(double range) {
    const std::uint8_t kind = u8();
    if (kind < 32) {
      const std::uint64_t bits = u64();
      double d;
      std::memcpy(&d, &bits, sizeof d);
      return d;
    }
    return range * (static_cast<double>(u16()) / 32767.5 - 1.0);
  }
  /// Copies up to n bytes into out; @return how many.
  std::size_t copy(std::span<std::uint8_t> out) {
    const std::size_t n = std::min(out.size(), left());
    if (n > 0) std::memcpy(out.data(), data_ + pos_, n);
    pos_ += n;
    return n;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// A directory of this process's own under TMPDIR (or /tmp), made on first use and
/// removed at a normal exit (left behind after a crash, with the input that caused it).
inline const std::filesystem::path& scratch_dir() {
  struct Dir {
    std::filesystem::path path;
    Dir() {
      const char* tmp = std::getenv("TMPDIR");
      std::string pattern = std::string(tmp != nullptr ? tmp : "/tmp") + "/legd-fuzz-XXXXXX";
      if (mkdtemp(pattern.data()) == nullptr) {
        std::perror("legd fuzz: mkdtemp");
        std::abort();
      }
      path = pattern;
    }
    ~Dir() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Dir dir;
  return dir.path;
}

/// Writes `data` to `name` in the scratch directory; @return the file's path.
inline std::filesystem::path write_scratch(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = scratch_dir() / name;
  std::FILE* f = std::fopen(file.c_str(), "wb");
  if (f == nullptr || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror("legd fuzz: writing the scratch file");
    std::abort();
  }
  return file;
}

}  // namespace legd::fuzz
