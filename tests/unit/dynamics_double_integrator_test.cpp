// The double integrator: its exact step against the closed-form solution of a whole edge (with and
// without saturation), the integration-method rules, the SST metric weights and the velocity pacing.

#include <lgsst/core/error.hpp>
#include <lgsst/core/random.hpp>
#include <lgsst/dynamics/dynamics.hpp>
#include <lgsst/geometric/lead_path.hpp>
#include <lgsst/geometric/timed_lead.hpp>
#include <lgsst/kinodynamic/pacing.hpp>
#include <lgsst/kinodynamic/state_metric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "catch.hpp"
#include "planner_test_support.hpp"

using lgsst::IntegrationMethod;
using lgsst::Rng;
using lgsst::Vec2;
using lgsst::dynamics::DoubleIntegrator;
using State = DoubleIntegrator::State;
using Control = DoubleIntegrator::Control;

namespace {

State closed_form(const DoubleIntegrator& d, const State& x0, const Control& u, double T) {
  const auto [lo, hi] = d.velocity();
  const auto ax = plantest::saturated_axis(x0[0], x0[2], u[0], T, lo, hi);
  const auto ay = plantest::saturated_axis(x0[1], x0[3], u[1], T, lo, hi);
  return State(ax[0], ay[0], ax[1], ay[1]);
}

}  // namespace

TEST_CASE("double integrator: names, bounds, derivative, max speed", "[dynamics][double-integrator]") {
  static_assert(lgsst::Dynamics<DoubleIntegrator>);
  static_assert(lgsst::kinodynamic::VelocityPaced<DoubleIntegrator>);
  static_assert(!lgsst::kinodynamic::VelocityPaced<lgsst::dynamics::SecondOrderCar>);
  const DoubleIntegrator d({-1.0, 2.0}, {-0.5, 1.5});
  REQUIRE(d.state_names().size() == 4);
  CHECK(d.state_names()[0] == "x");
  CHECK(d.state_names()[1] == "y");
  CHECK(d.state_names()[2] == "vx");
  CHECK(d.state_names()[3] == "vy");
  CHECK(d.control_names()[0] == "ax");
  CHECK(d.control_names()[1] == "ay");
  CHECK(d.control_lower() == Control(-0.5, -0.5));
  CHECK(d.control_upper() == Control(1.5, 1.5));
  for (int i = 0; i < 4; ++i) CHECK_FALSE(d.is_angle(i));
  CHECK(d.state_lower()[2] == -1.0);
  CHECK(d.state_upper()[3] == 2.0);
  CHECK(std::isinf(d.state_lower()[0]));
  CHECK(d.max_speed() == Approx(2.0 * std::sqrt(2.0)));
  Rng rng(5);
  for (int k = 0; k < 500; ++k) {
    const State x(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-1, 2), rng.uniform(-1, 2));
    const Control u(rng.uniform(-0.5, 1.5), rng.uniform(-0.5, 1.5));
    const State f = d.derivative(x, u);
    REQUIRE(f.head<2>().norm() <= d.max_speed() + 1e-12);  // deadline pruning relies on it
    // Inside the bounds the derivative is the one-sided difference quotient of the exact step.
    const double h = 1e-7;
    if (x[2] > -1 + 1e-3 && x[2] < 2 - 1e-3 && x[3] > -1 + 1e-3 && x[3] < 2 - 1e-3) {
      const State q = (d.exact_step(x, u, h) - x) / h;
      REQUIRE((q - f).cwiseAbs().maxCoeff() < 1e-6);
    }
  }
  // At a bound and pushed outwards, the velocity stays: its rate is 0.
  CHECK(d.derivative(State(0, 0, 2.0, -1.0), Control(1.0, -0.5))[2] == 0.0);
  CHECK(d.derivative(State(0, 0, 2.0, -1.0), Control(1.0, -0.5))[3] == 0.0);
  CHECK(d.derivative(State(0, 0, 2.0, -1.0), Control(-0.5, 1.0))[2] == -0.5);
}

