#pragma once
/// \file The neighbour-index concept of the SST tree and its k-d tree model.
///
/// `LayeredSst` keeps two indexes (active nodes for best-near, witnesses for pruning) and needs
/// from each: insert/remove under caller ids with an exact-match tag, a radius visit and a nearest
/// query among the points of one tag. `GridIndex` (the default, fastest for SST's fixed radii) and
/// `TaggedKdTree` (one nanoflann k-d tree per tag) both model it; the tests run the planner with
/// both and require the same tree, decision by decision.

#include <lgsst/core/error.hpp>
#include <lgsst/spatial/grid_index.hpp>
#include <lgsst/spatial/id_map.hpp>
#include <lgsst/spatial/kdtree.hpp>

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace lgsst::spatial {

/// What the SST tree asks of a neighbour index over points of type I::Point (std::array<double, N>).
template <class I>
concept TaggedIndex = requires(I& i, const I& ci, std::size_t id, const typename I::Point& p,
                               std::uint64_t tag, double r, std::array<int, 3> dims) {
  I(r, dims);     // (cell size hint, coordinates the cells are cut along); a k-d tree ignores both
  I(r, dims, r);  // ... and the finest cell size the cells may shrink to as the points grow dense
  i.insert(id, p, tag);
  i.remove(id);
  { ci.size() } -> std::convertible_to<std::size_t>;
  ci.visit_within(
      p, r, [](std::size_t, double) {}, tag);
  { ci.nearest(p, tag)->id } -> std::convertible_to<std::size_t>;
  { ci.nearest(p, tag)->distance } -> std::convertible_to<double>;
};

/// A TaggedIndex whose points also carry a key fixed at insertion, with SST's best-near as a query:
/// the point with the lowest key within a radius (ties to the nearest, then the lower id). LayeredSst
/// uses it when its selection index models it (the grid), else it visits the radius itself: the
/// same answer.
template <class I>
concept KeyedIndex = TaggedIndex<I> &&
    requires(I& i, const I& ci, std::size_t id, const typename I::Point& p, std::uint64_t tag, double r) {
  i.insert(id, p, tag, r);
  { ci.lowest_within(p, r, tag)->id } -> std::convertible_to<std::size_t>;
  { ci.lowest_within(p, r, tag)->key } -> std::convertible_to<double>;
  { ci.lowest_within(p, r, tag)->distance2 } -> std::convertible_to<double>;
};

/// KdTree<Dim> per tag: the TaggedIndex built on nanoflann. Ids may not be reused after removal
/// (as in KdTree).
template <int Dim>
class TaggedKdTree {
 public:
  using Point = typename KdTree<Dim>::Point;
  using Hit = typename KdTree<Dim>::Hit;

  /// The arguments are the grid's tuning and are ignored.
  TaggedKdTree(double /*cell*/ = 0.0, std::array<int, 3> /*dims*/ = {}, double /*finest*/ = 0.0) {}

  void insert(std::size_t id, const Point& p, std::uint64_t tag = 0) {
    const auto [it, fresh] = ordinal_.try_emplace(tag, static_cast<std::uint32_t>(trees_.size()));
    if (fresh) trees_.emplace_back();
    if (!tag_of_.try_emplace(id, it->second).second)
      throw InvalidArgument("TaggedKdTree::insert: id " + std::to_string(id) + " is already in the index");
    try {
      trees_[it->second].insert(id, p);
    } catch (...) {
      tag_of_.erase(id);
      throw;
    }
    ++size_;
  }

  void remove(std::size_t id) {
    const std::uint32_t* t = tag_of_.find(id);
    if (t == nullptr)
      throw InvalidArgument("TaggedKdTree::remove: id " + std::to_string(id) + " is not in the index");
    trees_[*t].remove(id);
    tag_of_.erase(id);
    --size_;
  }

  std::size_t size() const noexcept { return size_; }

  template <class Visitor>
  void visit_within(const Point& q, double r, Visitor&& visit, std::uint64_t tag = 0) const {
    if (const KdTree<Dim>* t = tree(tag)) t->visit_within(q, r, visit);
  }

  std::optional<Hit> nearest(const Point& q, std::uint64_t tag = 0) const {
    const KdTree<Dim>* t = tree(tag);
    return t != nullptr ? t->nearest(q) : std::nullopt;
  }

 private:
  const KdTree<Dim>* tree(std::uint64_t tag) const {
    const auto it = ordinal_.find(tag);
    return it == ordinal_.end() ? nullptr : &trees_[it->second];
  }

  std::vector<KdTree<Dim>> trees_;
  std::unordered_map<std::uint64_t, std::uint32_t> ordinal_;  // tag -> tree
  detail::IdMap tag_of_;                                      // id -> tree
  std::size_t size_ = 0;
};

/// LayeredSst's choice of index, per point dimension: the grid (default) or the k-d trees.
struct UseGrid {
  template <int Dim>
  using type = GridIndex<Dim>;
};
/// See UseGrid.
struct UseKdTree {
  template <int Dim>
  using type = TaggedKdTree<Dim>;
};

static_assert(KeyedIndex<GridIndex<5>>);
static_assert(TaggedIndex<TaggedKdTree<5>>);

}  // namespace lgsst::spatial
