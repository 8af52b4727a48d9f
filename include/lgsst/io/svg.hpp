#pragma once
/// \file A small SVG writer for pictures of problems and plans: workspace, goals with their time windows,
/// the lead path with its layers and bands (Alg. 3, 5, 6), the tree, the trajectory coloured by time, a
/// legend, a colour bar and a 1 m scale bar. World coordinates are metres with y up; the SVG has y down.

#include <lgsst/core/error.hpp>
#include <lgsst/core/format.hpp>
#include <lgsst/core/geometry.hpp>
#include <lgsst/geometric/lead_path.hpp>
#include <lgsst/io/file.hpp>
#include <lgsst/world/shapes.hpp>
#include <lgsst/world/workspace.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <variant>
#include <vector>

namespace lgsst::io {

namespace svg_detail {

/// Escapes text for SVG character data and attribute values.
inline std::string escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters are not allowed in XML 1.0 (except tab, newline, carriage return).
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r')
          out += ' ';
        else
          out += c;
    }
  }
  return out;
}

inline std::string f(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", std::abs(v) < 5e-3 ? 0.0 : v);
  return buf;
}

/// Appends every piece to `out` (avoids `"literal" + std::string` temporaries, on which GCC 12 raises a
/// false -Wrestrict inside loops).
template <class... Parts>
void append(std::string& out, const Parts&... parts) {
  (out.append(parts), ...);
}

/// Short number for labels: "6", "20", "1.25", "inf".
inline std::string label_num(double v) {
  if (std::isinf(v)) return v > 0 ? "\xE2\x88\x9E" : "-\xE2\x88\x9E";  // infinity sign
  return format_significant(v, 4);
}

/// Distinct colours for layers (Tableau 10 without orange, + 3).
inline const char* layer_colour(int layer) {
  // No orange: that is the goal regions' colour.
  static constexpr std::array<const char*, 12> kPalette{"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                                        "#8c564b", "#e377c2", "#17becf", "#bcbd22",
                                                        "#393b79", "#7f7f7f", "#00796b", "#e7ba52"};
  return kPalette[static_cast<std::size_t>(std::max(layer, 0)) % kPalette.size()];
}

/// A perceptually ordered colour map (viridis, 9 stops) at u in [0, 1].
inline std::string viridis(double u) {
  static constexpr double kStops[9][3] = {{68, 1, 84},    {71, 44, 122},  {59, 81, 139},
                                          {44, 113, 142}, {33, 144, 141}, {39, 173, 129},
                                          {92, 200, 99},  {170, 220, 50}, {253, 231, 37}};
  u = std::clamp(std::isfinite(u) ? u : 0.0, 0.0, 1.0) * 8.0;
  const int i = std::min(7, static_cast<int>(u));
  const double t = u - i;
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x",
                static_cast<int>(std::lround(kStops[i][0] + t * (kStops[i + 1][0] - kStops[i][0]))),
                static_cast<int>(std::lround(kStops[i][1] + t * (kStops[i + 1][1] - kStops[i][1]))),
                static_cast<int>(std::lround(kStops[i][2] + t * (kStops[i + 1][2] - kStops[i][2]))));
  return buf;
}

}  // namespace svg_detail

/// An SVG picture in world coordinates (metres, y up) with a fixed drawing order, whatever the order of
/// the add_* calls: obstacles, bands, lead path, tree, goals, trajectory, start, labels, legend.
class SvgScene {
 public:
  /// A scene showing the rectangle [lo, hi]; the drawing fits in about max_width x max_height pixels.
  SvgScene(const Vec2& lo, const Vec2& hi, double max_width = 900, double max_height = 680)
      : lo_(lo), hi_(hi) {
    if (!lo.allFinite() || !hi.allFinite() || !(lo.x() < hi.x()) || !(lo.y() < hi.y()))
      throw InvalidArgument("SvgScene: the shown rectangle must be finite with lo < hi");
    scale_ = std::min(max_width / (hi.x() - lo.x()), max_height / (hi.y() - lo.y()));
  }
  /// A scene showing the workspace rectangle.
  explicit SvgScene(const world::Workspace& ws, double max_width = 900, double max_height = 680)
      : SvgScene(ws.lo(), ws.hi(), max_width, max_height) {}

  /// World to pixel (y up in the world, down in the SVG).
  double px(double x) const noexcept { return kLeft + (x - lo_.x()) * scale_; }
  double py(double y) const noexcept { return top() + (hi_.y() - y) * scale_; }
  /// Pixels per metre.
  double scale() const noexcept { return scale_; }

  /// The title line at the top.
  void set_title(std::string title) { title_ = std::move(title); }
  /// Legend text of the tree drawn by add_tree (e.g. "tree (2618 states)").
  void set_tree_label(std::string label) { tree_label_ = std::move(label); }

