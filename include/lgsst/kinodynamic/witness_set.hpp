#pragma once
/// \file SST's witness set (Li et al. 2016): points of the witness metric, each represented by the
/// best node near it. Witnesses are tagged with a class (layer and task progress, see witness_tag()),
/// and nodes of different classes are never compared.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "lgsst/core/geometry.hpp"
#include "lgsst/kinodynamic/node_store.hpp"
#include "lgsst/spatial/tagged_index.hpp"

namespace lgsst::kinodynamic {

/// The witness class: nodes of different layers or task progress are never compared.
constexpr std::uint64_t witness_tag(int layer, std::uint32_t progress) noexcept {
  return (static_cast<std::uint64_t>(progress) << 32) | static_cast<std::uint32_t>(layer);
}

/// A witness set over the tagged index `Index` of points of dimension `Dim`.
template <class Index, int Dim>
class WitnessSet {
 public:
  using Point = std::array<double, Dim>;

  /// `args` construct the index.
  template <class... Args>
  explicit WitnessSet(Args&&... args) : index_(std::forward<Args>(args)...) {}

  /// With a keyed index (the grid), a large set whose query radius is small against the spread of
  /// coordinate kKeyCoord is keyed by it: LayeredSst's grid cuts x, y and time, and this coordinate
  /// (the heading's first chord, or the first velocity) then lets a query read of each cell only the
  /// points within the radius along it. Most points of a dense tree's cell lie at other headings
  /// (small-radii exp. 2, 120 s: 1.05x-1.08x over the run, 1.15x-1.2x at 3-5 x 10^5 nodes). Small sets
  /// and the paper's radii (2 x 0.3 against chords in [-0.3, 0.3]) are not keyed: keyed insertion
  /// shifts the cell's later points and a query pays a binary search per cell, 3-6% on experiments 2
  /// and 3 (docs/benchmarks.md, "The tree to 10^6 nodes, again").
  static constexpr int kKeyCoord = Dim >= 4 ? 2 : 0;
  static constexpr bool kKeyable = spatial::KeyedIndex<Index>;
  static constexpr std::size_t kKeyAfter = 20000;  ///< witnesses before keying is considered

  /// The radius of the coming queries (LayeredSst: the pruning radius, set again when SST* shrinks it),
  /// which decides whether keying pays.
  void set_query_radius(double r) noexcept { radius_ = r; }
  /// True once the set is keyed (it stays keyed).
  bool keyed() const noexcept { return keyed_; }

  /// A new witness at `at` of class `tag`, represented by `rep`; returns its index.
  std::size_t add(const Point& at, std::uint64_t tag, NodeId rep) {
    const std::size_t id = rep_.size();
    if constexpr (kKeyable) {
      key_lo_ = std::min(key_lo_, at[kKeyCoord]);
      key_hi_ = std::max(key_hi_, at[kKeyCoord]);
      index_.insert(id, at, tag, keyed_ ? at[kKeyCoord] : 0.0);
    } else {
      index_.insert(id, at, tag);
    }
    rep_.push_back(rep);
    tag_.push_back(tag);
    at_.push_back(at);
    if constexpr (kKeyable)
      if (!keyed_ && rep_.size() >= kKeyAfter && cuts(2 * radius_)) rekey();
    return id;
  }

  /// The witness of class `tag` nearest to `q` if it is within `radius`, else -1 (ties to the lower
  /// index). The radius test is on the distance, as in Li et al.
  int nearest(const Point& q, std::uint64_t tag, double radius) const {
    if constexpr (kKeyable)
      if (keyed_) return nearest_keyed(q, tag, radius);
    int best = -1;
    double best_d2 = kInf;
    // Candidates are gathered slightly beyond the radius so that the test below, on sqrt(d2), decides.
    index_.visit_within(
        q, radius * (1.0 + 1e-12),
        [&](std::size_t id, double d2) {
          if (d2 < best_d2 || (d2 == best_d2 && static_cast<int>(id) < best)) {
            best = static_cast<int>(id);
            best_d2 = d2;
          }
        },
        tag);
    return best >= 0 && std::sqrt(best_d2) <= radius ? best : -1;
  }

  NodeId representative(std::size_t w) const noexcept { return rep_[w]; }
  void represent(std::size_t w, NodeId rep) noexcept { rep_[w] = rep; }
  std::uint64_t tag(std::size_t w) const noexcept { return tag_[w]; }
  const Point& point(std::size_t w) const noexcept { return at_[w]; }
  std::size_t size() const noexcept { return rep_.size(); }

 private:
  Index index_;
  std::vector<NodeId> rep_;                // representative node of each witness
  std::vector<std::uint64_t> tag_;         // class of each witness
  std::vector<Point> at_;                  // point of each witness
  double radius_ = kInf;                   // set_query_radius()
  double key_lo_ = kInf, key_hi_ = -kInf;  // the range of coordinate kKeyCoord over the witnesses
  bool keyed_ = false;

  /// A key range of this width leaves out at least half of the keys' spread.
  bool cuts(double width) const noexcept { return width < 0.5 * (key_hi_ - key_lo_); }

  /// nearest() once keyed, apart so that the unkeyed query stays as it was (one function with both
  /// paths cost the paper's experiment 2 4% per iteration, keyed or not). A point farther than r along
  /// one coordinate is farther than r, so the key range loses nothing (widened by a relative 1e-12
  /// against the rounding of q +- r); worth its binary search per cell only where it cuts.
  [[gnu::noinline]] int nearest_keyed(const Point& q, std::uint64_t tag, double radius) const {
    int best = -1;
    double best_d2 = kInf;
    const double r = radius * (1.0 + 1e-12);
    auto keep = [&](std::size_t id, double d2) {
      if (d2 < best_d2 || (d2 == best_d2 && static_cast<int>(id) < best)) {
        best = static_cast<int>(id);
        best_d2 = d2;
      }
    };
    const double pad = r + (std::abs(q[kKeyCoord]) + r) * 1e-12;
    if (cuts(2 * pad))
      index_.visit_within_keys(q, r, q[kKeyCoord] - pad, q[kKeyCoord] + pad, keep, tag);
    else
      index_.visit_within(q, r, keep, tag);
    return best >= 0 && std::sqrt(best_d2) <= radius ? best : -1;
  }

  /// Every witness again, keyed by its coordinate kKeyCoord (once: O(n) insertions).
  void rekey() {
    if constexpr (kKeyable) {
      index_.clear();
      for (std::size_t i = 0; i < rep_.size(); ++i) index_.insert(i, at_[i], tag_[i], at_[i][kKeyCoord]);
      keyed_ = true;
    }
  }
};

}  // namespace lgsst::kinodynamic
