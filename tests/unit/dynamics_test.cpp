#include <lgsst/core/error.hpp>
#include <lgsst/core/random.hpp>
#include <lgsst/dynamics/dynamics.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "catch.hpp"

using lgsst::IntegrationMethod;
using lgsst::kInf;
using lgsst::Rng;
using lgsst::dynamics::Ackermann;
using lgsst::dynamics::SecondOrderCar;
using lgsst::dynamics::Unicycle;

namespace {

constexpr double kPi = std::numbers::pi;

template <class D>
D make_model();
template <>
Ackermann make_model<Ackermann>() {
  return Ackermann(0.4, {0.0, 1.5}, {-0.5, 0.5});
}
template <>
Unicycle make_model<Unicycle>() {
  return Unicycle({-0.5, 1.5}, {-1.0, 1.0});
}
template <>
SecondOrderCar make_model<SecondOrderCar>() {
  return SecondOrderCar(0.4, {-0.5, 2.0}, {-0.6, 0.6}, {-1.0, 1.0}, {-0.5, 0.5});
}

/// A random state strictly inside the model's state bounds, and a random admissible control.
template <class D>
typename D::State random_state(const D& d, Rng& rng) {
  typename D::State x;
  for (int i = 0; i < D::kStateDim; ++i) x[i] = rng.uniform(-3.0, 3.0);
  x[2] = rng.uniform(-kPi, kPi);
  if constexpr (std::is_same_v<D, SecondOrderCar>) {
    x[3] = rng.uniform(d.speed()[0] + 0.6, d.speed()[1] - 0.6);
    x[4] = rng.uniform(d.steering()[0] + 0.3, d.steering()[1] - 0.3);
  }
  (void)d;
  return x;
}

template <class D>
typename D::Control random_control(const D& d, Rng& rng, double shrink = 1.0) {
  typename D::Control u;
  const typename D::Control lo = d.control_lower();
  const typename D::Control hi = d.control_upper();
  for (int i = 0; i < D::kControlDim; ++i) {
    const double mid = 0.5 * (lo[i] + hi[i]);
    const double half = 0.5 * (hi[i] - lo[i]) * shrink;
    u[i] = rng.uniform(mid - half, mid + half);
  }
  return u;
}

/// Max-norm difference with angle coordinates compared modulo 2 pi.
template <class D>
double state_error(const D& d, const typename D::State& a, const typename D::State& b) {
  double e = 0.0;
  for (int i = 0; i < D::kStateDim; ++i) {
    const double diff = d.is_angle(i) ? lgsst::wrap_angle(a[i] - b[i]) : a[i] - b[i];
    e = std::max(e, std::abs(diff));
  }
  return e;
}

template <class D>
typename D::State simulate(const D& d, IntegrationMethod m, typename D::State x, const typename D::Control& u,
                           double h, int steps) {
  for (int i = 0; i < steps; ++i) x = lgsst::integrate_step(d, m, x, u, h);
  return x;
}

}  // namespace

TEMPLATE_TEST_CASE("Dynamics conformance: names, bounds, derivative, position", "[dynamics]", Ackermann,
                   Unicycle, SecondOrderCar) {
  static_assert(lgsst::Dynamics<TestType>);
  const auto d = make_model<TestType>();
  const auto names = d.state_names();
  REQUIRE(names.size() == static_cast<std::size_t>(TestType::kStateDim));
  REQUIRE(d.control_names().size() == static_cast<std::size_t>(TestType::kControlDim));
  REQUIRE(names[0] == "x");
  REQUIRE(names[1] == "y");
  REQUIRE(names[2] == "theta");
  std::set<std::string_view> unique(names.begin(), names.end());
  unique.insert(d.control_names().begin(), d.control_names().end());
  REQUIRE(unique.size() == static_cast<std::size_t>(TestType::kStateDim + TestType::kControlDim));
  const typename TestType::Control lo = d.control_lower();
  const typename TestType::Control hi = d.control_upper();
  for (int i = 0; i < TestType::kControlDim; ++i) REQUIRE(lo[i] <= hi[i]);
  int angles = 0;
  for (int i = 0; i < TestType::kStateDim; ++i) angles += d.is_angle(i);
  REQUIRE(angles == TestType::kAngleCount);
  REQUIRE(d.is_angle(2));
  REQUIRE(d.max_speed() > 0.0);

  Rng rng(3);
  for (int k = 0; k < 200; ++k) {
    const auto x = random_state(d, rng);
    const auto u = random_control(d, rng);
    const typename TestType::State f = d.derivative(x, u);
    REQUIRE(f.allFinite());
    // Planar speed never exceeds max_speed (deadline pruning relies on it).
    REQUIRE(f.template head<2>().norm() <= d.max_speed() + 1e-12);
    REQUIRE(d.position(x) == x.template head<2>());
  }
}

