#pragma once
// Flat binary messages between ranks and in the checkpoint: trivially copyable values and
// float arrays appended back to back. The ranks of one run are the same binary on the same
// kind of machine (docs/cluster.md), so no byte order conversion is done.
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace evoloco {

class ByteWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void put_floats(std::span<const float> v) {
    const auto* p = reinterpret_cast<const char*>(v.data());
    bytes_.insert(bytes_.end(), p, p + v.size_bytes());
  }
  void put_bytes(const std::vector<char>& b) { bytes_.insert(bytes_.end(), b.begin(), b.end()); }
  std::vector<char>& bytes() { return bytes_; }

 private:
  std::vector<char> bytes_;
};

class ByteReader {
 public:
  /// what: named in the error when the bytes run out, e.g. "message from rank 2".
  ByteReader(std::span<const char> bytes, std::string what) : b_(bytes), what_(std::move(what)) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    std::memcpy(&v, take(sizeof(T)), sizeof(T));
    return v;
  }
  void get_floats(std::span<float> out) {
    std::memcpy(out.data(), take(out.size_bytes()), out.size_bytes());
  }
  bool done() const { return pos_ == b_.size(); }
  size_t left() const { return b_.size() - pos_; }

 private:
  const char* take(size_t n) {
    if (b_.size() - pos_ < n) throw std::runtime_error("evolver: " + what_ + " is truncated");
    const char* p = b_.data() + pos_;
    pos_ += n;
    return p;
  }
  std::span<const char> b_;
  size_t pos_ = 0;
  std::string what_;
};

}  // namespace evoloco