  /// Bounds, obstacles filled grey, and the obstacles inflated by the robot radius as dashed outlines.
  void add_workspace(const world::Workspace& ws) {
    using svg_detail::f;
    std::string& g = layer(Z::Obstacles);
    for (const auto& s : ws.obstacles())
      g += shape_path(s, 0.0, "fill=\"#9e9e9e\" stroke=\"#616161\" stroke-width=\"1\"");
    if (ws.robot_radius() > 0) {
      std::string& h = layer(Z::Inflated);
      for (const auto& s : ws.obstacles())
        h += shape_path(s, ws.robot_radius(),
                        "fill=\"none\" stroke=\"#616161\" stroke-width=\"1\" stroke-dasharray=\"4 3\"");
      const double r = ws.robot_radius();
      h += "<rect x=\"" + f(px(ws.lo().x() + r)) + "\" y=\"" + f(py(ws.hi().y() - r)) + "\" width=\"" +
           f((ws.hi().x() - ws.lo().x() - 2 * r) * scale_) + "\" height=\"" +
           f((ws.hi().y() - ws.lo().y() - 2 * r) * scale_) +
           "\" fill=\"none\" stroke=\"#616161\" stroke-width=\"1\" stroke-dasharray=\"4 3\"/>\n";
      legend(Z::Inflated, "<path d=\"M0 0 h22\" stroke=\"#616161\" stroke-dasharray=\"4 3\"/>",
             "inflated by robot radius " + svg_detail::label_num(r) + " m");
    }
    if (const world::OccupancyGrid* map = ws.map()) add_map(*map);
    if (!ws.obstacles().empty())
      legend(Z::Obstacles,
             "<rect x=\"0\" y=\"-6\" width=\"22\" height=\"12\" fill=\"#9e9e9e\" stroke=\"#616161\"/>",
             "obstacle");
  }

  /// The non-free cells of an occupancy grid, filled grey: one path of run-length rectangles per image row.
  void add_map(const world::OccupancyGrid& map) {
    using svg_detail::f;
    std::string& g = layer(Z::Obstacles);
    std::string d;
    const double s = map.resolution();
    for (int j = 0; j < map.height(); ++j) {
      for (int c = 0; c < map.width();) {
        if (!map.blocked(c, j)) {
          ++c;
          continue;
        }
        int e = c;
        while (e < map.width() && map.blocked(e, j)) ++e;
        const double x0 = map.origin().x() + c * s, y1 = map.origin().y() + (j + 1) * s;
        d += "M" + f(px(x0)) + " " + f(py(y1)) + "h" + f((e - c) * s * scale_) + "v" + f(s * scale_) + "h" +
             f(-(e - c) * s * scale_) + "z";
        c = e;
      }
    }
    if (!d.empty()) g += "<path d=\"" + d + "\" fill=\"#9e9e9e\" stroke=\"none\"/>\n";
    legend(Z::Obstacles, "<rect x=\"0\" y=\"-6\" width=\"22\" height=\"12\" fill=\"#9e9e9e\"/>",
           "map: non-free cells (" + std::to_string(map.blocked_count()) + " of " +
               std::to_string(map.width()) + " x " + std::to_string(map.height()) + ")");
  }

  /// Goal regions with labels "G<i> [a,b]" (or the given labels), placed where they do not overlap.
  void add_goals(std::span<const TimedGoal> goals, std::span<const std::string> labels = {}) {
    using svg_detail::f;
    std::string& g = layer(Z::Goals);
    for (std::size_t i = 0; i < goals.size(); ++i) {
      const Region& r = goals[i].region;
      // The other regions of an either-or goal (labels ending " or"): dashed, as alternatives.
      const bool other = i < labels.size() && labels[i].ends_with(" or");
      g += region_shape(
          r, other ? "fill=\"#fff59d\" fill-opacity=\"0.3\" stroke=\"#f57f17\" stroke-width=\"1.5\" "
                     "stroke-dasharray=\"4 3\""
                   : "fill=\"#fff59d\" fill-opacity=\"0.55\" stroke=\"#f57f17\" stroke-width=\"1.5\"");
      g += "<circle cx=\"" + f(px(r.center.x())) + "\" cy=\"" + f(py(r.center.y())) +
           "\" r=\"1.8\" fill=\"#f57f17\"/>\n";
      std::string text = i < labels.size()
                             ? labels[i]
                             : "G" + std::to_string(i) + " [" + svg_detail::label_num(goals[i].a) + "," +
                                   svg_detail::label_num(goals[i].b) + (goals[i].bounded() ? "]" : ")");
      const double rad = (r.kind == Region::Kind::Circle ? r.radius : 0.5 * (r.max - r.min).norm()) * scale_;
      place_label(text, px(r.center.x()), py(r.center.y()), rad + 4, 13, "#e65100", true);
    }
    if (!goals.empty())
      legend(Z::Goals,
             "<circle cx=\"11\" cy=\"0\" r=\"6\" fill=\"#fff59d\" stroke=\"#f57f17\" stroke-width=\"1.5\"/>",
             "goal region, window [a,b] (s)");
  }

  /// Keep-out regions (the spec's `G(!region)` conjuncts), hatched red.
  void add_keep_out(std::span<const Region> regions) {
    using svg_detail::f;
    if (regions.empty()) return;
    std::string& g = keep_out_layer();
    for (const Region& r : regions)
      g += region_shape(r, "fill=\"url(#keepout)\" stroke=\"#c62828\" stroke-width=\"1.5\"");
    legend(Z::KeepOut,
           "<rect x=\"0\" y=\"-6\" width=\"22\" height=\"12\" fill=\"url(#keepout)\" stroke=\"#c62828\"/>",
           "keep-out region, G(!region)");
  }