TEMPLATE_TEST_CASE("Dynamics conformance: RK4 is 4th order, Euler 1st order", "[dynamics]", Ackermann,
                   Unicycle, SecondOrderCar) {
  const auto d = make_model<TestType>();
  Rng rng(11);
  const double T = 4.0;
  for (int trial = 0; trial < 5; ++trial) {
    const auto x0 = random_state(d, rng);
    // Controls in the middle of their range so the second-order car stays clear of its saturation.
    auto u = random_control(d, rng, std::is_same_v<TestType, SecondOrderCar> ? 0.1 : 0.5);
    if constexpr (std::is_same_v<TestType, Ackermann>) u[0] = std::max(u[0], 0.5);  // turn noticeably
    const auto ref = simulate(d, IntegrationMethod::Rk4, x0, u, T / 8192, 8192);
    // RK4: halving h divides the error by ~16.
    const double e1 = state_error(d, simulate(d, IntegrationMethod::Rk4, x0, u, T / 20, 20), ref);
    const double e2 = state_error(d, simulate(d, IntegrationMethod::Rk4, x0, u, T / 40, 40), ref);
    INFO("trial " << trial << " rk4 errors " << e1 << " " << e2);
    REQUIRE(e1 > 1e-12);  // not trivially exact, and far above rounding
    REQUIRE(e1 / e2 > 12.0);
    REQUIRE(e1 / e2 < 20.0);
    // Euler: halving h halves the error.
    const double f1 = state_error(d, simulate(d, IntegrationMethod::Euler, x0, u, T / 512, 512), ref);
    const double f2 = state_error(d, simulate(d, IntegrationMethod::Euler, x0, u, T / 1024, 1024), ref);
    INFO("euler errors " << f1 << " " << f2);
    REQUIRE(f1 / f2 > 1.8);
    REQUIRE(f1 / f2 < 2.2);
  }
}

