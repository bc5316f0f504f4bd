// CDR, the serialization of ROS 2 messages (OMG DDS-XTypes plain CDR, little endian, with the
// 4-byte encapsulation header {0x00, 0x01, 0x00, 0x00}). Primitives are aligned to their size,
// counted from the end of the header; strings are a uint32 length that includes the terminating
// NUL; sequences are a uint32 count followed by their elements; fixed arrays have no count.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace waymark::rec {

class CdrWriter {
 public:
  CdrWriter() : b_{0x00, 0x01, 0x00, 0x00} {}
  void u8(uint8_t v) { b_.push_back(v); }
  void i8(int8_t v) { b_.push_back(static_cast<uint8_t>(v)); }
  void boolean(bool v) { b_.push_back(v ? 1 : 0); }
  void u16(uint16_t v) { prim(&v, 2); }
  void u32(uint32_t v) { prim(&v, 4); }
  void i32(int32_t v) { prim(&v, 4); }
  void u64(uint64_t v) { prim(&v, 8); }
  void f32(float v) { prim(&v, 4); }
  void f64(double v) { prim(&v, 8); }
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size() + 1));
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
  }
  /// A sequence's count; the elements follow.
  void count(size_t n) { u32(static_cast<uint32_t>(n)); }
  void bytes(const uint8_t* p, size_t n) { b_.insert(b_.end(), p, p + n); }
  void f32s(const float* p, size_t n) {
    if (n == 0) return;
    align(4);
    bytes(reinterpret_cast<const uint8_t*>(p), n * 4);  // x86-64 and ARM are little endian
  }
  std::vector<uint8_t>& data() { return b_; }

 private:
  void align(size_t n) {
    while ((b_.size() - 4) % n) b_.push_back(0);
  }
  void prim(const void* v, size_t n) {
    align(n);
    const auto* p = static_cast<const uint8_t*>(v);
    b_.insert(b_.end(), p, p + n);
  }
  std::vector<uint8_t> b_;
};

/// Bounds-checked reading; ok() turns false at the first read past the end, and stays false.
class CdrReader {
 public:
  CdrReader(const uint8_t* p, size_t n) : p_(p), n_(n) {
    // Little-endian plain CDR only (what ROS 2 writes on every common platform).
    ok_ = n >= 4 && p[0] == 0x00 && p[1] == 0x01;
    i_ = 4;
  }
  bool ok() const { return ok_; }
  uint8_t u8() { return get<uint8_t>(); }
  int8_t i8() { return get<int8_t>(); }
  bool boolean() { return get<uint8_t>() != 0; }
  uint16_t u16() { return get<uint16_t>(); }
  uint32_t u32() { return get<uint32_t>(); }
  int32_t i32() { return get<int32_t>(); }
  uint64_t u64() { return get<uint64_t>(); }
  float f32() { return get<float>(); }
  double f64() { return get<double>(); }
  std::string str() {
    const uint32_t len = u32();
    if (!need(len) || len == 0) return {};
    std::string s(reinterpret_cast<const char*>(p_ + i_), len - 1);
    i_ += len;
    return s;
  }
  /// A sequence count, checked against the bytes left for elements of `element_size`.
  size_t count(size_t element_size) {
    const uint32_t c = u32();
    if (ok_ && element_size > 0 && c > (n_ - i_) / element_size) ok_ = false;
    return ok_ ? c : 0;
  }
  const uint8_t* bytes(size_t n) {
    if (!need(n)) return nullptr;
    const uint8_t* q = p_ + i_;
    i_ += n;
    return q;
  }

 private:
  bool need(size_t k) {
    if (!ok_ || i_ > n_ || n_ - i_ < k) ok_ = false;
    return ok_;
  }
  template <class T>
  T get() {
    while (ok_ && (i_ - 4) % sizeof(T)) ++i_;
    T v{};
    if (!need(sizeof(T))) return v;
    std::memcpy(&v, p_ + i_, sizeof(T));
    i_ += sizeof(T);
    return v;
  }
  const uint8_t* p_;
  size_t n_;
  size_t i_ = 0;
  bool ok_ = false;
};

}  // namespace waymark::rec
