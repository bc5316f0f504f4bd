#include "qr/codewords.h"

#include <algorithm>
#include <array>
#include <mutex>

#include "qr/reed_solomon.h"

namespace waymark::qr {
namespace {

// Module positions of the format bits, bit 14 first. Copy 1 runs along row 8 then up column 8
// beside the top-left finder; copy 2 runs up column 8 at the bottom-left, then along row 8 at the
// top-right (§7.9.1, Figure 25).
struct Pos {
  int x, y;
};

std::vector<Pos> formatPositions1() {
  std::vector<Pos> p;
  for (int x = 0; x <= 5; ++x) p.push_back({x, 8});
  p.push_back({7, 8});
  p.push_back({8, 8});
  p.push_back({8, 7});
  for (int y = 5; y >= 0; --y) p.push_back({8, y});
  return p;
}

std::vector<Pos> formatPositions2(int dim) {
  std::vector<Pos> p;
  for (int y = dim - 1; y >= dim - 7; --y) p.push_back({8, y});
  for (int x = dim - 8; x < dim; ++x) p.push_back({x, 8});
  return p;
}

// Version bits, bit 17 first: the top-right 6×3 block read by rows from the bottom, each row from
// its right end; the bottom-left copy is the transpose.
std::vector<Pos> versionPositions1(int dim) {
  std::vector<Pos> p;
  for (int y = 5; y >= 0; --y)
    for (int x = dim - 9; x >= dim - 11; --x) p.push_back({x, y});
  return p;
}

int readBits(const BitMatrix& m, const std::vector<Pos>& pos) {
  int v = 0;
  for (const Pos& p : pos) v = (v << 1) | (m.get(p.x, p.y) ? 1 : 0);
  return v;
}

void writeBits(BitMatrix& m, const std::vector<Pos>& pos, int word) {
  const int n = static_cast<int>(pos.size());
  for (int i = 0; i < n; ++i) m.set(pos[i].x, pos[i].y, (word >> (n - 1 - i)) & 1);
}

}  // namespace

void readFormatCopies(const BitMatrix& m, int& copy1, int& copy2) {
  copy1 = readBits(m, formatPositions1());
  copy2 = readBits(m, formatPositions2(m.dim()));
}

void writeFormatBits(BitMatrix& m, int word) {
  writeBits(m, formatPositions1(), word);
  writeBits(m, formatPositions2(m.dim()), word);
  m.set(8, m.dim() - 8, true);
}

void readVersionCopies(const BitMatrix& m, int& copy1, int& copy2) {
  const std::vector<Pos> p1 = versionPositions1(m.dim());
  std::vector<Pos> p2;
  for (const Pos& p : p1) p2.push_back({p.y, p.x});
  copy1 = readBits(m, p1);
  copy2 = readBits(m, p2);
}

void writeVersionBits(BitMatrix& m, int word) {
  const std::vector<Pos> p1 = versionPositions1(m.dim());
  std::vector<Pos> p2;
  for (const Pos& p : p1) p2.push_back({p.y, p.x});
  writeBits(m, p1, word);
  writeBits(m, p2, word);
}

namespace {

// The data modules of one version in placement order, each with its bit under all eight masks
// (bit k = mask k's), made once per version: extraction then reads the matrix in one pass.
struct Placement {
  std::vector<uint8_t> x, y;  // dim <= 177
  std::vector<uint8_t> masks;
};

const Placement& placement(int version) {
  static std::array<Placement, kMaxVersion + 1> table;
  static std::array<std::once_flag, kMaxVersion + 1> made;
  std::call_once(made[version], [version] {
    Placement& p = table[version];
    const BitMatrix fmap = functionPatternMap(version);
    forEachDataModule(fmap, [&](int x, int y) {
      p.x.push_back(static_cast<uint8_t>(x));
      p.y.push_back(static_cast<uint8_t>(y));
      uint8_t bits = 0;
      for (int k = 0; k < 8; ++k) bits |= static_cast<uint8_t>(maskBit(k, y, x) << k);
      p.masks.push_back(bits);
    });
  });
  return table[version];
}

}  // namespace

std::vector<uint8_t> extractCodewords(const BitMatrix& m, int version, int mask) {
  if (version < kMinVersion || version > kMaxVersion || m.dim() != dimensionForVersion(version) ||
      mask < 0 || mask > 7)
    return {};
  const Placement& pl = placement(version);
  const int total = totalCodewords(version);
  std::vector<uint8_t> cw(total);
  for (int c = 0; c < total; ++c) {
    int acc = 0;
    for (int b = 0; b < 8; ++b) {
      const size_t i = static_cast<size_t>(c) * 8 + b;
      acc = (acc << 1) | (m.get(pl.x[i], pl.y[i]) ^ ((pl.masks[i] >> mask) & 1));
    }
    cw[c] = static_cast<uint8_t>(acc);
  }
  return cw;
}

void placeCodewords(BitMatrix& m, int version, int mask, const std::vector<uint8_t>& cw) {
  if (version < kMinVersion || version > kMaxVersion || m.dim() != dimensionForVersion(version) ||
      mask < 0 || mask > 7)
    return;
  const Placement& pl = placement(version);
  const size_t nbits = std::min(cw.size() * 8, pl.x.size());  // remainder bits stay as they are
  for (size_t i = 0; i < nbits; ++i) {
    const bool bit = (cw[i / 8] >> (7 - i % 8)) & 1;
    m.set(pl.x[i], pl.y[i], bit != (((pl.masks[i] >> mask) & 1) != 0));
  }
}

Status correctCodewords(const std::vector<uint8_t>& codewords, int version, EcLevel level,
                        CorrectedData& out) {
  const EcBlocks eb = ecBlocks(version, level);
  const int nblocks = eb.totalBlocks();
  if (nblocks == 0 || static_cast<int>(codewords.size()) != totalCodewords(version))
    return {StatusCode::kInvalidArgument, "codeword count does not match the version", "qr"};
  const int ec = eb.ec_codewords_per_block;

  // §7.6: data codewords are interleaved block by block (short blocks first), then the EC
  // codewords. Remember each block byte's position in the stream.
  std::vector<std::vector<uint8_t>> blocks(nblocks);
  std::vector<std::vector<int>> where(nblocks);
  std::vector<int> data_len(nblocks);
  for (int b = 0; b < nblocks; ++b)
    data_len[b] =
        b < eb.groups[0].count ? eb.groups[0].data_codewords : eb.groups[1].data_codewords;
  const int max_data = *std::max_element(data_len.begin(), data_len.end());
  int k = 0;
  for (int i = 0; i < max_data; ++i)
    for (int b = 0; b < nblocks; ++b)
      if (i < data_len[b]) {
        blocks[b].push_back(codewords[k]);
        where[b].push_back(k++);
      }
  for (int i = 0; i < ec; ++i)
    for (int b = 0; b < nblocks; ++b) {
      blocks[b].push_back(codewords[k]);
      where[b].push_back(k++);
    }

  out = {};
  out.min_margin = ec / 2;
  out.stream = codewords;
  for (int b = 0; b < nblocks; ++b) {
    const std::vector<uint8_t> before = blocks[b];
    const RsResult r = rsDecode(blocks[b], ec);
    if (!r.ok)
      return {StatusCode::kCorrupt,
              "Reed-Solomon block " + std::to_string(b + 1) + " of " + std::to_string(nblocks) +
                  " has more errors than it can correct",
              "qr"};
    out.corrected += r.corrected;
    out.corrected_per_block.push_back(r.corrected);
    out.min_margin = std::min(out.min_margin, r.capacity - r.corrected);
    for (size_t i = 0; i < before.size(); ++i) {
      if (before[i] != blocks[b][i]) out.corrected_positions.push_back(where[b][i]);
      out.stream[where[b][i]] = blocks[b][i];
    }
    out.data.insert(out.data.end(), blocks[b].begin(), blocks[b].begin() + data_len[b]);
  }
  std::sort(out.corrected_positions.begin(), out.corrected_positions.end());
  return Status::ok();
}

}  // namespace waymark::qr
