#pragma once
/// \file Fixed-radius hash grid over caller ids: the neighbour index of SST's hot path.
///
/// SST asks two questions per iteration, both bounded by a radius known before the run: the
/// active nodes within delta_BN of a sample (best-near) and the witness within delta_s of a new
/// state. A grid whose cells are cut along a few coordinates (position and time) answers them by
/// scanning the handful of cells the query ball overlaps, with no tree to rebalance on insertion
/// or removal. On the paper's experiment 2 it replaced nanoflann's dynamic k-d tree (a forest of
/// static trees rebuilt by merging), which took 60% of the planner's time (docs/benchmarks.md).
///
/// Points carry a tag (an exact-match key): queries see only points with the query's tag. SST uses
/// it for the witness classes (layer, task progress) that must never share a witness.
///
/// Points may also carry a key, a number fixed at insertion (an SST node's cost), and
/// lowest_within() is SST's best-near as a query: the lowest key within a radius. Each cell keeps its
/// points sorted by key, so the query reads a cell only up to the first key above the best so far.
/// On plain SST-STL's dense trees the radius scan was three quarters of an iteration; with the
/// paper's cost most keys near a sample tie with the best (75% of a cell's points on experiment 2),
/// so sorting alone still read most of them (docs/benchmarks.md, "The fair race"). The query reads
/// the sample's own cell first: the nearest of the tied points is usually there, and another cell
/// whose box lies farther than it is read only if its first key is lower (docs/benchmarks.md,
/// "Best-near from the query's own cell"). Equal keys are kept in the order of the first coordinate
/// the cells do not cut, and a long run of them is searched outward from the query along it, only
/// as far as that coordinate alone could still beat the best: with every key equal (WitnessSet) the
/// query is a nearest-within-radius search (docs/benchmarks.md, "One query for both of SST's
/// questions"). A cell's record holds its lowest key, how many points share it and their first and
/// last values of that coordinate, so that a dense cell's arrays are first read where the outward
/// search starts (docs/benchmarks.md, "The tree's cost over ten seeds"). When the points grow dense
/// the cells halve, down to a
/// size the caller allows, and every point is re-bucketed: a dense tree then reads fewer points per
/// query, a thin one keeps the few lookups of coarse cells (docs/benchmarks.md, "Cells that follow
/// the density").
///
/// Every answer is exact in the Euclidean distance over all Dim coordinates; the cells only decide
/// which points are looked at. Each cell stores its points, ids and keys contiguously (in key order:
/// insertion and removal shift the cell's later points), so a query reads each overlapped cell as one
/// sequential run of memory: a linked list over scattered slots cost a cache miss per point
/// (docs/benchmarks.md). Nothing is allocated per operation beyond the amortised growth of the
/// cells' arrays and of the cell table.

#include <lgsst/core/error.hpp>
#include <lgsst/spatial/id_map.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace lgsst::spatial {

/// Points in R^Dim under caller ids, each with a tag, bucketed in cubic cells of edge `cell` over the
/// G coordinates `dims`. Radius queries cost the cells the ball overlaps; nearest() searches growing
/// shells of cells around the query while they cost less than one pass over the blocks (kBlockSide^G
/// cells each), then walks the blocks that hold points, skipping those whose box is farther than the
/// best point so far, and the cells of the others likewise (its cost grows with the number of
/// blocks, not of points).
template <int Dim, int G = (Dim < 3 ? Dim : 3)>
class GridIndex {
  static_assert(Dim >= 1 && G >= 1 && G <= Dim, "GridIndex needs 1 <= G <= Dim");

 public:
  using Point = std::array<double, Dim>;
  /// One query result: the caller's id and the true (not squared) Euclidean distance.
  struct Hit {
    std::size_t id;
    double distance;
  };
  /// A lowest_within() result: the caller's id, the point's key and its squared distance.
  struct KeyedHit {
    std::size_t id;
    double key;
    double distance2;
  };

  /// Throws InvalidArgument unless `cell` is finite and > 0, `finest` is finite, > 0 and <= cell
  /// (default: cell), and `dims` are distinct coordinates in [0, Dim). Radius queries are cheapest for
  /// radii around cell / 2. When the points grow dense (more than kDensePoints per occupied cell on
  /// average), the cells are halved, down to `finest`, and every point re-bucketed: a radius query
  /// then reads fewer points per lookup where the cost was the points, and a thin index keeps the
  /// coarse cells where the cost is the lookups (docs/benchmarks.md, "Cells that follow the density").
  GridIndex(double cell, std::array<int, G> dims, double finest = 0.0)
      : cell_(cell),
        inv_cell_(1.0 / cell),
        coarsest_(cell),
        finest_(finest == 0.0 ? cell : finest),
        dims_(dims) {
    if (!(cell > 0) || !std::isfinite(cell) || !std::isfinite(inv_cell_))
      throw InvalidArgument("GridIndex: cell size must be finite and > 0, got " + format_number(cell));
    if (!(finest_ > 0) || !(finest_ <= cell) || !std::isfinite(1.0 / finest_))
      throw InvalidArgument("GridIndex: finest cell size must be finite, > 0 and <= the cell size " +
                            format_number(cell) + ", got " + format_number(finest));
    for (int g = 0; g < G; ++g) {
      if (dims[g] < 0 || dims[g] >= Dim)
        throw InvalidArgument("GridIndex: grid coordinate " + std::to_string(dims[g]) + " is not in [0, " +
                              std::to_string(Dim) + ")");
      for (int h = 0; h < g; ++h)
        if (dims[h] == dims[g])
          throw InvalidArgument("GridIndex: grid coordinate " + std::to_string(dims[g]) + " given twice");
    }
    // The first coordinate the cells do not cut (all of them cut: the first cut one).
    sort_dim_ = dims[0];
    for (int d = Dim - 1; d >= 0; --d)
      if (std::find(dims.begin(), dims.end(), d) == dims.end()) sort_dim_ = d;
    table_.assign(kInitialTable, kEmpty);
    block_table_.assign(kInitialTable, kEmpty);
  }

