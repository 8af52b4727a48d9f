#pragma once
/// \file SST's witness set (Li et al. 2016): points of the witness metric, each represented by the
/// best node near it. Witnesses are tagged with a class (layer and task progress, see witness_tag()),
/// and nodes of different classes are never compared.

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

  static constexpr bool kKeyable = spatial::KeyedIndex<Index>;
  /// Mean witnesses per occupied cell above which a keyed index answers with lowest_within().
  static constexpr std::size_t kDenseCell = 8;

  /// A new witness at `at` of class `tag`, represented by `rep`; returns its index.
  std::size_t add(const Point& at, std::uint64_t tag, NodeId rep) {
    const std::size_t id = rep_.size();
    index_.insert(id, at, tag);  // a keyed index: key 0 for every witness (see nearest())
    rep_.push_back(rep);
    tag_.push_back(tag);
    at_.push_back(at);
    return id;
  }

  /// The witness of class `tag` nearest to `q` if it is within `radius`, else -1 (ties to the lower
  /// index). The radius test is on the distance, as in Li et al.
  int nearest(const Point& q, std::uint64_t tag, double radius) const {
    // Candidates are gathered slightly beyond the radius so that the test on sqrt(d2) decides.
    const double reach = radius * (1.0 + 1e-12);
    if constexpr (kKeyable) {
      // Every witness has key 0, so the lowest key within the radius is the nearest witness (ties to
      // the lower index): the grid reads the query's own cell first, a cell farther than the best so
      // far not at all, and a cell's points outward along one coordinate only while they could be
      // nearer (GridIndex::lowest_within). Worth it once the cells are dense (visiting the whole ball
      // read every point of a dense tree's cells); on thin cells visiting the ball costs less
      // (docs/benchmarks.md, "One query for both of SST's questions").
      if (index_.size() > kDenseCell * index_.occupied_cells()) {
        const auto hit = index_.lowest_within(q, reach, tag);
        return hit && std::sqrt(hit->distance2) <= radius ? static_cast<int>(hit->id) : -1;
      }
    }
    int best = -1;
    double best_d2 = kInf;
    index_.visit_within(
        q, reach,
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
  /// The index (for tests: whether a grid's cells are dense, see nearest()).
  const Index& index() const noexcept { return index_; }

 private:
  Index index_;
  std::vector<NodeId> rep_;         // representative node of each witness
  std::vector<std::uint64_t> tag_;  // class of each witness
  std::vector<Point> at_;           // point of each witness
};

}  // namespace lgsst::kinodynamic
