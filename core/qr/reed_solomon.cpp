#include "qr/reed_solomon.h"

#include <array>
#include <cstddef>

namespace waymark::qr {
namespace {

struct Tables {
  std::array<uint8_t, 512> exp{};
  std::array<int, 256> log{};
  Tables() {
    int x = 1;
    for (int i = 0; i < 255; ++i) {
      exp[i] = static_cast<uint8_t>(x);
      log[x] = i;
      x <<= 1;
      if (x & 0x100) x ^= 0x11D;
    }
    for (int i = 255; i < 512; ++i) exp[i] = exp[i - 255];
    log[0] = 0;
  }
};

const Tables& tables() {
  static const Tables t;
  return t;
}

// Polynomials below are stored lowest degree first.
uint8_t evalLowFirst(const std::vector<uint8_t>& p, uint8_t x) {
  uint8_t y = 0;
  for (size_t i = p.size(); i-- > 0;) y = Gf256::mul(y, x) ^ p[i];
  return y;
}

}  // namespace

uint8_t Gf256::mul(uint8_t a, uint8_t b) {
  if (a == 0 || b == 0) return 0;
  const auto& t = tables();
  return t.exp[t.log[a] + t.log[b]];
}
uint8_t Gf256::div(uint8_t a, uint8_t b) {
  if (a == 0) return 0;
  const auto& t = tables();
  return t.exp[t.log[a] + 255 - t.log[b]];
}
uint8_t Gf256::inv(uint8_t a) {
  return div(1, a);
}
uint8_t Gf256::exp(int power) {
  power %= 255;
  if (power < 0) power += 255;
  return tables().exp[power];
}
int Gf256::log(uint8_t a) {
  return tables().log[a];
}

std::vector<uint8_t> rsEncode(const std::vector<uint8_t>& data, int ec_count) {
  // Generator g(x) = Π (x − α^i), i = 0 … ec_count−1, highest degree first.
  std::vector<uint8_t> gen{1};
  for (int i = 0; i < ec_count; ++i) {
    std::vector<uint8_t> next(gen.size() + 1, 0);
    for (size_t j = 0; j < gen.size(); ++j) {
      next[j] ^= gen[j];
      next[j + 1] ^= Gf256::mul(gen[j], Gf256::exp(i));
    }
    gen = std::move(next);
  }
  // Remainder of data(x)·x^ec_count divided by g(x).
  std::vector<uint8_t> rem(ec_count, 0);
  for (uint8_t d : data) {
    const uint8_t factor = d ^ (rem.empty() ? 0 : rem[0]);
    for (int j = 0; j + 1 < ec_count; ++j) rem[j] = rem[j + 1];
    if (ec_count > 0) rem[ec_count - 1] = 0;
    for (int j = 0; j < ec_count; ++j) rem[j] ^= Gf256::mul(gen[j + 1], factor);
  }
  return rem;
}

RsResult rsDecode(std::vector<uint8_t>& block, int ec_count) {
  RsResult result;
  result.capacity = ec_count / 2;
  const int n = static_cast<int>(block.size());
  if (ec_count <= 0 || n <= ec_count || n > 255) return result;

  // Syndromes S_i = r(α^i); block[0] is the coefficient of x^(n−1). Summed term by term,
  // S_i += r_e·α^(i·e) through the logarithm tables: the syndromes are independent sums, so the
  // processor overlaps them, where Horner's rule would chain every step on the last (most
  // blocks are clean, and this is all their decoding costs).
  const Tables& t = tables();
  std::vector<uint8_t> synd(ec_count, 0);
  for (int k = 0; k < n; ++k) {
    if (block[k] == 0) continue;
    const int e = n - 1 - k;
    int l = t.log[block[k]];
    for (int i = 0; i < ec_count; ++i) {
      synd[i] ^= t.exp[l];
      l += e;
      l -= l >= 255 ? 255 : 0;
    }
  }
  bool clean = true;
  for (uint8_t s : synd) clean = clean && s == 0;
  if (clean) {
    result.ok = true;
    return result;
  }

  // Berlekamp–Massey: error locator Λ(x).
  std::vector<uint8_t> lambda{1}, prev{1};
  int len = 0, shift = 1;
  uint8_t prev_disc = 1;
  for (int r = 0; r < ec_count; ++r) {
    uint8_t d = synd[r];
    for (int i = 1; i <= len && i < static_cast<int>(lambda.size()); ++i)
      d ^= Gf256::mul(lambda[i], synd[r - i]);
    if (d == 0) {
      ++shift;
      continue;
    }
    const uint8_t coef = Gf256::div(d, prev_disc);
    std::vector<uint8_t> next = lambda;
    if (next.size() < prev.size() + shift) next.resize(prev.size() + shift, 0);
    for (size_t i = 0; i < prev.size(); ++i) next[i + shift] ^= Gf256::mul(coef, prev[i]);
    if (2 * len <= r) {
      prev = lambda;
      len = r + 1 - len;
      prev_disc = d;
      shift = 1;
    } else {
      ++shift;
    }
    lambda = std::move(next);
  }
  while (lambda.size() > 1 && lambda.back() == 0) lambda.pop_back();
  const int errors = static_cast<int>(lambda.size()) - 1;
  if (errors != len || errors > result.capacity) return result;

  // Chien search: position p (power of x) is in error when Λ(α^−p) = 0.
  std::vector<int> powers;
  for (int p = 0; p < n; ++p)
    if (evalLowFirst(lambda, Gf256::exp(-p)) == 0) powers.push_back(p);
  if (static_cast<int>(powers.size()) != errors) return result;

  // Forney (first root α^0): e = X · Ω(X^−1) / Λ'(X^−1), Ω = S·Λ mod x^ec_count.
  std::vector<uint8_t> omega(ec_count, 0);
  for (int i = 0; i < ec_count; ++i)
    for (size_t j = 0; j < lambda.size() && j <= static_cast<size_t>(i); ++j)
      omega[i] ^= Gf256::mul(synd[i - j], lambda[j]);
  std::vector<uint8_t> dlambda;
  for (size_t i = 1; i < lambda.size(); ++i) dlambda.push_back((i & 1) ? lambda[i] : 0);

  std::vector<uint8_t> fixed = block;
  for (int p : powers) {
    const uint8_t x = Gf256::exp(p), xinv = Gf256::exp(-p);
    const uint8_t denom = evalLowFirst(dlambda, xinv);
    if (denom == 0) return result;
    const uint8_t mag = Gf256::mul(x, Gf256::div(evalLowFirst(omega, xinv), denom));
    fixed[n - 1 - p] ^= mag;
  }
  block = std::move(fixed);
  result.ok = true;
  result.corrected = errors;
  return result;
}

}  // namespace waymark::qr