  /// Insert p under id with tag and key (see lowest_within); throws InvalidArgument if id is present
  /// or p is not finite. An id may be inserted again after its removal.
  void insert(std::size_t id, const Point& p, std::uint64_t tag = 0, double key = 0.0) {
    for (int d = 0; d < Dim; ++d)
      if (!std::isfinite(p[d]))
        throw InvalidArgument("GridIndex::insert: point of id " + std::to_string(id) +
                              " has non-finite coordinate " + std::to_string(d) + " (" + format_number(p[d]) +
                              ")");
    if (slot_id_.size() >= kMaxSlots)
      throw InvalidArgument("GridIndex::insert: more than " + std::to_string(kMaxSlots) + " points");
    const auto slot = static_cast<std::uint32_t>(slot_id_.size());
    if (!where_.try_emplace(id, slot).second)
      throw InvalidArgument("GridIndex::insert: id " + std::to_string(id) + " is already in the index");
    place_point(id, p, tag, key);
    if (static_cast<double>(slot_id_.size()) > kDensePoints * static_cast<double>(occupied_) &&
        cell_ * 0.5 >= finest_)
      refine();
  }

  /// Remove id; throws InvalidArgument if it is not in the index.
  void remove(std::size_t id) {
    std::uint32_t* where = where_.find(id);
    if (where == nullptr)
      throw InvalidArgument("GridIndex::remove: id " + std::to_string(id) + " is not in the index");
    const std::uint32_t s = *where;
    where_.erase(id);
    // Out of its cell (found by a sequential pass over the cell's ids), keeping the key order.
    Cell& cell = cells_[slot_cell_[s]];
    const auto i = std::find(cell.ids.begin(), cell.ids.end(), id) - cell.ids.begin();
    cell.ids.erase(cell.ids.begin() + i);
    cell.pts.erase(cell.pts.begin() + i);
    cell.keys.erase(cell.keys.begin() + i);
    if (static_cast<std::size_t>(i) < cell.run) {
      if (--cell.run == 0)
        set_first_run(cell);  // the cell's lowest key is gone: the next one
      else
        set_run_ends(cell);
    } else if (cell.keys.empty()) {
      set_first_run(cell);
    }
    --blocks_[cell.block].points;
    if (cell.ids.empty()) --occupied_;
    // Out of the dense slots: the last slot moves into the hole.
    const auto last = static_cast<std::uint32_t>(slot_id_.size() - 1);
    if (s != last) {
      slot_cell_[s] = slot_cell_[last];
      slot_id_[s] = slot_id_[last];
      *where_.find(slot_id_[s]) = s;
    }
    slot_cell_.pop_back();
    slot_id_.pop_back();
  }

  /// True when id is in the index.
  bool contains(std::size_t id) const { return where_.find(id) != nullptr; }
  /// Number of points.
  std::size_t size() const noexcept { return slot_id_.size(); }
  /// True when the index holds no point.
  bool empty() const noexcept { return slot_id_.empty(); }
  /// Number of cells ever occupied since the last re-bucketing (cells are kept when they empty).
  std::size_t cells() const noexcept { return cells_.size(); }
  /// Cells holding at least one point now.
  std::size_t occupied_cells() const noexcept { return occupied_; }
  /// The cell edge now: the constructor's, halved each time the points grew dense (never below finest).
  double cell_size() const noexcept { return cell_; }

  /// Calls visit(id, squared_distance) for every point with `tag` at distance <= r from q (squared
  /// distance <= r * r, summed over the coordinates in order), in no particular order.
  template <class Visitor>
  void visit_within(const Point& q, double r, Visitor&& visit, std::uint64_t tag = 0) const {
    if (empty() || !(r >= 0.0)) return;
    for (int d = 0; d < Dim; ++d)
      if (std::isnan(q[d])) return;  // no distance to a NaN is <= r
    const double r2 = r * r;
    auto each = [&](const Cell& cell) {
      const std::size_t n = cell.ids.size();
      for (std::size_t i = 0; i < n; ++i) {
        const double d2 = dist2(q, cell.pts[i]);
        if (d2 <= r2) visit(cell.ids[i], d2);
      }
    };
    for_cells_within(q, r, tag, each);
  }

