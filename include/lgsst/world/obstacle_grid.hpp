#pragma once
/// \file A uniform grid over the workspace rectangle that lists, per cell, the obstacles whose bounding box
/// (inflated by the robot radius) meets the cell, so that point, segment and clearance queries look only at
/// nearby shapes. The grid is only a filter: every candidate still goes through the same exact test as a
/// linear scan, and the cells visited always include every cell that can hold an obstacle the exact test
/// could answer "hit" for (the cell functions are monotone and shared by insertion and queries; a relative
/// margin absorbs the rounding of a segment's x-range per row), so answers are identical.

#include <lgsst/core/geometry.hpp>
#include <lgsst/world/detail/cells.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace lgsst::world::detail {

class ObstacleGrid {
 public:
  /// Cells over [lo, hi] (nx by ny, at least 1 by 1), chosen for `count` obstacles: about one obstacle
  /// per cell, at most kMaxSide cells per side; fewer than kLinear obstacles get a single cell.
  void reset(const Vec2& lo, const Vec2& hi, std::size_t count) {
    lo_ = lo;
    const Vec2 ext = hi - lo;
    nx_ = ny_ = 1;
    if (count >= kLinear) {
      const double side = std::sqrt(ext.x() * ext.y() / static_cast<double>(count));
      nx_ = static_cast<int>(std::clamp(std::ceil(ext.x() / side), 1.0, static_cast<double>(kMaxSide)));
      ny_ = static_cast<int>(std::clamp(std::ceil(ext.y() / side), 1.0, static_cast<double>(kMaxSide)));
    }
    sx_ = ext.x() / nx_;
    sy_ = ext.y() / ny_;
    inv_sx_ = 1.0 / sx_;
    inv_sy_ = 1.0 / sy_;
    cells_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), {});
  }

  /// Register obstacle `id` in every cell its (inflated) bounding box [ilo, ihi] meets.
  void insert(std::uint32_t id, const Vec2& ilo, const Vec2& ihi) {
    const int c0 = col(ilo.x()), c1 = col(ihi.x());
    const int r0 = row(ilo.y()), r1 = row(ihi.y());
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) cells_[index(c, r)].push_back(id);
  }

  /// Column of x (clamped into the grid). Monotone in x, so a point inside a box maps into the box's cells.
  int col(double x) const noexcept { return detail::clamp_cell((x - lo_.x()) * inv_sx_, nx_); }
  int row(double y) const noexcept { return detail::clamp_cell((y - lo_.y()) * inv_sy_, ny_); }
  int nx() const noexcept { return nx_; }
  int ny() const noexcept { return ny_; }
  double min_side() const noexcept { return std::min(sx_, sy_); }
  std::size_t index(int c, int r) const noexcept {
    return static_cast<std::size_t>(r) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(c);
  }
  const std::vector<std::uint32_t>& cell(int c, int r) const noexcept { return cells_[index(c, r)]; }
  const std::vector<std::uint32_t>& cell_of(const Vec2& p) const noexcept {
    return cell(col(p.x()), row(p.y()));
  }

  /// Calls f(cell) for every cell that can hold an obstacle whose inflated bounding box comes within `pad`
  /// of the segment [a, b] (pad >= 0); f returns false to stop (then so does this, returning false).
  /// Row by row: the segment's x-range over the row widened by one row and `pad` on each side. col() and
  /// row() are monotone and are what insert() used, so a point of the segment inside a box's bounding
  /// box lands in one of the box's cells; `pad` grows by a relative 1e-9 against the rounding of the
  /// x-range's interpolation (a whole cell of margin on every side read 9 cells for a short segment
  /// where 1 to 4 hold the answer: docs/benchmarks.md, "Cells that follow the density").
  template <class F>
  bool visit_segment(const Vec2& a, const Vec2& b, double pad, F&& f) const {
    const double eps = window_margin(a.cwiseAbs().maxCoeff() + b.cwiseAbs().maxCoeff() + sx_ + sy_ + pad);
    const double ylo = std::min(a.y(), b.y()) - pad;
    const double yhi = std::max(a.y(), b.y()) + pad;
    const int r0 = row(ylo - eps);
    const int r1 = row(yhi + eps);
    const double dy = b.y() - a.y();
    for (int r = r0; r <= r1; ++r) {
      // y band of rows r-1..r+1 widened by pad, cut to the segment's own y range.
      const double band_lo = std::max(lo_.y() + (r - 1) * sy_ - pad, ylo + pad);
      const double band_hi = std::min(lo_.y() + (r + 2) * sy_ + pad, yhi - pad);
      double xa = std::min(a.x(), b.x());
      double xb = std::max(a.x(), b.x());
      if (dy != 0.0 && band_lo <= band_hi) {
        const double ta = std::clamp((band_lo - a.y()) / dy, 0.0, 1.0);
        const double tb = std::clamp((band_hi - a.y()) / dy, 0.0, 1.0);
        const double x1 = a.x() + ta * (b.x() - a.x());
        const double x2 = a.x() + tb * (b.x() - a.x());
        xa = std::max(xa, std::min(x1, x2));
        xb = std::min(xb, std::max(x1, x2));
      }
      const int c0 = col(xa - pad - eps);
      const int c1 = col(xb + pad + eps);
      for (int c = c0; c <= c1; ++c)
        if (!f(cells_[index(c, r)])) return false;
    }
    return true;
  }

  /// Calls f(cell) for the cells at Chebyshev ring distance k around p's cell (k = 0: p's own cell).
  /// Returns false when the ring lies wholly outside the grid.
  template <class F>
  bool visit_ring(const Vec2& p, int k, F&& f) const {
    const int pc = col(p.x()), pr = row(p.y());
    if (k == 0) {
      f(cell(pc, pr));
      return true;
    }
    if (pc - k < 0 && pc + k >= nx_ && pr - k < 0 && pr + k >= ny_) return false;
    const int c0 = std::max(0, pc - k), c1 = std::min(nx_ - 1, pc + k);
    for (int r = pr - k; r <= pr + k; r += 2 * k) {  // bottom and top rows of the ring
      if (r < 0 || r >= ny_) continue;
      for (int c = c0; c <= c1; ++c) f(cell(c, r));
    }
    const int r0 = std::max(0, pr - k + 1), r1 = std::min(ny_ - 1, pr + k - 1);
    for (int c = pc - k; c <= pc + k; c += 2 * k) {  // left and right columns without the corners
      if (c < 0 || c >= nx_) continue;
      for (int r = r0; r <= r1; ++r) f(cell(c, r));
    }
    return true;
  }

  static constexpr std::size_t kLinear = 16;  ///< below this many obstacles a single cell (a linear scan)
  static constexpr int kMaxSide = 512;

 private:
  Vec2 lo_ = Vec2::Zero();
  int nx_ = 1, ny_ = 1;
  double sx_ = 1.0, sy_ = 1.0, inv_sx_ = 1.0, inv_sy_ = 1.0;
  std::vector<std::vector<std::uint32_t>> cells_ = std::vector<std::vector<std::uint32_t>>(1);
};

}  // namespace lgsst::world::detail