TEMPLATE_TEST_CASE("Dynamics conformance: integrate writes every step and wraps angles", "[dynamics]",
                   Ackermann, Unicycle, SecondOrderCar) {
  const auto d = make_model<TestType>();
  Rng rng(21);
  using State = typename TestType::State;
  for (auto method : {IntegrationMethod::Rk4, IntegrationMethod::Euler}) {
    auto x0 = random_state(d, rng);
    typename TestType::Control u = d.control_upper();  // fastest turn: theta wraps within the horizon
    std::vector<State> out(400);
    lgsst::integrate(d, method, x0, u, 0.05, 400, out.data());
    State x = x0;
    lgsst::EdgeIntegrator<TestType> edge(d, method, x0, u, 0.05);
    for (int i = 0; i < 400; ++i) {
      x = lgsst::integrate_step(d, method, x, u, 0.05);
      REQUIRE(out[i] == edge.next());  // bit-identical to the planner's edge integration
      // and to stepping one at a time up to rounding (a model's own stepper shares work across steps)
      REQUIRE(state_error(d, out[i], x) < 1e-12);
      REQUIRE(out[i][2] >= -kPi);
      REQUIRE(out[i][2] < kPi);
    }
    std::vector<State> out2(400);
    lgsst::dynamics::integrate(d, method, x0, u, 0.05, std::span<State>(out2));
    REQUIRE(out2 == out);
    // Unnormalized start angles are wrapped by the first step.
    x0[2] += 6 * kPi;
    const State y = lgsst::integrate_step(d, method, x0, u, 0.05);
    REQUIRE(y[2] == Approx(out[0][2]).margin(1e-9));
  }
  State x0 = State::Zero();
  const typename TestType::Control u = d.control_lower();
  CHECK_THROWS_AS(lgsst::integrate_step(d, IntegrationMethod::Rk4, x0, u, 0.0), lgsst::InvalidArgument);
  CHECK_THROWS_AS(lgsst::integrate_step(d, IntegrationMethod::Rk4, x0, u, -0.1), lgsst::InvalidArgument);
  CHECK_THROWS_AS(
      lgsst::integrate_step(d, IntegrationMethod::Rk4, x0, u, std::numeric_limits<double>::quiet_NaN()),
      lgsst::InvalidArgument);
  CHECK_THROWS_AS(lgsst::integrate(d, IntegrationMethod::Rk4, x0, u, 0.1, -1, static_cast<State*>(nullptr)),
                  lgsst::InvalidArgument);
  CHECK_THROWS_AS(lgsst::integrate(d, IntegrationMethod::Rk4, x0, u, 0.1, 3, static_cast<State*>(nullptr)),
                  lgsst::InvalidArgument);
  CHECK_NOTHROW(lgsst::integrate(d, IntegrationMethod::Rk4, x0, u, 0.1, 0, static_cast<State*>(nullptr)));
}

TEST_CASE("Ackermann: straight line and constant-turn circle", "[dynamics]") {
  const double L = 0.4;
  const Ackermann car(L, {0.0, 1.5}, {-0.5, 0.5});
  // Straight: steer = 0 moves along theta at speed v (RK4 exact for this).
  const Ackermann::State x0(1.0, 2.0, 0.7);
  const auto xs = simulate(car, IntegrationMethod::Rk4, x0, Ackermann::Control(1.2, 0.0), 0.05, 40);
  CHECK(xs[0] == Approx(1.0 + 1.2 * 2.0 * std::cos(0.7)));
  CHECK(xs[1] == Approx(2.0 + 1.2 * 2.0 * std::sin(0.7)));
  CHECK(xs[2] == Approx(0.7));
  // Turning: the car stays on the circle of radius L / tan(steer) around its instantaneous centre.
  for (double steer : {0.3, -0.45}) {
    const double v = 1.0;
    const double R = L / std::tan(steer);  // signed: negative turns right
    const lgsst::Vec2 c = x0.head<2>() + R * lgsst::Vec2(-std::sin(x0[2]), std::cos(x0[2]));
    Ackermann::State x = x0;
    const double h = 0.01;
    for (int i = 1; i <= 300; ++i) {
      x = lgsst::integrate_step(car, IntegrationMethod::Rk4, x, Ackermann::Control(v, steer), h);
      REQUIRE((x.head<2>() - c).norm() == Approx(std::abs(R)).epsilon(1e-9));
      REQUIRE(lgsst::wrap_angle(x[2] - (x0[2] + v * std::tan(steer) / L * h * i)) ==
              Approx(0.0).margin(1e-9));
    }
  }
}

TEST_CASE("Unicycle turns on a circle of radius v / omega", "[dynamics]") {
  const Unicycle u({0.0, 2.0}, {-1.0, 1.0});
  const Unicycle::State x0(0.0, 0.0, 0.0);
  Unicycle::State x = x0;
  for (int i = 0; i < 500; ++i)
    x = lgsst::integrate_step(u, IntegrationMethod::Rk4, x, Unicycle::Control(1.0, 0.5), 0.02);
  // Centre (0, 2), radius 2; theta = 0.5 * 10 = 5 rad.
  CHECK((x.head<2>() - lgsst::Vec2(0, 2)).norm() == Approx(2.0).epsilon(1e-9));
  CHECK(x[2] == Approx(lgsst::wrap_angle(5.0)));
}

