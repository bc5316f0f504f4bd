// A square grid of modules, 1 = dark. The decoder's only input: testable without images.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace waymark::qr {

class BitMatrix {
 public:
  BitMatrix() = default;
  explicit BitMatrix(int dim) : dim_(dim), bits_(static_cast<size_t>(dim) * dim, 0) {}

  int dim() const { return dim_; }
  /// x = column, y = row, both 0-based from the top-left module.
  bool get(int x, int y) const { return bits_[static_cast<size_t>(y) * dim_ + x] != 0; }
  void set(int x, int y, bool dark) { bits_[static_cast<size_t>(y) * dim_ + x] = dark ? 1 : 0; }
  void flip(int x, int y) { bits_[static_cast<size_t>(y) * dim_ + x] ^= 1; }

  /// The matrix mirrored about its main diagonal (a code seen from behind).
  BitMatrix transposed() const {
    BitMatrix t(dim_);
    for (int y = 0; y < dim_; ++y)
      for (int x = 0; x < dim_; ++x) t.set(y, x, get(x, y));
    return t;
  }

  /// Parses rows of '#'/'X'/'1' (dark) and '.'/' '/'0' (light); used by tests.
  static BitMatrix fromAscii(const std::vector<std::string>& rows) {
    BitMatrix m(static_cast<int>(rows.size()));
    for (int y = 0; y < m.dim(); ++y)
      for (int x = 0; x < m.dim() && x < static_cast<int>(rows[y].size()); ++x) {
        const char c = rows[y][x];
        m.set(x, y, c == '#' || c == 'X' || c == '1');
      }
    return m;
  }

  bool operator==(const BitMatrix& o) const { return dim_ == o.dim_ && bits_ == o.bits_; }

 private:
  int dim_ = 0;
  std::vector<uint8_t> bits_;
};

}  // namespace waymark::qr