  /// The point with `tag` within distance r of q (squared distance <= r * r, as visit_within) with
  /// the lowest key; among equal keys the nearest, then the lower id: SST's BestNear, the same answer
  /// as visiting every point within r and keeping the least (key, squared distance, id). Points whose
  /// key is NaN are never chosen. nullopt when no point with `tag` is within r.
  std::optional<KeyedHit> lowest_within(const Point& q, double r, std::uint64_t tag = 0) const {
    if (empty() || !(r >= 0.0)) return std::nullopt;
    for (int d = 0; d < Dim; ++d)
      if (std::isnan(q[d])) return std::nullopt;
    const double r2 = r * r;
    bool found = false;
    KeyedHit best{0, kInfKey, kInfKey};
    auto scan = [&](const Cell& cell) {
      // Keys ascend (NaN last), so the cell is read only while its keys could still win: a lower key
      // within r, or an equal one nearer. The best so far, the query and the arrays are locals of the
      // loop (through the captured references the compiler reloaded them at every point).
      const Point qc = q;
      const double* keys = cell.keys.data();
      const Point* pts = cell.pts.data();
      const std::size_t* ids = cell.ids.data();
      const std::size_t n = cell.ids.size();
      const int sd = sort_dim_;
      double bk = best.key, bd = best.distance2;
      std::size_t bid = best.id;
      bool changed = false;
      auto consider = [&](std::size_t i, double key, double d2) {
        const std::size_t id = ids[i];
        // Without branches: whether a point is in the ball and nearer is a coin toss per point;
        // perf put the loop's time on those two branches, and dropping them made plain SST-STL's
        // iteration 1.3x faster on experiment 2.
        const bool better = (d2 <= r2) & ((key < bk) | (d2 < bd) | ((d2 == bd) & (id < bid)));
        bk = better ? key : bk;
        bd = better ? d2 : bd;
        bid = better ? id : bid;
        changed |= better;
      };
      std::size_t i = 0;
      while (i < n) {
        // The front run's key and length are in the cell record: a dense cell's arrays are first
        // touched where the outward search starts.
        const double key = i == 0 ? cell.first : keys[i];
        if (!(key <= bk)) break;
        if (i == 0 ? cell.run > kLongRun : i + kLongRun < n && keys[i + kLongRun] == key) {
          // A long run of equal keys (with the paper's cost most of a dense cell ties at one value):
          // it is sorted along sort_dim_, so its nearest point is searched outward from the query's
          // coordinate, each way only while that one coordinate's square stays within the bound a
          // winner must meet (r2 while the key is lower than the best, the best distance after). The
          // square is dist2()'s own term and dist2() adds non-negative terms, so nothing left out
          // could win: the same answer as reading the run, for the points near the query.
          // (Not std::upper_bound: key < x is false for the NaN keys at the end; x <= key is false.)
          const std::size_t end =
              i == 0 ? cell.run
                     : static_cast<std::size_t>(std::partition_point(keys + i + kLongRun, keys + n,
                                                                     [key](double x) { return x <= key; }) -
                                                keys);
          const double x = qc[sd];
          const std::size_t m =
              i == 0
                  ? seek(pts, end, x, cell.run_lo, cell.run_hi)
                  : static_cast<std::size_t>(
                        std::partition_point(pts + i, pts + end, [&](const Point& p) { return p[sd] < x; }) -
                        pts);
          for (std::size_t j = m; j < end; ++j) {
            const double diff = x - pts[j][sd];
            if (diff * diff > (key < bk ? r2 : bd)) break;
            consider(j, key, dist2(qc, pts[j]));
          }
          for (std::size_t j = m; j > i; --j) {
            const double diff = x - pts[j - 1][sd];
            if (diff * diff > (key < bk ? r2 : bd)) break;
            consider(j - 1, key, dist2(qc, pts[j - 1]));
          }
          i = end;
          continue;
        }
        // Otherwise the next points one by one, up to the next place where a long run may start.
        const std::size_t stop = std::min(n, i + kLongRun);
        for (; i < stop; ++i) {
          const double k = keys[i];
          if (!(k <= bk)) break;
          consider(i, k, dist2(qc, pts[i]));
        }
        if (i < stop) break;  // a key above the best: the rest of the cell cannot win
      }
      if (changed) {
        best = {bid, bk, bd};
        found = true;
      }
    };
    // The query's own cell first: with the paper's cost most points tie with the best key, and the
    // nearest of them is usually in this cell, so that another cell whose box lies farther than it
    // can only win with a lower key, which its first key tells (most are then not read at all).
    // Once the best key is the lowest key in the index (every witness has key 0; with the paper's
    // cost most nodes tie at the root's), no cell can win with a lower one, so a cell whose box is
    // farther than the best is passed over by its coordinates alone, without a lookup: each lookup
    // reads the table, the cell and its first key from memory, three cache misses on a dense tree.
    const Key own = cell_of(q, tag);
    if (const std::uint32_t c = find_cell(own); c != kNil) scan(cells_[c]);
    // for_cells_within asks `pass` of every cell before `each`, so the box is tested once per cell:
    // before the lookup when the best key is the lowest, after it (with the first key) otherwise. (Not
    // for every cell before its lookup, whatever the best: that kept the corners of the ball beyond r
    // from being looked up, but the extra box distances cost plain SST-STL 7%-12% per iteration at
    // 10^5 nodes on the small-radii experiment 2, and nothing at 10^6: docs/benchmarks.md.)
    auto farther = [&](const Key& k) { return box_d2(q, k) > best.distance2; };
    for_cells_within(
        q, r, tag,
        [&](const Cell& cell) {
          if (found && best.key > min_key_ && !(cell.first < best.key) && farther(cell.key)) return;
          scan(cell);
        },
        [&](const Key& k) { return k == own || (found && !(best.key > min_key_) && farther(k)); });
    if (!found) return std::nullopt;
    return best;
  }