  /// Keep-outs that hold for a while only (time-varying keep-outs, precedence doors): hatched red with a
  /// dashed outline, each labelled with when it holds ("during [0,15]", "door until G2").
  void add_timed_keep_out(std::span<const Region> regions, std::span<const std::string> labels) {
    using svg_detail::f;
    if (regions.empty()) return;
    std::string& g = keep_out_layer();
    for (std::size_t i = 0; i < regions.size(); ++i) {
      const Region& r = regions[i];
      g += region_shape(r,
                        "fill=\"url(#keepout)\" fill-opacity=\"0.6\" stroke=\"#c62828\" stroke-width=\"1.5\" "
                        "stroke-dasharray=\"5 3\"");
      if (i < labels.size()) {
        const double rad =
            (r.kind == Region::Kind::Circle ? r.radius : 0.5 * (r.max - r.min).norm()) * scale_;
        place_label(labels[i], px(r.center.x()), py(r.center.y()), rad + 4, 12, "#b71c1c", false);
      }
    }
    legend(Z::KeepOut,
           "<rect x=\"0\" y=\"-6\" width=\"22\" height=\"12\" fill=\"url(#keepout)\" stroke=\"#c62828\" "
           "stroke-dasharray=\"5 3\"/>",
           "keep-out for a while (label: when)");
  }

  /// Stay-within regions `G[a,b] R`: a dashed blue outline, each labelled with when it holds.
  void add_stay_within(std::span<const Region> regions, std::span<const std::string> labels) {
    if (regions.empty()) return;
    std::string& g = layer(Z::Goals);
    for (std::size_t i = 0; i < regions.size(); ++i) {
      const Region& r = regions[i];
      g += region_shape(r, "fill=\"none\" stroke=\"#1565c0\" stroke-width=\"2\" stroke-dasharray=\"8 4\"");
      if (i < labels.size())
        place_label(labels[i], px(r.min.x()) + 4, py(r.max.y()) + 14, 0, 12, "#0d47a1", false);
    }
    legend(Z::Goals,
           "<rect x=\"0\" y=\"-6\" width=\"22\" height=\"12\" fill=\"none\" stroke=\"#1565c0\" "
           "stroke-width=\"2\" stroke-dasharray=\"8 4\"/>",
           "stay within during [a,b]");
  }

  /// The lead path: sampler band (s_r) per layer and the propagation band (r_prop) as translucent strokes,
  /// each layer in its own colour, and layer numbers.
  void add_lead_path(const geometric::LeadPath& lead, double sampler_radius, double propagation_radius) {
    using svg_detail::f;
    const auto& sub = lead.subpaths();
    const auto& regions = lead.goal_regions();
    // Propagation band: one path for the whole polyline, so overlaps do not darken it.
    if (propagation_radius > 0) {
      layer(Z::Propagation) += "<path d=\"" + polyline_d(lead.polyline()) +
                               "\" fill=\"none\" stroke=\"#90a4ae\" stroke-opacity=\"0.22\" stroke-width=\"" +
                               f(2 * propagation_radius * scale_) +
                               "\" stroke-linecap=\"round\" stroke-linejoin=\"round\"/>\n";
      legend(Z::Propagation,
             "<path d=\"M0 0 h22\" stroke=\"#90a4ae\" stroke-opacity=\"0.45\" stroke-width=\"10\" "
             "stroke-linecap=\"butt\"/>",
             "propagation band r_prop = " + svg_detail::label_num(propagation_radius) + " m");
    }
    std::string& band = layer(Z::Sampler);
    std::string& path = layer(Z::Lead);
    for (std::size_t i = 0; i < sub.size(); ++i) {
      const int L = static_cast<int>(2 * i);
      const char* c = svg_detail::layer_colour(L);
      if (sampler_radius > 0)
        band += "<path d=\"" + polyline_d(sub[i]) + "\" fill=\"none\" stroke=\"" + c +
                "\" stroke-opacity=\"0.13\" stroke-width=\"" + f(2 * sampler_radius * scale_) +
                "\" stroke-linecap=\"round\" stroke-linejoin=\"round\"/>\n";
      path += "<path d=\"" + polyline_d(sub[i]) + "\" fill=\"none\" stroke=\"" + c +
              "\" stroke-width=\"2.5\" stroke-linecap=\"round\" stroke-linejoin=\"round\"/>\n";
      // Label at the middle of the sub-path (by length), pushed off the line, and an arrowhead showing the
      // direction of travel.
      const auto [mid, dir] = midpoint(sub[i]);
      {
        const double mx = px(mid.x()), my = py(mid.y());
        const double ux = dir.x(), uy = -dir.y();  // pixel direction (y down)
        svg_detail::append(path, "<path d=\"M", f(mx + 7 * ux), " ", f(my + 7 * uy), "L",
                           f(mx - 5 * ux - 5 * uy), " ", f(my - 5 * uy + 5 * ux), "L",
                           f(mx - 5 * ux + 5 * uy), " ", f(my - 5 * uy - 5 * ux), "Z\" fill=\"", c, "\"/>\n");
      }
      place_label("L" + std::to_string(L), px(mid.x()), py(mid.y()), 7, 12, c, false,
                  Vec2(-dir.y(), dir.x()));
      if (i + 1 < sub.size()) {
        const int G = L + 1;
        const char* gc = svg_detail::layer_colour(G);
        const Region& r = regions[i];
        if (sampler_radius > 0)
          band += region_shape(r, sampler_radius, std::string("fill=\"") + gc + "\" fill-opacity=\"0.13\"");
        path += region_shape(
            r, 0.0,
            std::string("fill=\"none\" stroke=\"") + gc + "\" stroke-width=\"2.5\" stroke-dasharray=\"5 3\"");
        const double rad =
            (r.kind == Region::Kind::Circle ? r.radius : 0.5 * (r.max - r.min).norm()) * scale_;
        place_label("L" + std::to_string(G), px(r.center.x()), py(r.center.y()), rad + 3, 12, gc, false,
                    Vec2(0, 1));
      }
    }
    legend(Z::Lead,
           std::string("<path d=\"M0 0 h10\" stroke=\"") + svg_detail::layer_colour(0) +
               "\" stroke-width=\"2.5\"/><path d=\"M12 0 h10\" stroke=\"" + svg_detail::layer_colour(2) +
               "\" stroke-width=\"2.5\"/>",
           "lead path, sub-path layers L0, L2, ...");
    if (sub.size() > 1)
      legend(Z::Lead,
             std::string("<circle cx=\"11\" cy=\"0\" r=\"6\" fill=\"none\" stroke=\"") +
                 svg_detail::layer_colour(1) + "\" stroke-width=\"2\" stroke-dasharray=\"4 2\"/>",
             "goal layers L1, L3, ... (" + std::to_string(lead.num_layers()) + " layers)");
    if (sampler_radius > 0)
      legend(Z::Sampler,
             std::string("<path d=\"M0 0 h22\" stroke=\"") + svg_detail::layer_colour(0) +
                 "\" stroke-opacity=\"0.3\" stroke-width=\"10\"/>",
             "sampler band s_r = " + svg_detail::label_num(sampler_radius) + " m");
  }

