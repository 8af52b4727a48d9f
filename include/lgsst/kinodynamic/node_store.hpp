#pragma once
/// \file The SST tree's nodes as a structure of arrays behind a `NodeId`: ids are indices, handed out
/// once and never reused; a deleted node keeps its slot (alive = false) so that ids stay stable.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "lgsst/dynamics/concepts.hpp"

namespace lgsst::kinodynamic {

/// A node of the tree (an index into the NodeStore's arrays).
enum class NodeId : std::int32_t {};
inline constexpr NodeId kNoNode{-1};
inline constexpr NodeId kRoot{0};
constexpr std::size_t index(NodeId id) noexcept {
  return static_cast<std::size_t>(id);
}
constexpr int to_int(NodeId id) noexcept {
  return static_cast<int>(id);
}

/// What a new node holds (see NodeStore's accessors).
template <Dynamics D>
struct NodeData {
  typename D::State state;
  std::int64_t step_index;  ///< node time = step_index * step, exactly reproducible
  NodeId parent;            ///< kNoNode for the root
  typename D::Control control;
  int steps;  ///< steps the control is held from the parent
  double cost;
  int layer;
  std::uint32_t progress;  ///< bit i: goal i met inside its window on the way here
  bool doomed;             ///< no extension can satisfy the specification (stl::Verdict::hopeless)
};

template <Dynamics D>
class NodeStore {
 public:
  using State = typename D::State;
  using Control = typename D::Control;

  /// `record_size` doubles of STL monitor state per node.
  explicit NodeStore(std::size_t record_size) : rec_size_(record_size) {}

  /// Appends an active, alive node with the monitor record `record` (record_size() doubles).
  NodeId add(const NodeData<D>& n, const double* record) {
    const auto id = static_cast<NodeId>(parent_.size());
    state_.push_back(n.state);
    step_index_.push_back(n.step_index);
    parent_.push_back(n.parent);
    control_.push_back(n.control);
    steps_.push_back(n.steps);
    cost_.push_back(n.cost);
    layer_.push_back(n.layer);
    progress_.push_back(n.progress);
    doomed_.push_back(n.doomed ? 1 : 0);
    children_.push_back(0);
    active_.push_back(1);
    alive_.push_back(1);
    records_.insert(records_.end(), record, record + rec_size_);
    if (n.parent != kNoNode) ++children_[index(n.parent)];
    return id;
  }

  /// Marks `id` inactive; false if it already was.
  bool deactivate(NodeId id) noexcept {
    if (!active_[index(id)]) return false;
    active_[index(id)] = 0;
    return true;
  }

  /// Deletes `id` if it is an inactive leaf, then its parent if that became one, and so on (never the
  /// root). Returns how many nodes were deleted.
  std::size_t delete_inactive_leaves(NodeId id) noexcept {
    std::size_t deleted = 0;
    while (to_int(id) > 0 && alive_[index(id)] && !active_[index(id)] && children_[index(id)] == 0) {
      alive_[index(id)] = 0;
      ++deleted;
      const NodeId p = parent_[index(id)];
      --children_[index(p)];
      id = p;
    }
    return deleted;
  }

  std::size_t size() const noexcept { return parent_.size(); }  ///< nodes ever created
  std::size_t record_size() const noexcept { return rec_size_; }

  const State& state(NodeId id) const noexcept { return state_[index(id)]; }
  std::int64_t step_index(NodeId id) const noexcept { return step_index_[index(id)]; }
  NodeId parent(NodeId id) const noexcept { return parent_[index(id)]; }
  const Control& control(NodeId id) const noexcept { return control_[index(id)]; }
  int steps(NodeId id) const noexcept { return steps_[index(id)]; }
  double cost(NodeId id) const noexcept { return cost_[index(id)]; }
  int layer(NodeId id) const noexcept { return layer_[index(id)]; }
  std::uint32_t progress(NodeId id) const noexcept { return progress_[index(id)]; }
  bool doomed(NodeId id) const noexcept { return doomed_[index(id)] != 0; }
  bool active(NodeId id) const noexcept { return active_[index(id)] != 0; }
  bool alive(NodeId id) const noexcept { return alive_[index(id)] != 0; }
  const double* record(NodeId id) const noexcept { return records_.data() + index(id) * rec_size_; }

  /// Bytes held per created node by these arrays.
  std::size_t bytes_per_node() const noexcept {
    return element_bytes(state_, step_index_, parent_, control_, steps_, cost_, layer_, progress_, doomed_,
                         children_, active_, alive_) +
           rec_size_ * sizeof(double);
  }

 private:
  template <class... V>
  static constexpr std::size_t element_bytes(const std::vector<V>&...) noexcept {
    return (sizeof(V) + ...);
  }

  std::size_t rec_size_;
  std::vector<State> state_;
  std::vector<std::int64_t> step_index_;
  std::vector<NodeId> parent_;
  std::vector<Control> control_;
  std::vector<int> steps_;
  std::vector<double> cost_;
  std::vector<int> layer_;
  std::vector<std::uint32_t> progress_;
  std::vector<std::uint8_t> doomed_;
  std::vector<int> children_;
  std::vector<std::uint8_t> active_;
  std::vector<std::uint8_t> alive_;
  std::vector<double> records_;  // rec_size_ doubles per node: the STL monitor state
};

}  // namespace lgsst::kinodynamic