  /// The closest point with `tag` to q (ties to the lower id), or nullopt when there is none.
  std::optional<Hit> nearest(const Point& q, std::uint64_t tag = 0) const {
    if (empty()) return std::nullopt;
    std::size_t best = 0;
    double best_d2 = std::numeric_limits<double>::infinity();
    bool found = false;
    auto keep = [&](std::size_t id, double d2) {
      if (!found || d2 < best_d2 || (d2 == best_d2 && id < best)) {
        best = id;
        best_d2 = d2;
        found = true;
      }
    };
    for (int d = 0; d < Dim; ++d)
      if (std::isnan(q[d])) return std::nullopt;  // a NaN query has no nearest point
    auto visit_cell = [&](const Cell& cell) {
      const std::size_t n = cell.ids.size();
      for (std::size_t i = 0; i < n; ++i) keep(cell.ids[i], dist2(q, cell.pts[i]));
    };
    // 1. The query's cell, then the shell of its neighbours (skipping cells whose box is already
    //    farther than the best), by lookup. After shell k every unseen point lies outside the block
    //    of cells within k of the query's, so a best nearer than the block's faces is the nearest.
    const Key centre = cell_of(q, tag);
    // Shells grow while their cells cost less than one pass over the blocks (step 2), which reads every
    // block and the points of the near ones: about the blocks plus a block's points, the latter capped
    // by kMinScanCells. A thin tree (a few points per block; in clutter nearly every sample falls back
    // here) thus goes to the blocks after the query's cell instead of probing 26 mostly empty cells
    // first (docs/benchmarks.md, "The trees' own time, thin trees").
    const double per_block =
        static_cast<double>(size()) / static_cast<double>(std::max<std::size_t>(1, blocks_.size()));
    const double budget = std::max(static_cast<double>(blocks_.size()),
                                   std::min(static_cast<double>(kMinScanCells), per_block));
    double work = 0.0;
    std::int64_t k = 0;
    for (;; ++k) {
      Key key = centre;
      for (int g = 0; g < G; ++g) key.c[g] = centre.c[g] - k;
      for (;;) {
        bool on_shell = false;
        for (int g = 0; g < G; ++g)
          on_shell = on_shell || key.c[g] - centre.c[g] == k || centre.c[g] - key.c[g] == k;
        if ((on_shell || k == 0) && !(found && box_d2(q, key) > best_d2))
          if (const std::uint32_t c = find_cell(key); c != kNil) visit_cell(cells_[c]);
        int g = 0;  // odometer over the block [centre - k, centre + k]
        for (; g < G; ++g) {
          if (key.c[g] < centre.c[g] + k) {
            ++key.c[g];
            break;
          }
          key.c[g] = centre.c[g] - k;
        }
        if (g == G) break;
      }
      // No face beyond which a point could lie (the block covers every occupied cell): all seen.
      const double face_d2 = block_face_d2(q, centre, k);
      if (face_d2 == std::numeric_limits<double>::infinity()) {
        if (!found) return std::nullopt;
        return Hit{best, std::sqrt(best_d2)};
      }
      if (found && best_d2 < face_d2) return Hit{best, std::sqrt(best_d2)};
      double next = 1.0;  // the next block's cells, (2k + 3)^G
      for (int g = 0; g < G; ++g) next *= static_cast<double>(2 * k + 3);
      work += next;
      if (work > budget) break;
    }
    // 2. Farther: every other occupied cell whose box could hold a point as near as the best so
    //    far, found through the blocks of kBlockSide^G cells (cost: the number of blocks, plus the
    //    cells of the blocks near enough); the nearest box first if nothing was found.
    if (!found) {
      std::uint32_t first = kNil;
      double first_d2 = std::numeric_limits<double>::infinity();
      for (std::uint32_t b = 0; b < blocks_.size(); ++b)
        if (blocks_[b].points != 0 && blocks_[b].key.tag == tag)
          if (const double d2 = block_box_d2(q, blocks_[b].key); first == kNil || d2 < first_d2) {
            first = b;
            first_d2 = d2;
          }
      if (first == kNil) return std::nullopt;
      for (const std::uint32_t c : blocks_[first].cells) visit_cell(cells_[c]);
    }
    for (const Block& block : blocks_) {
      if (block.points == 0 || block.key.tag != tag || block_box_d2(q, block.key) > best_d2) continue;
      for (const std::uint32_t c : block.cells) {
        const Cell& cell = cells_[c];
        if (cell.ids.empty() || box_d2(q, cell.key) > best_d2) continue;
        bool seen = true;  // within shell k: visited above
        for (int g = 0; g < G; ++g)
          seen = seen && cell.key.c[g] >= centre.c[g] - k && cell.key.c[g] <= centre.c[g] + k;
        if (!seen) visit_cell(cell);
      }
    }
    if (!found) return std::nullopt;
    return Hit{best, std::sqrt(best_d2)};
  }

