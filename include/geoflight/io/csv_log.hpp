#pragma once
// log.csv: one header row with SI units in the column names, then one row per log sample.
// Numbers are written with 10 significant digits by a small formatter of our own: the
// shortest-round-trip std::to_chars cost ~500 instructions a number, a third of a whole
// free_flight run.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace geoflight::io {

/// Writes v with 10 significant digits (trailing zeros dropped), fixed notation for
/// 1e-4 <= |v| < 1e10 and d.ddde+XX otherwise; "nan", "inf", "-inf". Returns the end.
/// `out` must have room for 32 characters: the digits are moved in fixed-size blocks, so
/// bytes past the returned end may be overwritten.
char* format_number(char* out, double v) noexcept;

class CsvLog {
 public:
  explicit CsvLog(std::vector<std::string> columns) : columns_(std::move(columns)) {
    std::string header;
    for (std::size_t i = 0; i < columns_.size(); ++i) header += (i ? "," : "") + columns_[i];
    header += '\n';
    ensure(header.size());
    std::memcpy(buf_.get(), header.data(), header.size());
    size_ = header.size();
  }
  /// Room for `rows` more rows at a typical 14 characters a number (the pages are only
  /// touched when written).
  void reserve_rows(std::size_t rows) { ensure(size_ + rows * columns_.size() * 14); }

  /// Appends one row; `values` must hold one number per column. Formats straight into the
  /// buffer (a number takes at most 32 characters; the buffer is not zero-filled first).
  void row(const double* values, std::size_t n) {
    ensure(size_ + 33 * n + 1);
    char* const begin = buf_.get() + size_;
    char* p = begin;
    for (std::size_t i = 0; i < n; ++i) {
      if (i) *p++ = ',';
      p = format_number(p, values[i]);
    }
    *p++ = '\n';
    size_ += static_cast<std::size_t>(p - begin);
    ++rows_;
  }

  const std::vector<std::string>& columns() const noexcept { return columns_; }
  /// The whole file: header and rows.
  std::string_view text() const noexcept { return {buf_.get(), size_}; }
  std::size_t rows() const noexcept { return rows_; }

 private:
  /// Capacity for `need` characters, growing geometrically; new storage is left uninitialised.
  void ensure(std::size_t need) {
    if (need <= capacity_) return;
    std::size_t cap = std::max(need, 2 * capacity_);
    Buffer grown = allocate(cap);
    prefault(grown.get() + size_, cap - size_);
    if (size_) std::memcpy(grown.get(), buf_.get(), size_);
    buf_ = std::move(grown);
    capacity_ = cap;
  }

  struct Free {
    void operator()(char* p) const noexcept { std::free(p); }
  };
  using Buffer = std::unique_ptr<char, Free>;
  /// At least `cap` bytes (cap is rounded up to what was allocated). From 1 MiB on, in whole
  /// 2 MiB transparent huge pages where the kernel offers them: one fault maps 512 pages
  /// (0.25 ms against 0.75 ms to map a 100 Hz log of free_flight, 1.4 MB, on this VM).
  static Buffer allocate(std::size_t& cap) {
    void* p = nullptr;
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    constexpr std::size_t kHuge = std::size_t{2} << 20;
    if (cap >= kHuge / 2) {
      cap = (cap + kHuge - 1) & ~(kHuge - 1);
      p = std::aligned_alloc(kHuge, cap);
      if (p) (void)madvise(p, cap, MADV_HUGEPAGE);
    }
#endif
    if (!p) p = std::malloc(cap);
    if (!p) throw std::bad_alloc();
    return Buffer(static_cast<char*>(p));
  }

  /// Maps the pages in one call rather than one page fault per 4 KiB as the rows arrive
  /// (300 faults, about 0.1 ms, in a 25 s flight logged at 100 Hz). Best effort: Linux 5.14+.
  static void prefault(char* p, std::size_t n) noexcept {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
    const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
    const std::uintptr_t a = (reinterpret_cast<std::uintptr_t>(p) + page - 1) & ~(page - 1);
    const std::uintptr_t b = (reinterpret_cast<std::uintptr_t>(p) + n) & ~(page - 1);
    if (b > a) (void)madvise(reinterpret_cast<void*>(a), b - a, MADV_POPULATE_WRITE);
#else
    (void)p;
    (void)n;
#endif
  }

  std::vector<std::string> columns_;
  Buffer buf_;
  std::size_t size_ = 0, capacity_ = 0;
  std::size_t rows_ = 0;
};

