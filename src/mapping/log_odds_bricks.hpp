#pragma once
// A copy of every mapped voxel's log-odds, next to the octree, in bricks of 8x8x8 voxels.
//
// Why: a scan visits ~50 000 voxels along its clearing rays, most of them already clamped
// free. Asking the octree whether a voxel would change costs a 16-level descent; asking a
// brick costs an index (consecutive ray steps stay in one brick). The map writes to the
// octree only the voxels whose value changes, and only when the octree is next read
// (occupancy_map.cpp), so the copy is exact: once those are written, every voxel it holds
// has the octree's value, and every voxel it lacks is unknown there.
//
// Each brick also keeps a bit per voxel saying whether this scan already visited it, so a
// scan updates a voxel at most once without a per-scan set of keys, and one saying whether
// the voxel changed since the octree was last written, so that it is listed for the write
// once however many scans change it.

#include <algorithm>
#include <cmath>
#include <iterator>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

namespace geoflight::mapping::detail {

/// Bit i of v (16 bits) to bit 3i.
constexpr std::uint64_t interleave3(std::uint64_t v) noexcept {
  v = (v | (v << 16)) & 0x0000FF0000FFull;
  v = (v | (v << 8)) & 0x00F00F00F00Full;
  v = (v | (v << 4)) & 0x0C30C30C30C3ull;
  v = (v | (v << 2)) & 0x249249249249ull;
  return v;
}

/// The Morton code of (x, y, z), 16 bits each: x's bits at 3i, y's at 3i + 1, z's at 3i + 2.
constexpr std::uint64_t morton3(std::uint64_t x, std::uint64_t y, std::uint64_t z) noexcept {
  return interleave3(x) | (interleave3(y) << 1) | (interleave3(z) << 2);
}

/// A voxel's index in an 8x8x8 brick (x | y << 3 | z << 6) and its Morton place there, both ways.
struct BrickMortonTables {
  std::uint16_t morton_of_voxel[512] = {};
  std::uint16_t voxel_of_morton[512] = {};
  constexpr BrickMortonTables() {
    for (unsigned c = 0; c < 512; ++c) {
      const auto place = static_cast<std::uint16_t>(morton3(c & 7u, (c >> 3) & 7u, c >> 6));
      morton_of_voxel[c] = place;
      voxel_of_morton[place] = static_cast<std::uint16_t>(c);
    }
  }
};
inline constexpr BrickMortonTables kBrickMorton{};

class LogOddsBricks {
 public:
  static constexpr int kBrickBits = 3;  // 8 voxels a side
  static constexpr int kBrickVoxels = 1 << (3 * kBrickBits);
  static_assert(kBrickVoxels == 512, "kBrickMorton's tables are for 8x8x8 bricks");

  /// Starts a visit (a scan): from now on each voxel's first_visit() is true once.
  void begin_visit() noexcept { ++visit_; }

  /// A voxel a visit may change.
  struct Cell {
    float* log_odds;               ///< its value (NaN: unknown)
    std::uint64_t* clamped_word;   ///< its word of the brick's clamped-free bits
    std::uint64_t bit;             ///< its bit in that word
    std::uint32_t brick, voxel;    ///< where it is, for mark_pending()
    /// Records whether its value now sits at the lower clamp (a miss cannot change it).
    void set_clamped_free(bool clamped) const noexcept { *clamped_word = clamped ? (*clamped_word | bit) : (*clamped_word & ~bit); }
  };

  /// Marks the cell's voxel changed since the pending voxels were last taken.
  void mark_pending(const Cell& c) {
    Marks& m = marks_[c.brick];
    if (!m.has_pending) {
      m.has_pending = true;
      pending_bricks_.push_back(c.brick);
    }
    m.pending[c.voxel >> 6] |= c.bit;
  }
  bool has_pending() const noexcept { return !pending_bricks_.empty(); }