  /// Remove every point and cell; the cells take the constructor's size again.
  void clear() {
    clear_cells();
    where_.clear();
    set_cell(coarsest_);
  }

 private:
  // Mean points per occupied cell above which the cells are halved. On experiment 2 plain SST-STL's
  // tree holds about 130 points per cell of twice the radius, where cells of one radius made an
  // iteration 1.10x faster; the empty 40 x 40 m problem's 18 per cell lost 20% with them (9 lookups
  // per query instead of 4). docs/benchmarks.md, "Cells that follow the density".
  static constexpr double kDensePoints = 64.0;

  static constexpr std::uint32_t kNil = std::numeric_limits<std::uint32_t>::max();
  // A hash table entry: the item's index in the low half, the high half of its key's hash in the high
  // half (so that a probe compares keys only on a hash match); kEmpty marks a free slot.
  static constexpr std::uint64_t kEmpty = std::numeric_limits<std::uint64_t>::max();
  static constexpr std::uint64_t kHighHalf = ~std::uint64_t{0xFFFFFFFFu};
  static constexpr std::size_t kMaxSlots = std::size_t{1} << 31;
  static constexpr std::size_t kInitialTable = 64;
  static constexpr std::size_t kMinScanCells = 64;
  // Runs of equal keys longer than this are searched outward along sort_dim_ (lowest_within); shorter
  // ones are read point by point, without branches or a binary search. With 16, LG-SST-STL's cells
  // (a few dozen points, a radius as wide as the headings' spread) lost 4% on experiment 3; with 64
  // it is level and the dense tree still gains (docs/benchmarks.md, "One query for both of SST's
  // questions").
  static constexpr std::size_t kLongRun = 64;
  // seek() interpolates at most kSeekSteps times while more than kSeekRun points are left, then
  // bisects: in shorter runs, whose points a smaller tree holds in cache, interpolating cost plain
  // SST-STL 1-2% on experiments 2 and 3 (docs/benchmarks.md, "The tree's cost over ten seeds").
  static constexpr int kSeekSteps = 3;
  static constexpr std::size_t kSeekRun = 1024;
  // Cell coordinates are clamped here: far-out points share the boundary cells, which keeps every
  // answer exact (the clamp is monotone) and the integer arithmetic defined.
  static constexpr double kMaxCoord = 4.0e18;

  struct Key {
    std::uint64_t tag = 0;
    std::array<std::int64_t, G> c{};
    bool operator==(const Key& o) const noexcept {  // by hand: the defaulted one calls memcmp
      if (tag != o.tag) return false;
      for (int g = 0; g < G; ++g)
        if (c[g] != o.c[g]) return false;
      return true;
    }
  };
  static constexpr double kInfKey = std::numeric_limits<double>::infinity();
  struct Cell {
    Key key;
    double first = kInfKey;         // keys.front(), +inf when empty: read without touching the arrays
    std::uint32_t run = 0;          // how many keys from the front equal `first` (0 when it is NaN)
    double run_lo = 0, run_hi = 0;  // coordinate sort_dim_ of the run's first and last points
    std::vector<Point> pts;         // the cell's points, contiguous, by ascending key (NaN last), equal
                                    // keys by coordinate sort_dim_
    std::vector<std::size_t> ids;   // their ids, in the same order
    std::vector<double> keys;       // their keys, in the same order
    std::uint32_t block;            // its block
  };
  // kBlockSide^G neighbouring cells of one tag: the coarse level of nearest()'s far search.
  static constexpr std::int64_t kBlockSide = 4;
  struct Block {
    Key key;                           // floor(cell coordinate / kBlockSide) per gridded coordinate
    std::vector<std::uint32_t> cells;  // its cells ever made
    std::size_t points = 0;            // points in them now
  };

  /// Calls each(cell) for every cell with `tag` that the ball of radius r around q may meet, except
  /// those whose key `pass` says the caller does not need (asked of every cell before each() is,
  /// before the lookup where cells are looked up).
  struct PassNone {
    bool operator()(const Key&) const noexcept { return false; }
  };
  template <class EachCell, class Pass = PassNone>
  void for_cells_within(const Point& q, double r, std::uint64_t tag, EachCell&& each,
                        Pass&& pass = PassNone{}) const {
    const double r2 = r * r;
    // The cell range is computed for a slightly larger radius: a point accepted by the rounded
    // distance test may lie a few ulps outside the exact ball.
    Key lo, hi;
    lo.tag = hi.tag = tag;
    double cells = 1.0;
    for (int g = 0; g < G; ++g) {
      const double x = q[dims_[g]];
      const double pad = r + (std::abs(x) + r) * 1e-12;
      // No cell lies outside the range of the cells ever made: on a coordinate every point shares
      // (the time of an unscheduled tree, 0, on a cell boundary) the ball's two cells become one.
      lo.c[g] = std::max(coord(x - pad), lo_[g]);
      hi.c[g] = std::min(coord(x + pad), hi_[g]);
      if (lo.c[g] > hi.c[g]) return;
      cells *= static_cast<double>(hi.c[g] - lo.c[g]) + 1.0;
    }
    if (cells > static_cast<double>(std::max<std::size_t>(kMinScanCells, cells_.size()))) {
      // A ball much larger than the cells: going through the occupied cells is cheaper than the lookups.
      for (const Cell& cell : cells_)
        if (cell.key.tag == tag && !cell.ids.empty() && box_d2(q, cell.key) <= r2 && !pass(cell.key))
          each(cell);
      return;
    }
    Key k = lo;
    for (;;) {
      if (!pass(k))
        if (const std::uint32_t c = find_cell(k); c != kNil) each(cells_[c]);
      int g = 0;  // odometer over the G cell coordinates
      for (; g < G; ++g) {
        if (k.c[g] < hi.c[g]) {
          ++k.c[g];
          break;
        }
        k.c[g] = lo.c[g];
      }
      if (g == G) break;
    }
  }