TEST_CASE("SecondOrderCar saturates speed and steering at their bounds", "[dynamics]") {
  const SecondOrderCar car(0.5, {0.0, 1.0}, {-0.4, 0.4}, {-2.0, 2.0}, {-1.0, 1.0});
  SecondOrderCar::State x = SecondOrderCar::State::Zero();
  for (int i = 0; i < 200; ++i) {
    x = lgsst::integrate_step(car, IntegrationMethod::Rk4, x, SecondOrderCar::Control(2.0, 1.0), 0.05);
    REQUIRE(x[3] <= 1.0);
    REQUIRE(x[4] <= 0.4);
  }
  CHECK(x[3] == 1.0);
  CHECK(x[4] == 0.4);
  // Saturated, it drives the Ackermann circle of radius L / tan(0.4) at speed 1.
  const Ackermann ack(0.5, {0.0, 1.0}, {-0.4, 0.4});
  const SecondOrderCar::State y0 = x;
  Ackermann::State z(x[0], x[1], x[2]);
  for (int i = 0; i < 100; ++i) {
    x = lgsst::integrate_step(car, IntegrationMethod::Rk4, x, SecondOrderCar::Control(2.0, 1.0), 0.05);
    z = lgsst::integrate_step(ack, IntegrationMethod::Rk4, z, Ackermann::Control(1.0, 0.4), 0.05);
  }
  CHECK((x.head<3>() - z).norm() == Approx(0.0).margin(1e-12));
  CHECK(y0[3] == x[3]);
  // Braking stops at vmin = 0: the car then stands still.
  for (int i = 0; i < 100; ++i)
    x = lgsst::integrate_step(car, IntegrationMethod::Rk4, x, SecondOrderCar::Control(-2.0, -1.0), 0.05);
  CHECK(x[3] == 0.0);
  CHECK(x[4] == -0.4);
  const auto stop = x;
  x = lgsst::integrate_step(car, IntegrationMethod::Rk4, x, SecondOrderCar::Control(-2.0, 0.0), 0.05);
  CHECK(x.head<3>() == stop.head<3>());
}

TEST_CASE("model constructors reject bad parameters and name the value", "[dynamics]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(Ackermann(0.0, {0, 1}, {-0.5, 0.5}),
                    Catch::Contains("wheelbase") && Catch::Contains("0"));
  CHECK_THROWS_WITH(Ackermann(-0.25, {0, 1}, {-0.5, 0.5}), Catch::Contains("-0.25"));
  CHECK_THROWS_AS(Ackermann(nan, {0, 1}, {-0.5, 0.5}), lgsst::InvalidArgument);
  CHECK_THROWS_AS(Ackermann(lgsst::kInf, {0, 1}, {-0.5, 0.5}), lgsst::InvalidArgument);
  CHECK_THROWS_WITH(Ackermann(0.4, {2, 1}, {-0.5, 0.5}),
                    Catch::Contains("speed") && Catch::Contains("[2, 1]"));
  CHECK_THROWS_AS(Ackermann(0.4, {0, nan}, {-0.5, 0.5}), lgsst::InvalidArgument);
  CHECK_THROWS_WITH(Ackermann(0.4, {0, 1}, {-0.5, 1.6}),
                    Catch::Contains("steering") && Catch::Contains("1.6"));
  CHECK_THROWS_AS(Ackermann(0.4, {0, 1}, {0.5, -0.5}), lgsst::InvalidArgument);
  CHECK_THROWS_AS(Ackermann(0.4, {0, 1}, {-kPi / 2, 0.5}), lgsst::InvalidArgument);
  CHECK_NOTHROW(Ackermann(0.4, {1, 1}, {0.0, 0.0}));  // degenerate but valid intervals
  CHECK_THROWS_AS(Unicycle({1, 0}, {-1, 1}), lgsst::InvalidArgument);
  CHECK_THROWS_WITH(Unicycle({0, 1}, {1, -1}), Catch::Contains("turn_rate"));
  CHECK_THROWS_AS(Unicycle({0, 1}, {-1, lgsst::kInf}), lgsst::InvalidArgument);
  CHECK_THROWS_AS(SecondOrderCar(0.0, {0, 1}, {-0.4, 0.4}, {-1, 1}, {-1, 1}), lgsst::InvalidArgument);
  CHECK_THROWS_AS(SecondOrderCar(0.5, {0, 1}, {-2.0, 0.4}, {-1, 1}, {-1, 1}), lgsst::InvalidArgument);
  CHECK_THROWS_WITH(SecondOrderCar(0.5, {0, 1}, {-0.4, 0.4}, {1, -1}, {-1, 1}),
                    Catch::Contains("acceleration"));
  CHECK_THROWS_WITH(SecondOrderCar(0.5, {0, 1}, {-0.4, 0.4}, {-1, 1}, {nan, 1}),
                    Catch::Contains("steering_rate"));
}

