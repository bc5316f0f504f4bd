// Helpers shared by the libFuzzer targets: a byte stream that plays the fuzzer's input to a
// parser in chunks the input itself chooses, and a private scratch file for file readers.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "transport/byte_stream.h"

namespace waymark::fuzz {

/// Reads return the input in chunks of 1–16 bytes (sizes taken from a second stream of the
/// input's own bytes, so the fuzzer explores the splits too), then nothing; writes are kept.
class ScriptedStream : public dev::ByteStream {
 public:
  ScriptedStream(const uint8_t* data, size_t n) : data_(data, data + n) {}
  using ByteStream::write;
  Status write(const uint8_t* d, size_t n) override {
    written.insert(written.end(), d, d + n);
    return Status::ok();
  }
  int read(uint8_t* buf, size_t max, int) override {
    if (pos_ >= data_.size()) return 0;
    const size_t chunk = 1 + data_[(pos_ * 7) % data_.size()] % 16;
    size_t n = std::min({chunk, max, data_.size() - pos_});
    for (size_t i = 0; i < n; ++i) buf[i] = data_[pos_ + i];
    pos_ += n;
    return static_cast<int>(n);
  }
  bool isOpen() const override { return true; }
  void close() override {}
  std::string describe() const override { return "fuzz input"; }
  bool exhausted() const { return pos_ >= data_.size(); }
  std::vector<uint8_t> written;

 private:
  std::vector<uint8_t> data_;
  size_t pos_ = 0;
};

/// A file of this process's own, rewritten with the input for each run.
inline std::string scratchFile(const uint8_t* data, size_t n, const char* suffix) {
  const std::string path = "/tmp/waymark-fuzz-" + std::to_string(::getpid()) + suffix;
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    if (n) std::fwrite(data, 1, n, f);
    std::fclose(f);
  }
  return path;
}

}  // namespace waymark::fuzz