  /// The key of the cell holding p, with `tag`.
  Key cell_of(const Point& p, std::uint64_t tag) const noexcept {
    Key k;
    k.tag = tag;
    for (int g = 0; g < G; ++g) k.c[g] = coord(p[dims_[g]]);
    return k;
  }

  std::int64_t coord(double x) const noexcept {
    const double f = std::floor(x * inv_cell_);
    return static_cast<std::int64_t>(std::clamp(f, -kMaxCoord, kMaxCoord));
  }

  /// A lower bound of the squared distance from q to any point of the cells c0[g]..c1[g] (over the
  /// gridded coordinates only, the box shrunk by a relative 1e-9 against rounding in coord(); the
  /// clamped outermost cells extend to infinity).
  double span_d2(const Point& q, const std::array<std::int64_t, G>& c0,
                 const std::array<std::int64_t, G>& c1) const noexcept {
    constexpr auto kEdge = static_cast<std::int64_t>(kMaxCoord);
    double s = 0.0;
    for (int g = 0; g < G; ++g) {
      const double x = q[dims_[g]];
      const double lo =
          c0[g] <= -kEdge ? -std::numeric_limits<double>::infinity() : static_cast<double>(c0[g]) * cell_;
      const double hi =
          c1[g] >= kEdge ? std::numeric_limits<double>::infinity() : static_cast<double>(c1[g] + 1) * cell_;
      double gap = std::max({0.0, lo - x, x - hi});
      gap = std::max(0.0, gap - (std::abs(x) + cell_) * 1e-9);
      s += gap * gap;
    }
    return s;
  }

  /// span_d2 of the cell `k`.
  double box_d2(const Point& q, const Key& k) const noexcept { return span_d2(q, k.c, k.c); }

  /// A lower bound of the squared distance from q to any point outside the block of cells within k
  /// of `centre` (0 when the block reaches the clamped outermost cells), shrunk against rounding.
  double block_face_d2(const Point& q, const Key& centre, std::int64_t k) const noexcept {
    constexpr auto kEdge = static_cast<std::int64_t>(kMaxCoord);
    double face = std::numeric_limits<double>::infinity();
    for (int g = 0; g < G; ++g) {
      if (centre.c[g] - k <= -kEdge || centre.c[g] + k + 1 >= kEdge) return 0.0;
      const double x = q[dims_[g]];
      // A face counts only if some cell lies beyond it: a coordinate that every point shares (the
      // time of an unscheduled tree, always 0, on a cell boundary) must not hold the bound at 0.
      if (lo_[g] < centre.c[g] - k) face = std::min(face, x - static_cast<double>(centre.c[g] - k) * cell_);
      if (hi_[g] > centre.c[g] + k)
        face = std::min(face, static_cast<double>(centre.c[g] + k + 1) * cell_ - x);
    }
    if (face == std::numeric_limits<double>::infinity()) return face;
    face = std::max(0.0, face - (std::abs(q[dims_[0]]) + cell_) * 1e-9);
    return face * face;
  }

  static std::array<std::int64_t, G> filled(std::int64_t v) noexcept {
    std::array<std::int64_t, G> a;
    a.fill(v);
    return a;
  }

  static double dist2(const Point& q, const Point& p) noexcept {
    double s = 0.0;
    for (int d = 0; d < Dim; ++d) {
      const double diff = q[d] - p[d];
      s += diff * diff;
    }
    return s;
  }

  static std::uint64_t hash(const Key& k) noexcept {
    std::uint64_t h = k.tag * 0x9E3779B97F4A7C15ull;
    for (int g = 0; g < G; ++g) {
      h ^= static_cast<std::uint64_t>(k.c[g]) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    }
    // splitmix64 finaliser: spreads neighbouring cells over the whole table
    h ^= h >> 30;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 27;
    h *= 0x94D049BB133111EBull;
    h ^= h >> 31;
    return h;
  }

  /// The index of the item with key k in `items` through its open-addressing `table` (linear
  /// probing), or kNil.
  template <class Items>
  static std::uint32_t probe(const std::vector<std::uint64_t>& table, const Items& items,
                             const Key& k) noexcept {
    const std::size_t mask = table.size() - 1;
    const std::uint64_t h = hash(k);
    for (std::size_t i = h & mask;; i = (i + 1) & mask) {
      const std::uint64_t e = table[i];
      if (e == kEmpty) return kNil;
      const auto x = static_cast<std::uint32_t>(e);
      if ((e & kHighHalf) == (h & kHighHalf) && items[x].key == k) return x;
    }
  }