  /// Calls visit(x, y, z, morton, log_odds) for every pending voxel (octomap keys, their
  /// Morton code as occupancy_map.cpp orders them, and the value now), in increasing Morton
  /// code, and unmarks them. Without a sort of the voxels: a voxel's Morton code is its
  /// brick's (the interleaved bits 15..3 of its key) followed by its place in the brick (the
  /// interleaved bits 2..0), so the bricks are sorted and each brick's voxels are taken in
  /// the order of a 512-entry table.
  template <class Visit>
  void take_pending(Visit&& visit) {
    order_scratch_.clear();
    for (std::uint32_t i : pending_bricks_) order_scratch_.push_back({brick_morton_[i], i});
    std::sort(order_scratch_.begin(), order_scratch_.end());
    for (const auto& [brick_morton, i] : order_scratch_) {
      Marks& m = marks_[i];
      // The pending voxels as bits of their Morton place in the brick.
      std::uint64_t by_morton[kBrickVoxels / 64] = {};
      for (int w = 0; w < kBrickVoxels / 64; ++w) {
        for (std::uint64_t bits = m.pending[w]; bits; bits &= bits - 1) {
          const unsigned c = static_cast<unsigned>(64 * w + __builtin_ctzll(bits));
          const unsigned place = kBrickMorton.morton_of_voxel[c];
          by_morton[place >> 6] |= std::uint64_t{1} << (place & 63u);
        }
        m.pending[w] = 0;
      }
      m.has_pending = false;
      const std::uint64_t base = std::uint64_t{brick_morton} << (3 * kBrickBits);
      const std::uint64_t k = brick_coords_[i];
      const std::uint32_t bx = static_cast<std::uint32_t>(k & 0xFFFFu) << kBrickBits;
      const std::uint32_t by = static_cast<std::uint32_t>((k >> 16) & 0xFFFFu) << kBrickBits;
      const std::uint32_t bz = static_cast<std::uint32_t>((k >> 32) & 0xFFFFu) << kBrickBits;
      constexpr std::uint32_t mask = (1u << kBrickBits) - 1u;
      for (int w = 0; w < kBrickVoxels / 64; ++w) {
        for (std::uint64_t bits = by_morton[w]; bits; bits &= bits - 1) {
          const unsigned place = static_cast<unsigned>(64 * w + __builtin_ctzll(bits));
          const unsigned c = kBrickMorton.voxel_of_morton[place];
          visit(bx | (c & mask), by | ((c >> kBrickBits) & mask), bz | (c >> (2 * kBrickBits)), base | place,
                bricks_[i]->log_odds[c]);
        }
      }
    }
    pending_bricks_.clear();
  }

  /// Marks voxel key (x, y, z) (octomap keys, 16 bits each) visited in this visit, creating
  /// it unknown if absent. True, with the voxel in `cell`, on its first visit, unless it is a
  /// miss of a voxel clamped free (nothing to change: its value is not even read).
  bool first_visit(std::uint32_t x, std::uint32_t y, std::uint32_t z, bool hit, Cell& cell) {
    const std::uint64_t b = brick_key(x >> kBrickBits, y >> kBrickBits, z >> kBrickBits);
    if (b != last_key_ || last_ < 0) last_ = brick(b);
    const std::size_t i = static_cast<std::size_t>(last_);
    constexpr std::uint32_t m = (1u << kBrickBits) - 1u;
    const std::uint32_t c = (x & m) | ((y & m) << kBrickBits) | ((z & m) << (2 * kBrickBits));
    Marks& marks = marks_[i];
    if (marks.visit != visit_) {  // the first voxel of this brick this visit: forget the last one's
      marks.visit = visit_;
      for (std::uint64_t& w : marks.visited) w = 0;
    }
    const std::uint64_t bit = std::uint64_t{1} << (c & 63u);
    const std::uint32_t w = c >> 6;
    if (marks.visited[w] & bit) return false;
    marks.visited[w] |= bit;
    if (!hit && (marks.clamped_free[w] & bit)) return false;
    cell = Cell{&bricks_[i]->log_odds[c], &marks.clamped_free[w], bit, static_cast<std::uint32_t>(i), c};
    return true;
  }

