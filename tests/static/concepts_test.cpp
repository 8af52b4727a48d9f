// Compile-only test: the Dynamics concept accepts the shipped models and rejects near misses.
// Nothing runs; the file compiles or the build fails (mp-units test/static/concepts_test.cpp habit).

#include <lgsst/dynamics/dynamics.hpp>

#include <Eigen/Core>
#include <array>
#include <span>
#include <string_view>

namespace {

using lgsst::Dynamics;
using lgsst::Vec2;

static_assert(Dynamics<lgsst::dynamics::Ackermann>);
static_assert(Dynamics<lgsst::dynamics::Unicycle>);
static_assert(Dynamics<lgsst::dynamics::SecondOrderCar>);
static_assert(Dynamics<lgsst::dynamics::DoubleIntegrator>);
// Only the double integrator has a closed-form solution (IntegrationMethod::Exact).
static_assert(lgsst::HasExactStep<lgsst::dynamics::DoubleIntegrator>);
static_assert(!lgsst::HasExactStep<lgsst::dynamics::Ackermann>);
static_assert(!lgsst::HasExactStep<lgsst::dynamics::SecondOrderCar>);
static_assert(lgsst::dynamics::Dynamics<lgsst::dynamics::Ackermann>);  // also reachable from lgsst::dynamics

/// A minimal model satisfying the concept; the near misses below each break one requirement.
struct Minimal {
  static constexpr int kStateDim = 2;
  static constexpr int kControlDim = 1;
  using State = Eigen::Matrix<double, 2, 1>;
  using Control = Eigen::Matrix<double, 1, 1>;
  static constexpr std::array<std::string_view, 2> kNames{"x", "y"};
  static constexpr std::array<std::string_view, 1> kControls{"v"};
  std::span<const std::string_view> state_names() const { return kNames; }
  std::span<const std::string_view> control_names() const { return kControls; }
  Control control_lower() const { return Control::Constant(-1.0); }
  Control control_upper() const { return Control::Constant(1.0); }
  // Returns an Eigen expression, not a State: the concept must accept it (convertible_to, not same_as).
  auto derivative(const State& x, const Control& u) const { return x * u[0]; }
  Vec2 position(const State& x) const { return x; }
  void normalize(State&) const {}
  bool is_angle(int) const { return false; }
  double max_speed() const { return 1.0; }
};
static_assert(Dynamics<Minimal>);

// The optional members, each probed by its named concept (dynamics/concepts.hpp).
static_assert(!lgsst::HasSpeedControl<Minimal> && !lgsst::HasStateBounds<Minimal> &&
              !lgsst::HasRk4Stepper<Minimal> && !lgsst::HasAngleCount<Minimal>);
static_assert(lgsst::HasSpeedControl<lgsst::dynamics::Ackermann> &&
              lgsst::HasRk4Stepper<lgsst::dynamics::Ackermann> &&
              lgsst::HasAngleCount<lgsst::dynamics::Ackermann>);
static_assert(lgsst::HasSpeedControl<lgsst::dynamics::Unicycle> &&
              lgsst::HasRk4Stepper<lgsst::dynamics::Unicycle>);
static_assert(lgsst::HasStateBounds<lgsst::dynamics::SecondOrderCar> &&
              !lgsst::HasSpeedControl<lgsst::dynamics::SecondOrderCar>);

/// Fixed-extent spans and std::array bounds also satisfy the concept.
struct FixedSpans : Minimal {
  std::span<const std::string_view, 2> state_names() const { return kNames; }
};
static_assert(Dynamics<FixedSpans>);

struct NoDerivative {
  static constexpr int kStateDim = 2;
  static constexpr int kControlDim = 1;
  using State = Eigen::Matrix<double, 2, 1>;
  using Control = Eigen::Matrix<double, 1, 1>;
  std::span<const std::string_view> state_names() const { return {}; }
  std::span<const std::string_view> control_names() const { return {}; }
  Control control_lower() const { return Control::Zero(); }
  Control control_upper() const { return Control::Zero(); }
  Vec2 position(const State& x) const { return x; }
  void normalize(State&) const {}
  bool is_angle(int) const { return false; }
  double max_speed() const { return 1.0; }
};
static_assert(!Dynamics<NoDerivative>);

/// Dynamic-size state: allocation on the hot path, rejected.
struct DynamicState : Minimal {
  using State = Eigen::VectorXd;
  State derivative(const State& x, const Control&) const { return x; }
  Vec2 position(const State& x) const { return x.head<2>(); }
  void normalize(State&) const {}
};
static_assert(!Dynamics<DynamicState>);

/// State of the wrong size for kStateDim.
struct WrongDim : Minimal {
  static constexpr int kStateDim = 3;
};
static_assert(!Dynamics<WrongDim>);

/// Float scalars are not double.
struct FloatState : Minimal {
  using State = Eigen::Matrix<float, 2, 1>;
  State derivative(const State& x, const Control&) const { return x; }
  Vec2 position(const State& x) const { return x.cast<double>(); }
  void normalize(State&) const {}
};
static_assert(!Dynamics<FloatState>);

/// A row vector is not a column state.
struct RowState : Minimal {
  using State = Eigen::Matrix<double, 1, 2>;
  State derivative(const State& x, const Control&) const { return x; }
  Vec2 position(const State& x) const { return x.transpose(); }
  void normalize(State&) const {}
};
static_assert(!Dynamics<RowState>);

/// kStateDim that is not a constant expression.
struct RuntimeDim : Minimal {
  static inline int kStateDim = 2;
};
static_assert(!Dynamics<RuntimeDim>);

/// Names as a vector of strings do not convert to span<const string_view>.
struct BadNames : Minimal {
  std::array<const char*, 2> state_names() const { return {"x", "y"}; }
};
static_assert(!Dynamics<BadNames>);

/// position returning a 3-vector is not a workspace point.
struct BadPosition : Minimal {
  Eigen::Vector3d position(const State&) const { return Eigen::Vector3d::Zero(); }
};
static_assert(!Dynamics<BadPosition>);

/// A derivative of the wrong size (Eigen would "convert" it and fail only when instantiated).
struct BadDerivativeShape : Minimal {
  Eigen::Vector3d derivative(const State&, const Control&) const { return Eigen::Vector3d::Zero(); }
};
static_assert(!Dynamics<BadDerivativeShape>);

/// normalize must be callable on a const model (a non-const member is rejected).
struct MutableNormalize : Minimal {
  void normalize(State&) {}
};
static_assert(!Dynamics<MutableNormalize>);

/// A missing max_speed.
struct NoMaxSpeed {
  static constexpr int kStateDim = 2;
  static constexpr int kControlDim = 1;
  using State = Eigen::Matrix<double, 2, 1>;
  using Control = Eigen::Matrix<double, 1, 1>;
  std::span<const std::string_view> state_names() const { return {}; }
  std::span<const std::string_view> control_names() const { return {}; }
  Control control_lower() const { return Control::Zero(); }
  Control control_upper() const { return Control::Zero(); }
  State derivative(const State& x, const Control&) const { return x; }
  Vec2 position(const State& x) const { return x; }
  void normalize(State&) const {}
  bool is_angle(int) const { return false; }
};
static_assert(!Dynamics<NoMaxSpeed>);

static_assert(!Dynamics<int>);
static_assert(!Dynamics<Eigen::Vector3d>);

// The integrators are constrained by the concept.
template <class D>
concept Integrable = requires(const D& d, const typename D::State& x, const typename D::Control& u) {
  lgsst::integrate_step(d, lgsst::IntegrationMethod::Rk4, x, u, 0.1);
};
static_assert(Integrable<lgsst::dynamics::Ackermann>);
static_assert(Integrable<Minimal>);
static_assert(!Integrable<NoDerivative>);

}  // namespace