namespace detail {
struct Pow10 {
  std::array<double, 660> table{};  // 10^k for k in [-330, 329]
  Pow10() {
    for (int k = -330; k < 330; ++k) table[k + 330] = std::pow(10.0, k);
  }
  double operator()(int k) const noexcept { return table[std::clamp(k, -330, 329) + 330]; }
};
inline const Pow10& pow10() {
  static const Pow10 p;
  return p;
}
/// The five decimal digits of n < 100000.
inline void write5(char* out, std::uint32_t n) noexcept {
  static constexpr char kPairs[] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  const std::uint32_t top = n / 10000, rest = n - top * 10000;
  const std::uint32_t a = rest / 100, b = rest - a * 100;
  out[0] = static_cast<char>('0' + top);
  std::memcpy(out + 1, kPairs + 2 * a, 2);
  std::memcpy(out + 3, kPairs + 2 * b, 2);
}
}  // namespace detail

inline char* format_number(char* p, double v) noexcept {
  if (std::isnan(v)) {
    *p++ = 'n', *p++ = 'a', *p++ = 'n';
    return p;
  }
  if (v < 0.0) *p++ = '-', v = -v;
  if (std::isinf(v)) {
    *p++ = 'i', *p++ = 'n', *p++ = 'f';
    return p;
  }
  if (v == 0.0) {
    *p++ = '0';
    return p;
  }
  if (v < 1e-280 || v > 1e280) return p + std::snprintf(p, 24, "%.9e", v);  // beyond the table
  constexpr int kDigits = 10;
  constexpr std::uint64_t kLow = 1000000000ULL, kHigh = 10000000000ULL;  // 10^(kDigits-1), 10^kDigits
  const detail::Pow10& pw = detail::pow10();
  // Decimal exponent from the binary one (log10(2) ~ 78913 / 2^18), corrected by one compare.
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  const int e2 = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
  int e = (e2 * 78913) >> 18;
  std::uint64_t m = static_cast<std::uint64_t>(v * pw(kDigits - 1 - e) + 0.5);
  if (m >= kHigh) m = static_cast<std::uint64_t>(v * pw(kDigits - 2 - e) + 0.5), ++e;
  if (m < kLow) m = static_cast<std::uint64_t>(v * pw(kDigits - e) + 0.5), --e;
  if (m >= kHigh) m /= 10, ++e;  // rounding carried into an eleventh digit
  // Ten digits as two 32-bit halves of five (cheaper than 64-bit division), padded with '0'
  // so that the copies below can move fixed 16-byte blocks.
  char digits[32];
  std::memset(digits, '0', sizeof digits);
  const auto hi = static_cast<std::uint32_t>(m / 100000);
  const auto lo = static_cast<std::uint32_t>(m - std::uint64_t{hi} * 100000);
  detail::write5(digits, hi);
  detail::write5(digits + 5, lo);
  // Significant digits: 10 less the trailing zeros, from divisibility tests on the halves
  // (hi >= 10000 is never 0) rather than a loop whose exit is mispredicted (-9 % a number).
  const auto zeros4 = [](std::uint32_t n) {
    return int(n % 10 == 0) + int(n % 100 == 0) + int(n % 1000 == 0) + int(n % 10000 == 0);
  };
  const int nd = kDigits - (lo ? zeros4(lo) : 5 + zeros4(hi));
  if (e >= -4 && e < kDigits) {
    if (e < 0) {
      std::memcpy(p, "0.000000", 8);  // "0." and -e-1 zeros
      p += 1 - e;
      std::memcpy(p, digits, 16);
      return p + nd;
    }
    std::memcpy(p, digits, 16);
    p += e + 1;
    if (nd > e + 1) {
      *p++ = '.';
      std::memcpy(p, digits + e + 1, 16);
      p += nd - e - 1;
    }
    return p;
  }
  *p++ = digits[0];
  if (nd > 1) {
    *p++ = '.';
    std::memcpy(p, digits + 1, 16);
    p += nd - 1;
  }
  *p++ = 'e';
  if (e < 0) *p++ = '-', e = -e;
  else *p++ = '+';
  if (e >= 100) *p++ = static_cast<char>('0' + e / 100);
  *p++ = static_cast<char>('0' + (e / 10) % 10);
  *p++ = static_cast<char>('0' + e % 10);
  return p;
}

}  // namespace geoflight::io