  void clear() noexcept {
    bricks_.clear();
    marks_.clear();
    brick_coords_.clear();
    brick_morton_.clear();
    pending_bricks_.clear();
    slots_.clear();
    mask_ = 0;
    last_ = -1;
    last_key_ = kEmpty;
  }

 private:
  struct Brick {
    Brick() { std::fill(std::begin(log_odds), std::end(log_odds), std::numeric_limits<float>::quiet_NaN()); }
    float log_odds[kBrickVoxels];
  };
  // Which voxels of a brick this visit touched, which sit at the lower clamp, and which
  // changed since the octree was last written: 200 bytes a brick, kept apart from the values
  // so that a scan's marks stay in the fast caches and the values of clamped free space (most
  // of what a clearing ray crosses) are never read.
  struct Marks {
    std::uint64_t visited[kBrickVoxels / 64] = {};
    std::uint64_t clamped_free[kBrickVoxels / 64] = {};
    std::uint64_t pending[kBrickVoxels / 64] = {};
    std::uint32_t visit = 0;
    bool has_pending = false;  ///< listed in pending_bricks_
  };
  struct Slot {
    std::uint64_t key = kEmpty;
    std::uint32_t index = 0;
  };
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};


  static std::uint64_t brick_key(std::uint32_t bx, std::uint32_t by, std::uint32_t bz) noexcept {
    return std::uint64_t{bx} | (std::uint64_t{by} << 16) | (std::uint64_t{bz} << 32);
  }
  std::size_t slot_of(std::uint64_t k) const noexcept {
    return static_cast<std::size_t>((k * 0x9E3779B97F4A7C15ull) >> 24) & mask_;
  }
  std::int64_t find(std::uint64_t k) const noexcept {
    if (slots_.empty()) return -1;
    for (std::size_t i = slot_of(k);; i = (i + 1) & mask_) {
      if (slots_[i].key == k) return slots_[i].index;
      if (slots_[i].key == kEmpty) return -1;
    }
  }
  std::int64_t brick(std::uint64_t k) {
    last_key_ = k;
    const std::int64_t found = find(k);
    if (found >= 0) return found;
    if (2 * (bricks_.size() + 1) > slots_.size()) grow();
    std::size_t i = slot_of(k);
    while (slots_[i].key != kEmpty) i = (i + 1) & mask_;
    slots_[i] = Slot{k, static_cast<std::uint32_t>(bricks_.size())};
    bricks_.push_back(std::make_unique<Brick>());
    marks_.emplace_back();
    brick_coords_.push_back(k);
    brick_morton_.push_back(morton3(k & 0xFFFFu, (k >> 16) & 0xFFFFu, (k >> 32) & 0xFFFFu));
    return static_cast<std::int64_t>(bricks_.size() - 1);
  }
  void grow() {
    const std::vector<Slot> old = slots_;
    slots_.assign(std::max<std::size_t>(256, 2 * old.size()), Slot{});
    mask_ = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.key == kEmpty) continue;
      std::size_t i = slot_of(s.key);
      while (slots_[i].key != kEmpty) i = (i + 1) & mask_;
      slots_[i] = s;
    }
  }

  std::vector<std::unique_ptr<Brick>> bricks_;  // stable addresses for the values handed out
  std::vector<Marks> marks_;                    // per brick, contiguous
  std::vector<std::uint64_t> brick_coords_;     // per brick: its brick_key()
  std::vector<std::uint64_t> brick_morton_;     // per brick: the Morton code of its brick coordinates
  std::vector<std::uint32_t> pending_bricks_;   // bricks with a pending voxel, each once
  std::vector<std::pair<std::uint64_t, std::uint32_t>> order_scratch_;
  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::int64_t last_ = -1;
  std::uint64_t last_key_ = kEmpty;
  std::uint32_t visit_ = 0;  // wraps after 4e9 scans (three years at 40 Hz): harmless, marks reset on mismatch
};

}  // namespace geoflight::mapping::detail