TEST_CASE("IntegrationMethod spells like the problem file", "[dynamics]") {
  CHECK(std::string(lgsst::to_string(IntegrationMethod::Rk4)) == "rk4");
  CHECK(std::string(lgsst::to_string(IntegrationMethod::Euler)) == "euler");
}

/// The classical RK4 step written out from derivative() (independent of the models' steppers).
template <class D>
typename D::State generic_rk4(const D& d, const typename D::State& x, const typename D::Control& u,
                              double h) {
  using State = typename D::State;
  const State k1 = d.derivative(x, u);
  const State k2 = d.derivative(State(x + (0.5 * h) * k1), u);
  const State k3 = d.derivative(State(x + (0.5 * h) * k2), u);
  const State k4 = d.derivative(State(x + h * k3), u);
  State next = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  d.normalize(next);
  return next;
}

TEMPLATE_TEST_CASE("Constant-turn RK4 edge steppers follow the generic RK4 for long edges", "[dynamics]",
                   Ackermann, Unicycle) {
  const auto car = make_model<TestType>();
  using State = typename TestType::State;
  using Control = typename TestType::Control;
  static_assert(
      !std::is_same_v<typename lgsst::detail::Rk4StepperOf<TestType>::type, lgsst::detail::NoStepper>);
  Rng rng(23);
  double worst = 0.0;
  const Control lo = car.control_lower(), hi = car.control_upper();
  for (int trial = 0; trial < 200; ++trial) {
    const State x0(rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-3.1, 3.1));
    const Control u(rng.uniform(lo[0], hi[0]), rng.uniform(lo[1], hi[1]));
    const double h = rng.uniform(0.001, 0.2);
    lgsst::EdgeIntegrator<TestType> edge(car, IntegrationMethod::Rk4, x0, u, h);
    State x = x0;
    for (int k = 0; k < 1000; ++k) {
      // integrate_step() is the stepper's first step: one RK4 path per model.
      REQUIRE(lgsst::integrate_step(car, IntegrationMethod::Rk4, x, u, h) ==
              typename TestType::Rk4Stepper(car, x, u, h).next());
      x = generic_rk4(car, x, u, h);
      const State y = edge.next();
      REQUIRE(std::abs(std::remainder(y[2] - x[2], 2 * M_PI)) < 1e-10);
      worst = std::max(worst, (y.template head<2>() - x.template head<2>()).norm());
    }
  }
  INFO("worst position difference " << worst);
  REQUIRE(worst < 1e-9);  // rounding only, after 1000 steps from |x|, |y| <= 50 m
  // Euler never uses the stepper: bit-identical to single steps.
  const State x0(1, 2, 3);
  const Control u = hi;
  lgsst::EdgeIntegrator<TestType> euler(car, IntegrationMethod::Euler, x0, u, 0.05);
  State x = x0;
  for (int k = 0; k < 100; ++k) {
    x = lgsst::integrate_step(car, IntegrationMethod::Euler, x, u, 0.05);
    REQUIRE(euler.next() == x);
  }
  CHECK_THROWS_AS(lgsst::EdgeIntegrator<TestType>(car, IntegrationMethod::Rk4, x0, u, 0.0),
                  lgsst::InvalidArgument);
}