  /// Enters item x of `items` into its `table` (which has a free slot).
  template <class Items>
  static void put(std::vector<std::uint64_t>& table, const Items& items, std::uint32_t x) noexcept {
    const std::size_t mask = table.size() - 1;
    const std::uint64_t h = hash(items[x].key);
    std::size_t i = h & mask;
    while (table[i] != kEmpty) i = (i + 1) & mask;
    table[i] = (h & kHighHalf) | x;
  }

  std::uint32_t find_cell(const Key& k) const noexcept { return probe(table_, cells_, k); }

  static Key block_of(const Key& k) noexcept {
    Key b;
    b.tag = k.tag;
    for (int g = 0; g < G; ++g) {
      const std::int64_t c = k.c[g];
      b.c[g] = c >= 0 ? c / kBlockSide : -((-c - 1) / kBlockSide) - 1;  // floor division
    }
    return b;
  }

  /// span_d2 of the cells of block `b`.
  double block_box_d2(const Point& q, const Key& b) const noexcept {
    std::array<std::int64_t, G> c0, c1;
    for (int g = 0; g < G; ++g) {
      c0[g] = b.c[g] * kBlockSide;
      c1[g] = c0[g] + kBlockSide - 1;
    }
    return span_d2(q, c0, c1);
  }

  std::uint32_t find_block(const Key& b) const noexcept { return probe(block_table_, blocks_, b); }
  void place_block(std::uint32_t x) noexcept { put(block_table_, blocks_, x); }

  std::uint32_t find_or_add_block(const Key& b) {
    if (const std::uint32_t x = find_block(b); x != kNil) return x;
    if (2 * (blocks_.size() + 1) > block_table_.size()) {
      block_table_.assign(2 * block_table_.size(), kEmpty);
      for (std::uint32_t x = 0; x < blocks_.size(); ++x) place_block(x);
    }
    const auto x = static_cast<std::uint32_t>(blocks_.size());
    blocks_.push_back(Block{b, {}, 0});
    place_block(x);
    return x;
  }

  std::uint32_t find_or_add_cell(const Key& k) {
    if (const std::uint32_t c = find_cell(k); c != kNil) return c;
    const std::uint32_t b = find_or_add_block(block_of(k));
    if (2 * (cells_.size() + 1) > table_.size()) grow_table();
    const auto c = static_cast<std::uint32_t>(cells_.size());
    cells_.push_back(Cell{k, kInfKey, 0, 0.0, 0.0, {}, {}, {}, b});
    blocks_[b].cells.push_back(c);
    for (int g = 0; g < G; ++g) {
      lo_[g] = std::min(lo_[g], k.c[g]);
      hi_[g] = std::max(hi_[g], k.c[g]);
    }
    place(c);
    return c;
  }

  void place(std::uint32_t c) noexcept { put(table_, cells_, c); }

  /// Puts the point into its cell and a new dense slot (where_ already maps id to that slot).
  void place_point(std::size_t id, const Point& p, std::uint64_t tag, double key) {
    const std::uint32_t c = find_or_add_cell(cell_of(p, tag));
    Cell& cell = cells_[c];
    if (cell.ids.empty()) ++occupied_;
    ++blocks_[cell.block].points;
    slot_cell_.push_back(c);
    slot_id_.push_back(id);
    // By key (NaN keys last, in their order of placement), equal keys by coordinate sort_dim_ (the
    // order lowest_within() searches long runs of equal keys in; equal pairs keep their order).
    std::size_t i = cell.keys.size();
    if (!std::isnan(key)) {
      // Not std::equal_range: its upper bound asks key < x, which is false for the NaN keys at the
      // end, so the range would run over them; x <= key is false for them.
      const auto lo =
          std::partition_point(cell.keys.begin(), cell.keys.end(), [key](double x) { return x < key; });
      const auto hi = std::partition_point(lo, cell.keys.end(), [key](double x) { return x <= key; });
      const auto first = cell.pts.begin() + (lo - cell.keys.begin());
      const auto last = cell.pts.begin() + (hi - cell.keys.begin());
      const double x = p[sort_dim_];
      i = static_cast<std::size_t>(
          std::partition_point(first, last, [&](const Point& o) { return o[sort_dim_] <= x; }) -
          cell.pts.begin());
    }
    cell.keys.insert(cell.keys.begin() + static_cast<std::ptrdiff_t>(i), key);
    cell.pts.insert(cell.pts.begin() + static_cast<std::ptrdiff_t>(i), p);
    cell.ids.insert(cell.ids.begin() + static_cast<std::ptrdiff_t>(i), id);
    if (key < min_key_) min_key_ = key;
    if (key == cell.first) {
      ++cell.run;
      set_run_ends(cell);
    } else if (i == 0) {
      set_first_run(cell);  // a new lowest key (or the first point)
    }
  }

