#pragma once
/// \file An occupancy grid in the workspace plane (FORMATS.md section 3, `workspace.map`): square cells of
/// side `resolution`, cell (c, j) covering [ox + c s, ox + (c+1) s] x [oy + j s, oy + (j+1) s] (j counted
/// from the bottom row), each free or not. A robot disc at p collides iff its distance to the closed square
/// of a non-free cell is <= its radius.
///
/// Queries are exact and O(1) in the common case: a Euclidean distance transform of the cell centres
/// (Felzenszwalb & Huttenlocher 2012, two 1-D passes of the lower envelope of parabolas) gives, at p's cell,
/// the centre distance D to the nearest non-free cell, and dist(p, any non-free square) >= D - sqrt(2) s
/// (p is within s/sqrt(2) of its cell centre, a square within s/sqrt(2) of its own). Only when that bound
/// does not decide are the few cells near p tested exactly (the ambiguous band, about two cells wide).

#include <lgsst/core/error.hpp>
#include <lgsst/core/geometry.hpp>
#include <lgsst/world/detail/cells.hpp>
#include <lgsst/world/shapes.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace lgsst::world {

class OccupancyGrid {
 public:
  /// `blocked` holds width * height bytes, row j (from the bottom) at [j * width, (j + 1) * width):
  /// non-zero = not free. Throws InvalidArgument for a size mismatch, a resolution that is not finite and
  /// > 0 or a non-finite origin.
  OccupancyGrid(int width, int height, double resolution, Vec2 origin, std::vector<std::uint8_t> blocked)
      : w_(width), h_(height), s_(resolution), o_(std::move(origin)), blocked_(std::move(blocked)) {
    if (w_ < 1 || h_ < 1)
      throw InvalidArgument("occupancy grid: size must be at least 1 x 1, got " + std::to_string(w_) + " x " +
                            std::to_string(h_));
    if (blocked_.size() != static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_))
      throw InvalidArgument("occupancy grid: " + std::to_string(blocked_.size()) + " cells for a " +
                            std::to_string(w_) + " x " + std::to_string(h_) + " grid");
    if (!std::isfinite(s_) || !(s_ > 0.0))
      throw InvalidArgument("occupancy grid: resolution must be finite and > 0");
    if (!std::isfinite(o_.x()) || !std::isfinite(o_.y()))
      throw InvalidArgument("occupancy grid: origin must be finite");
    inv_s_ = 1.0 / s_;
    for (auto& b : blocked_) b = b != 0 ? 1 : 0;
    blocked_count_ = static_cast<std::size_t>(std::count(blocked_.begin(), blocked_.end(), std::uint8_t{1}));
    distance_transform();
  }

  int width() const noexcept { return w_; }
  int height() const noexcept { return h_; }
  double resolution() const noexcept { return s_; }
  const Vec2& origin() const noexcept { return o_; }
  /// Upper corner of the grid's extent.
  Vec2 extent_hi() const noexcept { return Vec2(o_.x() + w_ * s_, o_.y() + h_ * s_); }
  /// Cell (c, j) is not free (j from the bottom row).
  bool blocked(int c, int j) const noexcept { return blocked_[index(c, j)] != 0; }
  std::size_t blocked_count() const noexcept { return blocked_count_; }
  /// The closed square of cell (c, j).
  Box cell_box(int c, int j) const noexcept {
    return Box{Vec2(o_.x() + c * s_, o_.y() + j * s_), Vec2(o_.x() + (c + 1) * s_, o_.y() + (j + 1) * s_)};
  }
  /// Column / row of the cell holding x / y, clamped into the grid.
  int col(double x) const noexcept { return detail::clamp_cell((x - o_.x()) * inv_s_, w_); }
  int row(double y) const noexcept { return detail::clamp_cell((y - o_.y()) * inv_s_, h_); }

  /// A lower bound of the distance from p to every non-free square (kInf when there is none), from the
  /// distance transform: O(1). Exact to within 2.2 cells.
  double lower_bound(const Vec2& p) const noexcept {
    const std::uint32_t e = edt_[index(col(p.x()), row(p.y()))];
    if (e == kNone) return kInf;
    return std::max(0.0, (std::sqrt(static_cast<double>(e)) - kBand) * s_);
  }

  /// Some non-free square lies within distance <= r of p (exact).
  bool hits(const Vec2& p, double r) const noexcept {
    if (!(lower_bound(p) <= r)) return false;  // the common case, and no non-free cell at all
    bool hit = false;
    scan_window(p.x(), p.x(), p.y(), p.y(), r, [&](const Box& b) {
      hit = detail::box_distance_sq(b.min, b.max, p) <= r * r;
      return !hit;
    });
    return hit;
  }

  /// The exact distance from p to the nearest non-free square when it is <= need; otherwise a lower bound
  /// of it that is > need (kInf when the grid has no non-free cell).
  double distance(const Vec2& p, double need) const noexcept {
    const double lb = lower_bound(p);
    if (lb > need) return lb;
    // The nearest square is within D + s / sqrt(2) of p: the window of that radius holds it.
    const std::uint32_t e = edt_[index(col(p.x()), row(p.y()))];
    const double reach = (std::sqrt(static_cast<double>(e)) + 0.7072) * s_;
    double best2 = kInf;
    scan_window(p.x(), p.x(), p.y(), p.y(), reach, [&](const Box& b) {
      best2 = std::min(best2, detail::box_distance_sq(b.min, b.max, p));
      return true;
    });
    return std::sqrt(best2);
  }

  /// Some non-free square s has hit(distance(segment [a, b], s)) true, where hit(d) can only hold for
  /// d <= need. Exact: halves the segment until the distance-transform bound at the midpoint minus the
  /// half-length rules it out, then tests the cells near the short pieces that remain.
  template <class Hit>
  bool segment_hits(const Vec2& a, const Vec2& b, double need, Hit&& hit) const {
    return segment_hits_rec(a, b, need, hit, 0);
  }

 private:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  static constexpr double kBand = 1.4143;  ///< sqrt(2), rounded up

  std::size_t index(int c, int j) const noexcept {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(w_) + static_cast<std::size_t>(c);
  }

  /// Calls f(square) for every non-free cell in the window [x0 - pad, x1 + pad] x [y0 - pad, y1 + pad]
  /// widened by a relative 1e-9 (col() and row() are monotone, so that covers the rounding at cell
  /// edges; a whole cell of margin on every side read 36 cells where 16 hold the answer, and LG-SST-STL
  /// in a 2000 x 2000 map ran 1.3x slower: docs/benchmarks.md); stops when f returns false.
  template <class F>
  void scan_window(double x0, double x1, double y0, double y1, double pad, F&& f) const {
    const double eps = window_margin(std::abs(x0) + std::abs(x1) + std::abs(y0) + std::abs(y1) + s_ + pad);
    const int c0 = col(x0 - pad - eps), c1 = col(x1 + pad + eps);
    const int j0 = row(y0 - pad - eps), j1 = row(y1 + pad + eps);
    for (int j = j0; j <= j1; ++j) {
      const std::uint8_t* line = blocked_.data() + index(0, j);
      for (int c = c0; c <= c1; ++c)
        if (line[c] != 0 && !f(cell_box(c, j))) return;
    }
  }

  template <class Hit>
  bool segment_hits_rec(const Vec2& a, const Vec2& b, double need, Hit& hit, int depth) const {
    const Vec2 m = 0.5 * (a + b);
    const double half = 0.5 * (b - a).norm();
    // Every point of [a, b] is within `half` of m: its distance to any non-free square is >= lb - half.
    if (lower_bound(m) - half * (1.0 + 1e-12) > need) return false;
    if (half > 2.0 * s_ && depth < 60) {
      return segment_hits_rec(a, m, need, hit, depth + 1) || segment_hits_rec(m, b, need, hit, depth + 1);
    }
    bool found = false;
    scan_window(std::min(a.x(), b.x()), std::max(a.x(), b.x()), std::min(a.y(), b.y()),
                std::max(a.y(), b.y()), std::max(need, 0.0), [&](const Box& bx) {
                  found = hit(detail::segment_box_distance(bx.min, bx.max, a, b));
                  return !found;
                });
    return found;
  }

  /// Squared distances in cells from every cell centre to the nearest non-free cell centre (kNone when
  /// there is none): columns, then rows, each the 1-D transform of Felzenszwalb & Huttenlocher.
  void distance_transform() {
    const std::size_t n = blocked_.size();
    edt_.assign(n, kNone);
    if (blocked_count_ == 0) return;
    const double big = 1e20;  // "infinite" in the 1-D passes, far above any squared cell distance
    // The constructor checked w_, h_ >= 1; the bound keeps the compiler's allocation-size analysis quiet.
    const std::size_t len =
        std::min<std::size_t>(static_cast<std::size_t>(std::max(w_, h_)), std::size_t{1} << 30);
    std::vector<double> f(len), d(len), z(len + 1);
    std::vector<int> v(len);
    std::vector<double> grid(n);
    for (int c = 0; c < w_; ++c) {
      for (int j = 0; j < h_; ++j) f[static_cast<std::size_t>(j)] = blocked(c, j) ? 0.0 : big;
      transform_1d(f, h_, d, z, v);
      for (int j = 0; j < h_; ++j) grid[index(c, j)] = d[static_cast<std::size_t>(j)];
    }
    for (int j = 0; j < h_; ++j) {
      for (int c = 0; c < w_; ++c) f[static_cast<std::size_t>(c)] = grid[index(c, j)];
      transform_1d(f, w_, d, z, v);
      for (int c = 0; c < w_; ++c) {
        const double e = d[static_cast<std::size_t>(c)];
        edt_[index(c, j)] = e >= 0.5 * big ? kNone : static_cast<std::uint32_t>(std::lround(e));
      }
    }
  }

  /// d[q] = min_p (f[p] + (q - p)^2) over p in [0, n) (lower envelope of parabolas; exact on integers).
  static void transform_1d(const std::vector<double>& f, int n, std::vector<double>& d,
                           std::vector<double>& z, std::vector<int>& v) {
    auto sq = [](double x) { return x * x; };
    int k = 0;
    v[0] = 0;
    z[0] = -kInf;
    z[1] = kInf;
    auto at = [](const auto& vec, int i) { return vec[static_cast<std::size_t>(i)]; };
    // Intersection of the parabolas rooted at q and p (z[0] = -inf stops the pops at k = 0).
    auto meet = [&](int q, int p) { return ((at(f, q) + sq(q)) - (at(f, p) + sq(p))) / (2.0 * (q - p)); };
    for (int q = 1; q < n; ++q) {
      double s = meet(q, at(v, k));
      while (s <= at(z, k)) {
        --k;
        s = meet(q, at(v, k));
      }
      ++k;
      v[static_cast<std::size_t>(k)] = q;
      z[static_cast<std::size_t>(k)] = s;
      z[static_cast<std::size_t>(k) + 1] = kInf;
    }
    k = 0;
    for (int q = 0; q < n; ++q) {
      while (z[static_cast<std::size_t>(k) + 1] < q) ++k;
      const int p = v[static_cast<std::size_t>(k)];
      d[static_cast<std::size_t>(q)] = sq(q - p) + f[static_cast<std::size_t>(p)];
    }
  }

  int w_ = 0, h_ = 0;
  double s_ = 1.0, inv_s_ = 1.0;
  Vec2 o_ = Vec2::Zero();
  std::vector<std::uint8_t> blocked_;
  std::size_t blocked_count_ = 0;
  std::vector<std::uint32_t> edt_;
};

}  // namespace lgsst::world