TEST_CASE("double integrator: exact steps equal the closed form within 1e-12 (relative) over 1000 steps",
          "[dynamics][double-integrator]") {
  const double h = 0.05;  // the planner's default step; 1000 steps = 50 s
  struct Case {
    std::array<double, 2> velocity, acceleration;
    State x0;
    Control u;
  };
  std::vector<Case> cases{
      {{-1, 1}, {-1, 1}, State(0.5, 1.0, 0.0, 0.0), Control(0.3, -0.7)},   // from rest, both saturate
      {{-1, 1}, {-1, 1}, State(0.0, 0.0, 1.0, -1.0), Control(0.5, -0.2)},  // at the bound, pushed outwards
      {{-1, 1}, {-1, 1}, State(0.0, 0.0, 1.0, -1.0), Control(-0.5, 0.2)},  // at the bound, pushed inwards
      {{-1, 1}, {-1, 1}, State(2.0, 3.0, 0.4, -0.9), Control(0.0, 0.0)},   // a = 0: constant velocity
      {{-0.5, 2}, {-2, 0.5}, State(1.0, -1.0, 1.9, -0.4), Control(-2.0, 0.5)},   // asymmetric bounds
      {{0.2, 0.2}, {-1, 1}, State(0.0, 0.0, 0.2, 0.2), Control(1.0, -1.0)},      // lo == hi
      {{-1, 1}, {-1, 1}, State(0.0, 0.0, 0.999, -0.999), Control(1e-3, -1e-3)},  // saturates mid-run
  };
  Rng rng(2024);
  for (int k = 0; k < 40; ++k) {  // random cases, many crossing a bound at some step
    const double lo = rng.uniform(-2, 0), hi = rng.uniform(0.1, 2);
    const double alo = rng.uniform(-1.5, 0), ahi = rng.uniform(0, 1.5);
    cases.push_back({{lo, hi},
                     {alo, ahi},
                     State(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(lo, hi), rng.uniform(lo, hi)),
                     Control(rng.uniform(alo, ahi), rng.uniform(alo, ahi))});
  }
  double worst = 0;
  int saturated = 0;
  for (const auto& c : cases) {
    const DoubleIntegrator d(c.velocity, c.acceleration);
    lgsst::EdgeIntegrator<DoubleIntegrator> edge(d, IntegrationMethod::Exact, c.x0, c.u, h);
    State x = c.x0;
    bool hit = false;
    for (int s = 1; s <= 1000; ++s) {
      const State e = edge.next();
      x = lgsst::integrate_step(d, IntegrationMethod::Exact, x, c.u, h);
      REQUIRE(e == x);  // the planner's edges and single steps agree to the bit
      const State ref = closed_form(d, c.x0, c.u, s * h);
      // Relative to the size of the coordinate (positions grow to tens of metres over 1000 steps, and
      // every step adds a rounding of half an ulp of the position).
      const double err = ((e - ref).cwiseAbs().array() / ref.cwiseAbs().array().max(1.0)).maxCoeff();
      worst = std::max(worst, err);
      INFO("case x0 " << c.x0.transpose() << " u " << c.u.transpose() << " step " << s);
      REQUIRE(err <= 1e-12);
      REQUIRE(e[2] >= c.velocity[0]);
      REQUIRE(e[2] <= c.velocity[1]);
      hit = hit || e[2] == c.velocity[0] || e[2] == c.velocity[1];
    }
    saturated += hit;
  }
  CHECK(saturated >= 10);  // the saturation branch is exercised
  INFO("worst deviation " << worst);
  CHECK(worst < 1e-12);
}

TEST_CASE("double integrator: saturation as the independent checker defines it",
          "[dynamics][double-integrator]") {
  const DoubleIntegrator d({-1.0, 1.0}, {-1.0, 1.0});
  // v reaches the bound 1 after 0.5 s of a = 1 within a step of 1 s: 0.5 s of acceleration, then 0.5 s at 1.
  const State a = d.exact_step(State(0, 0, 0.5, 0), Control(1, 0), 1.0);
  CHECK(a[2] == 1.0);
  CHECK(a[0] == Approx(0.5 * 0.5 + 0.5 * 0.25 + 0.5).epsilon(1e-15));
  // At a bound and pushed inwards: leaves at once.
  const State b = d.exact_step(State(0, 0, 1.0, 0), Control(-1, 0), 0.5);
  CHECK(b[2] == 0.5);
  CHECK(b[0] == Approx(0.5 - 0.125));
  // At a bound and pushed outwards: stays.
  const State c = d.exact_step(State(0, 0, -1.0, 0), Control(-1, 0), 0.5);
  CHECK(c[2] == -1.0);
  CHECK(c[0] == -0.5);
}

TEST_CASE("double integrator: integration method rules", "[dynamics][double-integrator]") {
  const DoubleIntegrator d;
  const lgsst::dynamics::Ackermann car(0.4, {0.0, 1.5}, {-0.5, 0.5});
  // A model with a closed-form solution is integrated exactly whatever is requested.
  for (auto m : {IntegrationMethod::Rk4, IntegrationMethod::Euler, IntegrationMethod::Exact}) {
    CHECK(lgsst::integration_method_for(d, m) == IntegrationMethod::Exact);
    const State x(0, 0, 0.2, -0.3);
    const Control u(0.7, -0.4);
    CHECK(lgsst::integrate_step(d, m, x, u, 0.05) == d.exact_step(x, u, 0.05));
  }
  CHECK(std::string(lgsst::to_string(IntegrationMethod::Exact)) == "exact");
  // The other models have none: Exact is refused with a message that says what to use.
  CHECK(lgsst::integration_method_for(car, IntegrationMethod::Rk4) == IntegrationMethod::Rk4);
  CHECK_THROWS_WITH(lgsst::integration_method_for(car, IntegrationMethod::Exact),
                    Catch::Contains("closed-form") && Catch::Contains("rk4 or euler"));
  const lgsst::dynamics::Ackermann::State x0(0, 0, 0);
  const lgsst::dynamics::Ackermann::Control u0(1, 0);
  CHECK_THROWS_AS(lgsst::integrate_step(car, IntegrationMethod::Exact, x0, u0, 0.05), lgsst::InvalidArgument);
  CHECK_THROWS_AS(
      lgsst::EdgeIntegrator<lgsst::dynamics::Ackermann>(car, IntegrationMethod::Exact, x0, u0, 0.05),
      lgsst::InvalidArgument);
}