TEST_CASE("Ackermann's own RK4 step equals the generic RK4 step", "[dynamics]") {
  const lgsst::dynamics::Ackermann car(0.4, {-1.0, 1.5}, {-0.5, 0.5});
  lgsst::Rng rng(17);
  for (int i = 0; i < 2000; ++i) {
    const lgsst::dynamics::Ackermann::State x(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-3.1, 3.1));
    const lgsst::dynamics::Ackermann::Control u(rng.uniform(-1, 1.5), rng.uniform(-0.5, 0.5));
    const double h = rng.uniform(0.001, 0.2);
    const auto fast = lgsst::integrate_step(car, lgsst::IntegrationMethod::Rk4, x, u, h);
    const auto k1 = car.derivative(x, u);
    const auto k2 = car.derivative(lgsst::dynamics::Ackermann::State(x + (0.5 * h) * k1), u);
    const auto k3 = car.derivative(lgsst::dynamics::Ackermann::State(x + (0.5 * h) * k2), u);
    const auto k4 = car.derivative(lgsst::dynamics::Ackermann::State(x + h * k3), u);
    lgsst::dynamics::Ackermann::State ref = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    car.normalize(ref);
    REQUIRE((fast - ref).cwiseAbs().maxCoeff() <= 1e-12);
  }
}

namespace {

// Brute force for turn_room: drives the car on either steering bound, forwards and (if it can)
// backwards, and returns the farthest it gets from its start before it moves along `bearing` (its
// heading, or against it when backwards). Each direction takes its drive that turns the short way
// round (towards the bearing), or its other drive when no steering bound turns that way; the least
// over the directions; infinity if none gets there.
double simulated_turn_room(double L, std::array<double, 2> steering, bool reverse, double heading,
                           double bearing) {
  const Ackermann car(L, {reverse ? -1.0 : 0.0, 1.0}, steering);
  double best = std::numeric_limits<double>::infinity();
  for (double v : {1.0, -1.0}) {
    if (v < 0 && !reverse) continue;
    const double motion = v > 0 ? 0.0 : kPi;  // the motion's direction, from the heading
    const bool left_turn = lgsst::wrap_angle(bearing - motion - heading) >= 0;  // the short way
    bool short_way = false;  // whether a steering bound turns this direction's short way
    for (double steer : {steering[0], steering[1]})
      if (steer != 0.0 && (v * steer > 0) == left_turn) short_way = true;
    double this_way = std::numeric_limits<double>::infinity();
    for (double steer : {steering[0], steering[1]}) {
      if (steer == 0.0 || (short_way && (v * steer > 0) != left_turn)) continue;
      // Steps of 1/2000 rad of heading, the last one cut to end on the bearing; at most a full circle.
      const double rate = v * std::tan(steer) / L;  // heading rate, rad/s
      const double h = 1.0 / 2000 / std::abs(rate);
      Ackermann::State x(0.0, 0.0, heading);
      // What is left to turn, the way the heading turns: in [0, 2 pi).
      auto left = [&] {
        const double d = std::fmod((bearing - motion - x[2]) * (rate > 0 ? 1 : -1), 2 * kPi);
        return d < 0 ? d + 2 * kPi : d;
      };
      double farthest = 0.0;
      for (int i = 0; i < 13000 && left() > 1e-12 && left() < 2 * kPi - 1e-12; ++i) {
        const double step = std::min(h, left() / std::abs(rate));
        x = lgsst::integrate_step(car, IntegrationMethod::Rk4, x, Ackermann::Control(v, steer), step);
        farthest = std::max(farthest, x.head<2>().norm());
      }
      if (std::abs(lgsst::wrap_angle(bearing - x[2] - motion)) <= 1e-6)
        this_way = std::min(this_way, farthest);
    }
    best = std::min(best, this_way);
  }
  return best;
}

}  // namespace

