// A byte archive for checkpoints (docs/user-guide.md "Checkpoints and resume"): values are stored as their
// exact bytes (doubles bit for bit, so a resumed run continues bit-identically), tagged by
// section so a mismatch names what was being read, and closed by a checksum so a truncated or
// damaged checkpoint is refused instead of read. The format is this build's own: a checkpoint
// is for resuming with the same executable, not an exchange format.
#pragma once

#include "common/types.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace depostress {

// A checkpoint that cannot be read back. Bad input: the file is the user's.
class ArchiveError : public InputError {
 public:
  using InputError::InputError;
};

// Types stored as their bytes. Trivially copyable types are; Eigen's fixed-size vectors are plain
// arrays of doubles though the type trait says no (they declare their copy operations), and so
// are structs of them without padding: a type opts in by specializing this next to its definition.
template <class T>
struct ArchiveBytewise : std::bool_constant<std::is_trivially_copyable_v<T>> {};
template <>
struct ArchiveBytewise<Vec2> : std::true_type {};
template <>
struct ArchiveBytewise<Vec3> : std::true_type {};
template <>
struct ArchiveBytewise<std::pair<int, int>> : std::true_type {};
static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Vec2) == 2 * sizeof(double));

namespace archive_detail {
// FNV-1a over the bytes: cheap, and any truncation or flipped byte changes it.
inline std::uint64_t fnv1a(const char* data, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 0x100000001b3ULL;
  return h;
}
template <class T>
constexpr bool kBytewise = ArchiveBytewise<T>::value;
}  // namespace archive_detail

class ArchiveWriter {
 public:
  // A named section: the reader checks the name, so a layout change is caught where it happens.
  void section(std::string_view name) { put_string(name); }
  template <class T>
  void put(const T& value) {
    static_assert(archive_detail::kBytewise<T>);
    append(&value, sizeof(T));
  }
  template <class T, class A>
  void put_vector(const std::vector<T, A>& v) {
    static_assert(archive_detail::kBytewise<T>);
    put<std::uint64_t>(v.size());
    append(v.data(), v.size() * sizeof(T));
  }
  template <class T>
  void put_nested(const std::vector<std::vector<T>>& v) {
    put<std::uint64_t>(v.size());
    for (const auto& inner : v) put_vector(inner);
  }
  void put_string(std::string_view s) {
    put<std::uint64_t>(s.size());
    append(s.data(), s.size());
  }
  // The bytes with the checksum appended.
  std::string finish() const {
    std::string out = bytes_;
    const std::uint64_t h = archive_detail::fnv1a(bytes_.data(), bytes_.size());
    out.append(reinterpret_cast<const char*>(&h), sizeof h);
    return out;
  }

 private:
  void append(const void* p, std::size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  std::string bytes_;
};

class ArchiveReader {
 public:
  // `source` names the file in messages. Throws ArchiveError when the checksum does not match.
  ArchiveReader(std::string bytes, std::string source) : source_(std::move(source)) {
    std::uint64_t stored = 0;
    if (bytes.size() < sizeof stored) fail("is truncated (no checksum)");
    std::memcpy(&stored, bytes.data() + bytes.size() - sizeof stored, sizeof stored);
    bytes.resize(bytes.size() - sizeof stored);
    if (archive_detail::fnv1a(bytes.data(), bytes.size()) != stored) fail("is damaged (checksum mismatch)");
    bytes_ = std::move(bytes);
  }
  void section(std::string_view name) {
    const std::string found = get_string();
    if (found != name) fail("holds section '" + found + "' where '" + std::string(name) + "' was expected (written by another version?)");
  }
  template <class T>
  T get() {
    static_assert(archive_detail::kBytewise<T>);
    T value;
    take(&value, sizeof(T));
    return value;
  }
  template <class T>
  void get(T& value) { value = get<T>(); }
  template <class T, class A>
  void get_vector(std::vector<T, A>& v) {
    static_assert(archive_detail::kBytewise<T>);
    const auto n = get<std::uint64_t>();
    if (n > (bytes_.size() - pos_) / (sizeof(T) ? sizeof(T) : 1)) fail("is truncated (an array runs past its end)");
    v.resize(n);
    take(v.data(), n * sizeof(T));
  }
  template <class T>
  void get_nested(std::vector<std::vector<T>>& v) {
    const auto n = get<std::uint64_t>();
    if (n > bytes_.size() - pos_) fail("is truncated (an array runs past its end)");
    v.resize(n);
    for (auto& inner : v) get_vector(inner);
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    if (n > bytes_.size() - pos_) fail("is truncated (a string runs past its end)");
    std::string s(bytes_.data() + pos_, n);
    pos_ += n;
    return s;
  }
  bool at_end() const { return pos_ == bytes_.size(); }
  [[noreturn]] void fail(const std::string& what) const {
    throw ArchiveError("error: " + source_ + ":0: checkpoint: " + what);
  }

 private:
  void take(void* p, std::size_t n) {
    if (n > bytes_.size() - pos_) fail("is truncated");
    if (n) std::memcpy(p, bytes_.data() + pos_, n);
    pos_ += n;
  }
  std::string source_;
  std::string bytes_;
  std::size_t pos_ = 0;
};

}  // namespace depostress
