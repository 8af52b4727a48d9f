#pragma once
/// \file The room a steered model needs to turn onto a bearing (the models' turn_room(); used by
/// LG-SST-STL's r_prop test near the start, kinodynamic/guidance.hpp).

#include <lgsst/core/geometry.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace lgsst::dynamics::detail {

/// How far from where it starts a vehicle that turns on circles of radius `radius` gets while it
/// turns by `turn` radians (|turn| <= pi) the short way: the chord 2 R sin(|turn| / 2), the farthest
/// point of the arc. 0 for no turn; an infinite radius (no turn that way) gives infinity otherwise.
inline double turn_room_on_circles(double radius, double turn) noexcept {
  const double s = std::sin(std::min(std::abs(turn), std::numbers::pi) / 2);
  return s > 0 ? 2.0 * radius * s : 0.0;
}

/// turn_room for a vehicle heading `heading` that turns left on circles of radius `left` and right on
/// circles of radius `right` (infinite where it cannot turn that way): the chord of the turn towards
/// `bearing` the short way round, or, when it cannot turn that way, the diameter of the long way
/// round the other (more than half a circle). Where the long way is the more compact (a car that
/// steers tighter to one side), its diameter is less than the short way's chord, so the short way's
/// room holds both and the tree takes whichever the obstacles and the specification leave open.
/// Taking the smaller of the two committed it to the long way, and a keep-out beside the start
/// blocked every guided tree (docs/benchmarks.md, "Both ways round"). 0 when the vehicle cannot turn
/// at all (no room helps it).
inline double turn_room_two_sides(double heading, double bearing, double left, double right) noexcept {
  const double phi = wrap_angle(bearing - heading);  // > 0: a left (counter-clockwise) turn
  const double near_side = phi >= 0 ? left : right, far_side = phi >= 0 ? right : left;
  const double short_way = turn_room_on_circles(near_side, phi);
  const double room = std::isfinite(short_way) ? short_way : 2.0 * far_side;
  return std::isfinite(room) ? room : 0.0;
}

/// L / tan(steer) for a steering bound (infinite unless steer turns that way, i.e. steer * sign > 0).
inline double steering_radius(double wheelbase, double steer, double sign) noexcept {
  return steer * sign > 0 ? wheelbase / std::tan(std::abs(steer)) : std::numeric_limits<double>::infinity();
}

/// turn_room of a car with wheelbase L that may drive at speeds in `speed` (its bounds, or the part of
/// them the specification allows): forwards (vmax > 0) its motion is its heading, turning left on the
/// upper steering bound; backwards (vmin < 0) its motion points against the heading and turns left on
/// the lower bound. The smaller room of the directions it drives at half the other's top speed or
/// more: a car that backs at a quarter of its forward speed turns round and drives, as its unguided
/// tree does, rather than back along the whole lead path (docs/benchmarks.md, "Backing slowly").
/// 0 if it cannot turn, or cannot move.
inline double car_turn_room(double heading, double bearing, double wheelbase,
                            const std::array<double, 2>& speed,
                            const std::array<double, 2>& steering) noexcept {
  const double upper = steering_radius(wheelbase, steering[1], 1.0);  // forwards: left
  const double lower = steering_radius(wheelbase, steering[0], -1.0);
  const double ahead = std::max(speed[1], 0.0), back = std::max(-speed[0], 0.0);
  double room = std::numeric_limits<double>::infinity();
  if (ahead > 0 && ahead >= 0.5 * back) room = turn_room_two_sides(heading, bearing, upper, lower);
  if (back > 0 && back >= 0.5 * ahead)
    room = std::min(room, turn_room_two_sides(heading + std::numbers::pi, bearing, lower, upper));
  return std::isfinite(room) ? room : 0.0;
}

/// The speeds of `bounds` inside `allowed` ([lo, hi], possibly infinite); {0, 0} when none is.
inline std::array<double, 2> usable_speed(const std::array<double, 2>& bounds,
                                          const std::array<double, 2>& allowed) noexcept {
  const double lo = std::max(bounds[0], allowed[0]), hi = std::min(bounds[1], allowed[1]);
  return lo <= hi ? std::array<double, 2>{lo, hi} : std::array<double, 2>{0.0, 0.0};
}

}  // namespace lgsst::dynamics::detail