TEST_CASE("turn_room: the room a car needs to head along a bearing", "[dynamics]") {
  const Ackermann car(0.4, {0.0, 1.5}, {-0.5, 0.5});
  const double R = 0.4 / std::tan(0.5);
  CHECK(car.turn_room(Ackermann::State(1, 2, 0.3), 0.3) == 0.0);            // already heading there
  CHECK(car.turn_room(Ackermann::State(1, 2, 0.0), kPi) == Approx(2 * R));  // the U-turn's diameter
  CHECK(car.turn_room(Ackermann::State(1, 2, 0.0), -kPi / 2) == Approx(std::sqrt(2.0) * R));
  CHECK(car.turn_room(Ackermann::State(1, 2, 0.0), kPi / 4) == Approx(2 * R * std::sin(kPi / 8)));
  CHECK(car.turn_room(Ackermann::State(1, 2, 3.0), 3.0 - 2 * kPi) == Approx(0.0).margin(1e-12));
  // Steering only to the left: a right turn is a left turn of nearly a full circle, 2 R.
  const Ackermann left_only(0.4, {0.0, 1.5}, {0.0, 0.5});
  CHECK(left_only.turn_room(Ackermann::State(0, 0, 0), -0.1) == Approx(2 * R));
  // Steering tighter to the left: a right turn goes the short way on the wide circle, even where
  // the long way round on the tight one keeps nearer (2 x 0.58 m): a keep-out may block that way.
  const Ackermann lopsided(0.4, {0.0, 1.5}, {-0.3, 0.6});
  const double wide = 0.4 / std::tan(0.3), tight = 0.4 / std::tan(0.6);
  CHECK(lopsided.turn_room(Ackermann::State(0, 0, 0), -1.9) == Approx(2 * wide * std::sin(0.95)));
  CHECK(lopsided.turn_room(Ackermann::State(0, 0, 0), 1.9) == Approx(2 * tight * std::sin(0.95)));
  CHECK(2 * tight < 2 * wide * std::sin(0.95));
  // Backwards the motion points against the heading: no room to go that way; a quarter turn either
  // way is still a quarter turn.
  const Ackermann reversing(0.4, {-0.75, 1.5}, {-0.5, 0.5});
  CHECK(reversing.turn_room(Ackermann::State(0, 0, 0), kPi) == 0.0);
  CHECK(reversing.turn_room(Ackermann::State(0, 0, 0), kPi / 2) == Approx(std::sqrt(2.0) * R));
  // Backing at less than half the forward speed does not count: the car turns round forwards. It
  // counts again where the speeds allowed (a cap on forwards) make it half as fast or more.
  const Ackermann slow_back(0.4, {-0.5, 1.5}, {-0.5, 0.5});
  CHECK(slow_back.turn_room(Ackermann::State(0, 0, 0), kPi) == Approx(2 * R));
  CHECK(slow_back.turn_room(Ackermann::State(0, 0, 0), kPi, {-kInf, kInf}) == Approx(2 * R));
  CHECK(slow_back.turn_room(Ackermann::State(0, 0, 0), kPi, {-kInf, 1.0}) == 0.0);
  CHECK(slow_back.turn_room(Ackermann::State(0, 0, 0), kPi, {-kInf, 0.9}) == 0.0);
  CHECK(slow_back.turn_room(Ackermann::State(0, 0, 0), kPi, {-0.2, kInf}) == Approx(2 * R));
  CHECK(slow_back.turn_room(Ackermann::State(0, 0, 0), 0.0, {-kInf, 0.0}) == Approx(2 * R));  // backing only
  CHECK(slow_back.turn_room(Ackermann::State(0, 0, 0), 0.0, {0.0, 0.0}) ==
        0.0);  // cannot move: no room helps
  CHECK(slow_back.turn_room(Ackermann::State(0, 0, 0), kPi, {3.0, 4.0}) == 0.0);  // none of its speeds
  // Forwards at less than half the backing speed does not count either.
  const Ackermann slow_ahead(0.4, {-1.5, 0.5}, {-0.5, 0.5});
  CHECK(slow_ahead.turn_room(Ackermann::State(0, 0, 0), 0.0) == Approx(2 * R));
  CHECK(slow_ahead.turn_room(Ackermann::State(0, 0, 0), kPi) == 0.0);
  CHECK(Ackermann(0.4, {-1.0, 0.0}, {-0.5, 0.5}).turn_room(Ackermann::State(0, 0, 0), 0.0) == Approx(2 * R));
  // Cannot turn: no room helps, 0.
  CHECK(Ackermann(0.4, {0.0, 1.5}, {0.0, 0.0}).turn_room(Ackermann::State(0, 0, 0), 2.0) == 0.0);
  // The second-order car turns on the same circles; a unicycle that can stop turns on the spot.
  const SecondOrderCar soc(0.4, {0.0, 1.5}, {-0.5, 0.5}, {-1, 1}, {-1, 1});
  CHECK(soc.turn_room(SecondOrderCar::State(0, 0, 0, 0, 0), kPi) == Approx(2 * R));
  const SecondOrderCar soc_back(0.4, {-0.5, 2.0}, {-0.5, 0.5}, {-1, 1}, {-1, 1});
  CHECK(soc_back.turn_room(SecondOrderCar::State(0, 0, 0, 0, 0), kPi) == Approx(2 * R));
  CHECK(soc_back.turn_room(SecondOrderCar::State(0, 0, 0, 0, 0), kPi, {-kInf, 0.88}) == 0.0);
  CHECK(Unicycle({0.0, 1.0}, {-1, 1}).turn_room(Unicycle::State(0, 0, 0), kPi) == 0.0);
  CHECK(Unicycle({0.2, 1.0}, {-1, 1}).turn_room(Unicycle::State(0, 0, 0), kPi) == Approx(0.4));

  // Against the car driven round its circles, over random headings, bearings and steering bounds
  // (either side possibly unable to turn), forwards only or both ways: the farthest the short way's
  // drive gets (the long way's where it cannot turn the short way), and never more than 2 R of the
  // wider side that turns.
  Rng rng(17);
  for (int k = 0; k < 300; ++k) {
    const double L = rng.uniform(0.2, 1.0);
    std::array<double, 2> steering{rng.uniform(-0.7, 0.2), rng.uniform(-0.2, 0.7)};
    if (steering[0] > steering[1]) std::swap(steering[0], steering[1]);
    const bool reverse = k % 3 == 0;
    const double heading = rng.uniform(-kPi, kPi), bearing = rng.uniform(-kPi, kPi);
    const Ackermann c(L, {reverse ? -1.0 : 0.0, 1.0}, steering);
    const double room = c.turn_room(Ackermann::State(0, 0, heading), bearing);
    const double driven = simulated_turn_room(L, steering, reverse, heading, bearing);
    INFO("L " << L << " steering [" << steering[0] << ", " << steering[1] << "] reverse " << reverse
              << " heading " << heading << " bearing " << bearing << " room " << room << " driven "
              << driven);
    if (std::isinf(driven)) {
      CHECK(room == 0.0);  // neither way turns
      continue;
    }
    CHECK(room == Approx(driven).margin(1e-6 * (1 + driven)));
    double widest = 0.0;
    for (double s : steering)
      if (s != 0.0) widest = std::max(widest, L / std::tan(std::abs(s)));
    CHECK(room <= 2 * widest + 1e-12);
  }
}