  /// add_tree's default bound on drawn tree edges: a picture of the paper's experiment 2 stays well under
  /// 300 KB (800 edges of at most 20 segments at about 16 bytes each is at most ~260 KB).
  static constexpr std::size_t kDefaultTreeEdges = 800;
  /// add_tree's bound meaning "draw every edge".
  static constexpr std::size_t kAllTreeEdges = std::numeric_limits<std::size_t>::max();

  /// Tree edges as light thin lines, at most `max_edges` of them (0 = none). An edge is a chain of
  /// consecutive segments (each continuing the previous one, as LayeredSst::edges() writes a node's
  /// edge); when there are more chains than `max_edges`, exactly `max_edges` of them, evenly spread
  /// over the list (chain i is kept when floor((i + 1) m / n) > floor(i m / n)), are drawn whole, the
  /// others left out, and the legend says how many were drawn. Deterministic: the same segments give
  /// the same picture. Returns the number of chains drawn.
  std::size_t add_tree(std::span<const std::pair<Vec2, Vec2>> segments,
                       std::size_t max_edges = kDefaultTreeEdges) {
    using svg_detail::f;
    if (segments.empty() || max_edges == 0) return 0;
    // Chain boundaries: segment k starts a chain unless it continues segment k - 1.
    std::size_t chains = 0;
    for (std::size_t k = 0; k < segments.size(); ++k)
      if (k == 0 || segments[k - 1].second != segments[k].first) ++chains;
    const std::size_t keep = std::min(chains, max_edges);
    // floor(i m / n); i m <= n^2 cannot overflow (n segments of 32 bytes each fit in memory: n < 2^32).
    auto slot = [&](std::size_t i) { return i * keep / chains; };
    std::string d;
    d.reserve(std::min(segments.size(), keep * 24) * 16);
    std::size_t chain = 0, drawn = 0;
    bool drawing = false;
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const auto& [a, b] = segments[k];
      if (k == 0 || segments[k - 1].second != a) {
        if (k > 0) ++chain;
        drawing = slot(chain + 1) > slot(chain);
        if (drawing) {
          ++drawn;
          // Chained segments share their points (a tree edge is many integration steps): half the
          // bytes of a move per segment.
          svg_detail::append(d, "M", f(px(a.x())), " ", f(py(a.y())));
        }
      }
      if (drawing) svg_detail::append(d, "L", f(px(b.x())), " ", f(py(b.y())));
    }
    layer(Z::Tree) += "<path d=\"" + d +
                      "\" fill=\"none\" stroke=\"#78909c\" stroke-opacity=\"0.5\" stroke-width=\"0.6\"/>\n";
    std::string label = tree_label_.empty() ? "search tree" : tree_label_;
    if (drawn < chains)
      label += ", " + std::to_string(drawn) + " of " + std::to_string(chains) + " edges drawn";
    legend(Z::Tree, "<path d=\"M0 0 h22\" stroke=\"#78909c\" stroke-width=\"1\"/>", label);
    return drawn;
  }

  /// A trajectory coloured by time, with a colour bar; `times` has one entry per point (or is empty).
  void add_trajectory(std::span<const Vec2> points, std::span<const double> times) {
    using svg_detail::f;
    if (points.size() < 2) return;
    const bool timed = times.size() == points.size();
    const double t0 = timed ? times.front() : 0.0;
    const double t1 = timed ? times.back() : 1.0;
    const double span = t1 > t0 ? t1 - t0 : 1.0;
    std::string& g = layer(Z::Trajectory);
    // White casing so the line reads over the tree and bands.
    g += "<path d=\"" + polyline_d(std::vector<Vec2>(points.begin(), points.end())) +
         "\" fill=\"none\" stroke=\"white\" stroke-width=\"5\" stroke-linecap=\"round\" "
         "stroke-linejoin=\"round\"/>\n";
    // Runs of samples in the same one of 64 colour bins become one polyline.
    constexpr int kBins = 64;
    std::size_t i = 0;
    while (i + 1 < points.size()) {
      const double u = timed ? (0.5 * (times[i] + times[i + 1]) - t0) / span
                             : static_cast<double>(i) / static_cast<double>(points.size() - 1);
      const int bin = std::clamp(static_cast<int>(u * kBins), 0, kBins - 1);
      std::size_t j = i + 1;
      while (j + 1 < points.size()) {
        const double v = timed ? (0.5 * (times[j] + times[j + 1]) - t0) / span
                               : static_cast<double>(j) / static_cast<double>(points.size() - 1);
        if (std::clamp(static_cast<int>(v * kBins), 0, kBins - 1) != bin) break;
        ++j;
      }
      std::string d = "M" + f(px(points[i].x())) + " " + f(py(points[i].y()));
      for (std::size_t k = i + 1; k <= j; ++k)
        svg_detail::append(d, "L", f(px(points[k].x())), " ", f(py(points[k].y())));
      g += "<path d=\"" + d + "\" fill=\"none\" stroke=\"" + svg_detail::viridis((bin + 0.5) / kBins) +
           "\" stroke-width=\"3\" stroke-linecap=\"round\" stroke-linejoin=\"round\"/>\n";
      i = j;
    }
    colour_bar_ = timed ? std::optional<std::pair<double, double>>({t0, t1}) : std::nullopt;
    legend(Z::Trajectory,
           "<path d=\"M0 0 h22\" stroke=\"" + svg_detail::viridis(0.3) + "\" stroke-width=\"3\"/>",
           timed ? "trajectory, coloured by time" : "trajectory");
  }

  /// The start pose: a disc with an arrow along `heading` (rad).
  void add_start(const Vec2& p, double heading = 0.0) {
    using svg_detail::f;
    const double x = px(p.x()), y = py(p.y());
    const double c = std::cos(heading), s = -std::sin(heading);  // y down
    std::string& g = layer(Z::Start);
    g += "<line x1=\"" + f(x) + "\" y1=\"" + f(y) + "\" x2=\"" + f(x + 16 * c) + "\" y2=\"" + f(y + 16 * s) +
         "\" stroke=\"#000\" stroke-width=\"2\"/>\n";
    g += "<path d=\"M" + f(x + 20 * c) + " " + f(y + 20 * s) + "L" + f(x + 12 * c - 5 * s) + " " +
         f(y + 12 * s + 5 * c) + "L" + f(x + 12 * c + 5 * s) + " " + f(y + 12 * s - 5 * c) +
         "Z\" fill=\"#000\"/>\n";
    g += "<circle cx=\"" + f(x) + "\" cy=\"" + f(y) +
         "\" r=\"5\" fill=\"#fff\" stroke=\"#000\" stroke-width=\"2\"/>\n";
    place_label("start", x, y, 8, 12, "#000", true, Vec2(-s, c));
    legend(Z::Start,
           "<circle cx=\"6\" cy=\"0\" r=\"5\" fill=\"#fff\" stroke=\"#000\" stroke-width=\"2\"/>"
           "<path d=\"M11 0 h9\" stroke=\"#000\" stroke-width=\"2\"/>",
           "start pose");
  }

  /// A free text note in the legend panel (e.g. the visiting order).
  void add_note(std::string text) { notes_.push_back(std::move(text)); }

  /// The whole SVG document.
  std::string str() const {
    using svg_detail::escape;
    using svg_detail::f;
    const double w = (hi_.x() - lo_.x()) * scale_;
    const double h = (hi_.y() - lo_.y()) * scale_;
    const double panel_x = kLeft + w + 24;
    const double width = panel_x + kPanel;
    double legend_h = 30.0 + 22.0 * static_cast<double>(legend_.size()) +
                      18.0 * static_cast<double>(notes_.size()) + (colour_bar_ ? 90.0 : 0.0);
    const double height = std::max(top() + h + kBottom, top() + legend_h + 20);
    std::string out;
    out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + f(width) + "\" height=\"" + f(height) +
           "\" viewBox=\"0 0 " + f(width) + " " + f(height) +
           "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
    out += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
    if (!title_.empty())
      out += "<text x=\"" + f(kLeft) + "\" y=\"26\" font-size=\"17\" font-weight=\"bold\" fill=\"#212121\">" +
             escape(title_) + "</text>\n";
    // Workspace area, grid and axis ticks.
    out += "<rect x=\"" + f(px(lo_.x())) + "\" y=\"" + f(py(hi_.y())) + "\" width=\"" + f(w) +
           "\" height=\"" + f(h) + "\" fill=\"#fafafa\"/>\n";
    out += grid_and_ticks();
    // Everything drawn in world coordinates is clipped to the shown rectangle (bands and trees may reach past
    // it).
    out += "<defs><clipPath id=\"lgsst-area\"><rect x=\"" + f(px(lo_.x())) + "\" y=\"" + f(py(hi_.y())) +
           "\" width=\"" + f(w) + "\" height=\"" + f(h) +
           "\"/></clipPath></defs>\n<g clip-path=\"url(#lgsst-area)\">\n";
    for (int z = 0; z < kLayers; ++z) out += layers_[static_cast<std::size_t>(z)];
    out += "</g>\n";
    out += "<rect x=\"" + f(px(lo_.x())) + "\" y=\"" + f(py(hi_.y())) + "\" width=\"" + f(w) +
           "\" height=\"" + f(h) + "\" fill=\"none\" stroke=\"#212121\" stroke-width=\"1.5\"/>\n";
    out += labels_;
    // Scale bar: 1 m, under the bottom-left corner.
    const double sy = top() + h + 46;
    out += "<g stroke=\"#212121\" stroke-width=\"2\"><path d=\"M" + f(kLeft) + " " + f(sy) + "h" + f(scale_) +
           "M" + f(kLeft) + " " + f(sy - 5) + "v10M" + f(kLeft + scale_) + " " + f(sy - 5) + "v10\"/></g>\n";
    out += "<text x=\"" + f(kLeft + scale_ + 8) + "\" y=\"" + f(sy + 4) +
           "\" font-size=\"12\" fill=\"#212121\">1 m</text>\n";
    legend_panel(out, panel_x);
    out += "</svg>\n";
    return out;
  }

  /// Writes str() to `path` through a temporary file and a rename (a failure leaves no partial file;
  /// see write_file_atomic). Throws lgsst::Error naming the path.
  void write(const std::string& path) const { write_file_atomic(path, str()); }

 private:
  /// The legend panel at x = panel_x: entries, notes and, when set, the time colour bar.
  void legend_panel(std::string& out, double panel_x) const {
    using svg_detail::escape;
    using svg_detail::f;
    double y = top() + 8;
    out += "<text x=\"" + f(panel_x) + "\" y=\"" + f(y) +
           "\" font-size=\"13\" font-weight=\"bold\" fill=\"#212121\">Legend</text>\n";
    y += 22;
    for (const auto& e : sorted_legend()) {
      out += "<g transform=\"translate(" + f(panel_x) + "," + f(y - 4) + ")\">" + e.symbol + "</g>";
      out += "<text x=\"" + f(panel_x + 30) + "\" y=\"" + f(y) + "\" font-size=\"12\" fill=\"#212121\">" +
             escape(e.text) + "</text>\n";
      y += 22;
    }
    for (const auto& n : notes_) {
      out += "<text x=\"" + f(panel_x) + "\" y=\"" + f(y) + "\" font-size=\"12\" fill=\"#424242\">" +
             escape(n) + "</text>\n";
      y += 18;
    }
    if (colour_bar_) colour_bar(out, panel_x, y);
  }

  /// The colour bar of trajectory time under the legend (y: the top of its title), with round ticks.
  void colour_bar(std::string& out, double panel_x, double y) const {
    using svg_detail::f;
    y += 10;
    const double bw = kPanel - 60;
    out += "<text x=\"" + f(panel_x) + "\" y=\"" + f(y) +
           "\" font-size=\"12\" fill=\"#212121\">time along the trajectory (s)</text>\n";
    y += 8;
    out += "<defs><linearGradient id=\"lgsst-time\" x1=\"0\" x2=\"1\" y1=\"0\" y2=\"0\">";
    for (int k = 0; k <= 8; ++k)
      out += "<stop offset=\"" + f(k / 8.0) + "\" stop-color=\"" + svg_detail::viridis(k / 8.0) + "\"/>";
    out += "</linearGradient></defs>\n";
    out += "<rect x=\"" + f(panel_x) + "\" y=\"" + f(y) + "\" width=\"" + f(bw) +
           "\" height=\"14\" fill=\"url(#lgsst-time)\" stroke=\"#616161\"/>\n";
    const auto [t0, t1] = *colour_bar_;
    // Round tick values: a step of 1, 2 or 5 times a power of ten giving at most 6 ticks.
    const double range = t1 > t0 ? t1 - t0 : 1.0;
    double step = std::pow(10.0, std::floor(std::log10(range)));
    for (double m : {0.2, 0.5, 1.0}) {
      if (range / (step * m) <= 6) {
        step *= m;
        break;
      }
    }
    if (range / step > 6) step *= 2;
    for (double t = std::ceil(t0 / step) * step; t <= t1 + 1e-9 * range; t += step) {
      const double x = panel_x + bw * (t - t0) / range;
      out += "<path d=\"M" + f(x) + " " + f(y + 14) + "v4\" stroke=\"#616161\"/>";
      out += "<text x=\"" + f(x) + "\" y=\"" + f(y + 30) +
             "\" font-size=\"11\" text-anchor=\"middle\" fill=\"#212121\">" +
             svg_detail::label_num(std::abs(t) < 1e-12 * range ? 0.0 : t) + "</text>\n";
    }
  }

  enum class Z : int {
    Inflated,
    Obstacles,
    Propagation,
    Sampler,
    Tree,
    KeepOut,
    Goals,
    Lead,
    Trajectory,
    Start,
    Count
  };
  static constexpr int kLayers = static_cast<int>(Z::Count);
  static constexpr double kLeft = 48;
  static constexpr double kBottom = 64;
  static constexpr double kPanel = 300;
  // Fixed (not dependent on the title): add_* calls may come before set_title.
  static constexpr double top() noexcept { return 44.0; }

  struct LegendEntry {
    Z z;
    std::string symbol;
    std::string text;
  };
  struct Box {
    double x0, y0, x1, y1;
  };

  /// The keep-out layer, with the hatch pattern defined once.
  std::string& keep_out_layer() {
    std::string& g = layer(Z::KeepOut);
    if (g.empty())
      g += "<defs><pattern id=\"keepout\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\" "
           "patternTransform=\"rotate(45)\"><rect width=\"6\" height=\"6\" fill=\"#ffcdd2\" "
           "fill-opacity=\"0.6\"/><path d=\"M0 0 v6\" stroke=\"#e53935\" stroke-width=\"1.5\"/>"
           "</pattern></defs>\n";
    return g;
  }

  std::string& layer(Z z) { return layers_[static_cast<std::size_t>(z)]; }

  /// A goal-style region (disc or box) as one SVG element with the given attributes.
  std::string region_shape(const Region& r, const std::string& style) const {
    using svg_detail::f;
    if (r.kind == Region::Kind::Polygon) {
      std::string pts;
      for (const Vec2& v : r.polygon_vertices()) pts += f(px(v.x())) + "," + f(py(v.y())) + " ";
      return "<polygon points=\"" + pts + "\" " + style + "/>\n";
    }
    if (r.kind == Region::Kind::Circle)
      return "<circle cx=\"" + f(px(r.center.x())) + "\" cy=\"" + f(py(r.center.y())) + "\" r=\"" +
             f(r.radius * scale_) + "\" " + style + "/>\n";
    return "<rect x=\"" + f(px(r.min.x())) + "\" y=\"" + f(py(r.max.y())) + "\" width=\"" +
           f((r.max.x() - r.min.x()) * scale_) + "\" height=\"" + f((r.max.y() - r.min.y()) * scale_) +
           "\" " + style + "/>\n";
  }

  void legend(Z z, std::string symbol, std::string text) {
    for (const auto& e : legend_)
      if (e.text == text) return;
    legend_.push_back({z, std::move(symbol), std::move(text)});
  }
  std::vector<LegendEntry> sorted_legend() const {
    std::vector<LegendEntry> v = legend_;
    std::stable_sort(v.begin(), v.end(), [](const LegendEntry& a, const LegendEntry& b) {
      return static_cast<int>(a.z) > static_cast<int>(b.z);  // topmost drawing first
    });
    return v;
  }

  std::string polyline_d(const std::vector<Vec2>& pts) const {
    using svg_detail::f;
    std::string d;
    for (std::size_t i = 0; i < pts.size(); ++i)
      svg_detail::append(d, i == 0 ? "M" : "L", f(px(pts[i].x())), " ", f(py(pts[i].y())));
    if (pts.size() == 1) d += "h0.01";
    return d;
  }

  /// The point at half the length of a polyline and the unit direction there (world coordinates).
  static std::pair<Vec2, Vec2> midpoint(const std::vector<Vec2>& pts) {
    double total = 0;
    for (std::size_t i = 1; i < pts.size(); ++i) total += (pts[i] - pts[i - 1]).norm();
    double half = 0.5 * total;
    for (std::size_t i = 1; i < pts.size(); ++i) {
      const double l = (pts[i] - pts[i - 1]).norm();
      if (half <= l && l > 0)
        return {pts[i - 1] + (pts[i] - pts[i - 1]) * (half / l), (pts[i] - pts[i - 1]) / l};
      half -= l;
    }
    return {pts.front(), Vec2(1, 0)};
  }

  std::string region_shape(const Region& r, double grow, const std::string& style) const {
    using svg_detail::f;
    // A polygon's goal layer is its bounding box (geometric/lead_path.hpp): draw what the planner uses.
    if (r.kind == Region::Kind::Polygon) return region_shape(Region::box(r.min, r.max), grow, style);
    if (r.kind == Region::Kind::Circle)
      return "<circle cx=\"" + f(px(r.center.x())) + "\" cy=\"" + f(py(r.center.y())) + "\" r=\"" +
             f((r.radius + grow) * scale_) + "\" " + style + "/>\n";
    return "<rect x=\"" + f(px(r.min.x() - grow)) + "\" y=\"" + f(py(r.max.y() + grow)) + "\" width=\"" +
           f((r.max.x() - r.min.x() + 2 * grow) * scale_) + "\" height=\"" +
           f((r.max.y() - r.min.y() + 2 * grow) * scale_) + "\" rx=\"" + f(grow * scale_) + "\" " + style +
           "/>\n";
  }

  /// An obstacle (grown by `grow`: exact rounded shapes for boxes and circles, a stroked outline for
  /// polygons).
  std::string shape_path(const world::Shape& s, double grow, const std::string& style) const {
    using svg_detail::f;
    if (const auto* b = std::get_if<world::Box>(&s))
      return "<rect x=\"" + f(px(b->min.x() - grow)) + "\" y=\"" + f(py(b->max.y() + grow)) + "\" width=\"" +
             f((b->max.x() - b->min.x() + 2 * grow) * scale_) + "\" height=\"" +
             f((b->max.y() - b->min.y() + 2 * grow) * scale_) + "\" rx=\"" + f(grow * scale_) + "\" " +
             style + "/>\n";
    if (const auto* c = std::get_if<world::Circle>(&s))
      return "<circle cx=\"" + f(px(c->center.x())) + "\" cy=\"" + f(py(c->center.y())) + "\" r=\"" +
             f((c->radius + grow) * scale_) + "\" " + style + "/>\n";
    const auto& pts = std::get<world::Polygon>(s).points;
    std::string d = polyline_d(pts) + "Z";
    if (grow <= 0) return "<path d=\"" + d + "\" " + style + "/>\n";
    // The Minkowski sum's outline: the polygon stroked with a round join at twice the radius.
    return "<path d=\"" + d + "\" fill=\"none\" stroke=\"#616161\" stroke-opacity=\"0.2\" stroke-width=\"" +
           f(2 * grow * scale_) + "\" stroke-linejoin=\"round\"/>\n";
  }

  /// Light grid lines every `step` metres and tick labels along the bottom and left edges.
  std::string grid_and_ticks() const {
    using svg_detail::f;
    const double extent = std::max(hi_.x() - lo_.x(), hi_.y() - lo_.y());
    double step = 1.0;
    for (double s : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}) {
      step = s;
      if (extent / s <= 14) break;
    }
    std::string grid, text;
    for (double x = std::ceil(lo_.x() / step) * step; x <= hi_.x() + 1e-9; x += step) {
      svg_detail::append(grid, "M", f(px(x)), " ", f(py(lo_.y())), "V", f(py(hi_.y())));
      text += "<text x=\"" + f(px(x)) + "\" y=\"" + f(py(lo_.y()) + 16) +
              "\" font-size=\"11\" text-anchor=\"middle\" fill=\"#616161\">" + svg_detail::label_num(x) +
              "</text>";
    }
    for (double y = std::ceil(lo_.y() / step) * step; y <= hi_.y() + 1e-9; y += step) {
      svg_detail::append(grid, "M", f(px(lo_.x())), " ", f(py(y)), "H", f(px(hi_.x())));
      text += "<text x=\"" + f(px(lo_.x()) - 6) + "\" y=\"" + f(py(y) + 4) +
              "\" font-size=\"11\" text-anchor=\"end\" fill=\"#616161\">" + svg_detail::label_num(y) +
              "</text>";
    }
    text += "<text x=\"" + f(px(hi_.x())) + "\" y=\"" + f(py(lo_.y()) + 32) +
            "\" font-size=\"11\" text-anchor=\"end\" fill=\"#616161\">x (m)</text>";
    text += "<text x=\"" + f(px(lo_.x()) - 6) + "\" y=\"" + f(py(hi_.y()) - 6) +
            "\" font-size=\"11\" text-anchor=\"end\" fill=\"#616161\">y (m)</text>";
    return "<path d=\"" + grid + "\" stroke=\"#e0e0e0\" stroke-width=\"1\"/>\n" + text + "\n";
  }

  /// Places a text label near (x, y) (pixels), at distance `gap`, trying directions (the preferred one
  /// first) until its box overlaps no earlier label; drawn with a white halo.
  void place_label(const std::string& text, double x, double y, double gap, double size, const char* colour,
                   bool bold, Vec2 preferred = Vec2(0.7071, -0.7071)) {
    using svg_detail::f;
    // Rough text extent: 0.6 em per character (UTF-8 continuation bytes do not count).
    std::size_t chars = 0;
    for (char c : text) chars += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
    const double tw = 0.62 * size * static_cast<double>(chars) + 2;
    const double th = size + 2;
    preferred.y() = -preferred.y();  // callers pass world directions (y up)
    if (preferred.squaredNorm() == 0) preferred = Vec2(1, 0);
    preferred.normalize();
    const double base = std::atan2(preferred.y(), preferred.x());
    Box chosen{};
    bool found = false;
    for (double extra : {0.0, 1.0, 2.5}) {
      for (int k = 0; k < 16 && !found; ++k) {
        // Alternate around the preferred direction: 0, +22.5, -22.5, +45, ...
        const double ang = base + ((k % 2) ? 1 : -1) * ((k + 1) / 2) * (std::numbers::pi / 8);
        const double d = gap + extra * size;
        const double cx = x + (d + 0.5 * tw * std::abs(std::cos(ang))) * std::cos(ang);
        const double cy = y + (d + 0.5 * th * std::abs(std::sin(ang))) * std::sin(ang);
        const Box b{cx - tw / 2, cy - th / 2, cx + tw / 2, cy + th / 2};
        bool clash = false;
        for (const auto& o : placed_)
          if (b.x0 < o.x1 && o.x0 < b.x1 && b.y0 < o.y1 && o.y0 < b.y1) {
            clash = true;
            break;
          }
        if (!clash) {
          chosen = b;
          found = true;
        }
      }
      if (found) break;
    }
    if (!found) {
      const double cx = x + (gap + 0.5 * tw) * preferred.x(), cy = y + (gap + 0.5 * th) * preferred.y();
      chosen = {cx - tw / 2, cy - th / 2, cx + tw / 2, cy + th / 2};
    }
    placed_.push_back(chosen);
    labels_ +=
        "<text x=\"" + f(0.5 * (chosen.x0 + chosen.x1)) + "\" y=\"" + f(chosen.y1 - 0.28 * size) +
        "\" font-size=\"" + f(size) + "\" text-anchor=\"middle\"" + (bold ? " font-weight=\"bold\"" : "") +
        " fill=\"" + colour +
        "\" stroke=\"#ffffff\" stroke-width=\"3.5\" stroke-linejoin=\"round\" paint-order=\"stroke\">" +
        svg_detail::escape(text) + "</text>\n";
  }

  Vec2 lo_, hi_;
  double scale_ = 1.0;
  std::string title_;
  std::string tree_label_;
  std::array<std::string, static_cast<std::size_t>(Z::Count)> layers_{};
  std::string labels_;
  std::vector<Box> placed_;
  std::vector<LegendEntry> legend_;
  std::vector<std::string> notes_;
  std::optional<std::pair<double, double>> colour_bar_;
};

}  // namespace lgsst::io