TEST_CASE("double integrator: bad parameters name the value", "[dynamics][double-integrator]") {
  const double nan = std::nan("");
  CHECK_THROWS_WITH(DoubleIntegrator({1.0, -1.0}, {-1.0, 1.0}), Catch::Contains("velocity bounds"));
  CHECK_THROWS_WITH(DoubleIntegrator({0.0, 0.0}, {-1.0, 1.0}), Catch::Contains("cannot move"));
  CHECK_THROWS_WITH(DoubleIntegrator({-1.0, 1.0}, {nan, 1.0}),
                    Catch::Contains("acceleration bounds must be finite"));
  CHECK_THROWS_WITH(DoubleIntegrator({-1.0, 1.0}, {-1.0, 1.0}, -1.0), Catch::Contains("velocity_weight"));
}

TEST_CASE("double integrator: SST metric weighs the velocities", "[dynamics][double-integrator]") {
  const DoubleIntegrator d({-1.0, 1.0}, {-1.0, 1.0}, 0.25);
  const lgsst::kinodynamic::StateMetric<DoubleIntegrator> metric(d, 0.3);
  static_assert(lgsst::kinodynamic::StateMetric<DoubleIntegrator>::kDim == 4);  // no angle slots
  const auto p = metric.embed(State(2.0, 3.0, 0.8, -0.4));
  CHECK(p[0] == 2.0);
  CHECK(p[1] == 3.0);
  CHECK(p[2] == 0.25 * 0.8);
  CHECK(p[3] == 0.25 * -0.4);
}

TEST_CASE("double integrator: pacing accelerates towards the scheduled velocity along the lead path",
          "[dynamics][double-integrator]") {
  const DoubleIntegrator d({-1.0, 1.0}, {-1.0, 1.0});
  // One straight sub-path from (0, 0) to (10, 0), goal at (10, 0) due at t = 10 (nominal speed 1).
  const lgsst::geometric::LeadPath lead({{Vec2(0, 0), Vec2(10, 0)}},
                                        {lgsst::Region::circle(Vec2(10, 0), 0.3)});
  const std::vector<lgsst::TimedGoal> goals{{lgsst::Region::circle(Vec2(10, 0), 0.3), 0.0, 40.0, 0}};
  const lgsst::geometric::TimedLead schedule(lead, goals, 1.0);
  Rng rng(7);
  for (int k = 0; k < 200; ++k) {
    const State x(rng.uniform(0, 8), rng.uniform(-0.5, 0.5), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double t = rng.uniform(0, 12);
    const Vec2 want = schedule.desired_velocity(0, d.position(x), t, 0.8, d.max_speed());
    Control u(9, 9);
    lgsst::kinodynamic::pace_acceleration(d, schedule, 0, x, t, 0.8, rng, u);
    // The scheduled velocity shrunk into the velocity box, its direction kept.
    const Vec2 target = want / std::max(1.0, want.cwiseAbs().maxCoeff());
    for (int i = 0; i < 2; ++i) {
      REQUIRE(u[i] >= -1.0);
      REQUIRE(u[i] <= 1.0);
      // The acceleration has the sign that brings the velocity towards the target.
      if (std::abs(target[i] - x[2 + i]) > 1e-9) REQUIRE(u[i] * (target[i] - x[2 + i]) > 0);
    }
    // The scheduled velocity heads along the path (+x) and back towards it in y.
    if (std::hypot(want.x(), want.y()) > 0) {
      REQUIRE(want.x() > 0);
      REQUIRE(want.y() * x[1] <= 0);
    }
  }
}

TEST_CASE("double integrator: turn_room is the braking distance, scaled by the turn's half-angle sine",
          "[dynamics][double-integrator]") {
  const DoubleIntegrator d({-1.0, 1.0}, {-2.0, 3.0});
  CHECK(d.turn_room(State(4, 5, 0, 0), 1.0) == 0.0);  // at rest it can move any way
  // Moving along +x at 1 m/s, to move along -x it first brakes: |v|^2 / (2 a), a = 2 the smaller
  // deceleration; and along +x already, no room.
  CHECK(d.turn_room(State(4, 5, 1, 0), std::numbers::pi) == Approx(0.25));
  CHECK(d.turn_room(State(4, 5, 1, 0), 0.0) == 0.0);
  CHECK(d.turn_room(State(4, 5, 0, -1), std::numbers::pi / 2) == Approx(0.25));  // reverse, too
  CHECK(d.turn_room(State(4, 5, 0, -1), 0.0) == Approx(0.25 * std::sqrt(0.5)));  // a quarter turn
  // It cannot decelerate one way: no room helps.
  CHECK(DoubleIntegrator({-1.0, 1.0}, {0.0, 1.0}).turn_room(State(0, 0, 1, 0), std::numbers::pi) == 0.0);
}