  /// The first of pts[0..n) whose coordinate sort_dim_ is not below x (n when there is none), the
  /// points sorted by it, lo and hi its values at 0 and n - 1: std::partition_point's answer. In a dense
  /// cell each probe of a binary search is a cache miss (13% of the scan, perf at 10^6 nodes), so the
  /// first probes interpolate between the values known at the ends of the range, which the record holds
  /// for the first one; the range left is bisected. Any probe order gives the same, exact, answer: the
  /// predicate is monotone along the run.
  std::size_t seek(const Point* pts, std::size_t n, double x, double lo, double hi) const noexcept {
    if (!(lo < x)) return 0;
    if (hi < x) return n;
    // The answer lies in [a, b]: pts[a - 1] is below x (value lo), pts[b] is not (value hi).
    std::size_t a = 1, b = n - 1;
    for (int step = 0; step < kSeekSteps && b - a > kSeekRun; ++step) {
      const double f = (x - lo) / (hi - lo);  // in (0, 1]: lo < x <= hi
      if (!(f <= 1.0)) break;                 // NaN: the differences overflowed
      const auto g = std::min(b - 1, a + static_cast<std::size_t>(f * static_cast<double>(b - a)));
      const double v = pts[g][sort_dim_];
      if (v < x) {
        a = g + 1;
        lo = v;
      } else {
        b = g;
        hi = v;
      }
    }
    const int sd = sort_dim_;
    return static_cast<std::size_t>(
        std::partition_point(pts + a, pts + b, [&](const Point& p) { return p[sd] < x; }) - pts);
  }

  /// Sets the cell's first key and the length of its run from its keys.
  void set_first_run(Cell& cell) const noexcept {
    if (cell.keys.empty()) {
      cell.first = kInfKey;
      cell.run = 0;
      return;
    }
    const double f = cell.first = cell.keys.front();
    cell.run = static_cast<std::uint32_t>(
        std::partition_point(cell.keys.begin(), cell.keys.end(), [f](double x) { return x <= f; }) -
        cell.keys.begin());  // 0 when f is NaN
    set_run_ends(cell);
  }

  /// Sets the cell's run_lo and run_hi from its points (after the run changed).
  void set_run_ends(Cell& cell) const noexcept {
    if (cell.run == 0) return;
    cell.run_lo = cell.pts[0][sort_dim_];
    cell.run_hi = cell.pts[cell.run - 1][sort_dim_];
  }

  /// Halves the cells and re-buckets every point: O(n), at most log2(coarsest / finest) times over
  /// the index's life (a later insertion halves again if the points are still dense). Each old cell's
  /// points are placed in key order, so every new cell is again sorted by key; no query's answer
  /// depends on the order of equal keys (ties go to the distance, then the id).
  void refine() {
    const std::vector<Cell> old = std::move(cells_);
    clear_cells();
    set_cell(cell_ * 0.5);
    for (const Cell& cell : old)
      for (std::size_t i = 0; i < cell.ids.size(); ++i) {
        *where_.find(cell.ids[i]) = static_cast<std::uint32_t>(slot_id_.size());
        place_point(cell.ids[i], cell.pts[i], cell.key.tag, cell.keys[i]);
      }
  }

  /// Every point and cell out, the ids' map kept.
  void clear_cells() {
    slot_cell_.clear();
    slot_id_.clear();
    cells_.clear();
    blocks_.clear();
    block_table_.assign(kInitialTable, kEmpty);
    table_.assign(kInitialTable, kEmpty);
    lo_.fill(std::numeric_limits<std::int64_t>::max());
    hi_.fill(std::numeric_limits<std::int64_t>::min());
    occupied_ = 0;
    min_key_ = kInfKey;
  }

  void set_cell(double cell) noexcept {
    cell_ = cell;
    inv_cell_ = 1.0 / cell;
  }

  void grow_table() {
    table_.assign(2 * table_.size(), kEmpty);
    for (std::uint32_t c = 0; c < cells_.size(); ++c) place(c);
  }

  double cell_;
  double inv_cell_;
  double coarsest_;  // the constructor's cell size
  double finest_;    // the smallest cell size refine() may reach
  std::array<int, G> dims_;
  // The lowest key ever placed since the last clear (NaN never): no point's key is lower.
  double min_key_ = kInfKey;
  int sort_dim_ = 0;          // equal keys are kept in the order of this coordinate (see the constructor)
  std::size_t occupied_ = 0;  // cells holding at least one point
  // One dense slot per point (removal moves the last slot into the hole): where it lies.
  std::vector<std::uint32_t> slot_cell_;  // its cell
  std::vector<std::size_t> slot_id_;      // its id (to re-point where_ when a slot moves)
  // Cells and their open-addressing table (linear probing, load <= 1/2, cells never removed).
  std::vector<Cell> cells_;
  // Blocks of cells and their table: nearest()'s far search skips empty and far regions a block at
  // a time (a pass over every cell was a third of LG-SST-STL's iteration among 10,000 boxes, perf).
  std::vector<Block> blocks_;
  std::vector<std::uint64_t> block_table_;
  // Range of the cell coordinates of every cell ever made (cells are never removed): no point lies
  // outside it, whatever its tag.
  std::array<std::int64_t, G> lo_ = filled(std::numeric_limits<std::int64_t>::max());
  std::array<std::int64_t, G> hi_ = filled(std::numeric_limits<std::int64_t>::min());
  std::vector<std::uint64_t> table_;
  detail::IdMap where_;  // id -> slot
};

}  // namespace lgsst::spatial
