#pragma once
/// @file
/// The Angular Linear Inverted Pendulum (ALIP) biped of the paper's
/// Section VI-A remark: per axis, over one step of duration tau with the
/// stance foot at p, rho = sqrt(g/H) and xi = rho tau,
///   x+    = cosh(xi) x + sinh(xi)/rho xdot + (1 - cosh(xi)) p,
///   xdot+ = rho sinh(xi) x + cosh(xi) xdot - rho sinh(xi) p,
/// the exact solution of xddot = rho^2 (x - p). Commands are read once at
/// the start of each step and held for the whole step.

#include <cstdint>

#include <clfnav/core/command.hpp>
#include <clfnav/core/fields.hpp>
#include <clfnav/core/pose.hpp>
#include <clfnav/core/random.hpp>
#include <clfnav/core/validate.hpp>

namespace clfnav::sim {

/// Parameters of the ALIP robot (fields() gives units, ranges and meanings).
struct AlipParams {
  double gravity{9.81};
  double com_height{0.8};
  double step_duration{0.3};
  double step_time_jitter{0.0};
  double foot_placement_noise{0.0};
  /// A push adds push_speed in a uniformly random world direction to the CoM
  /// velocity just after touchdown, once the foot has been placed for the old
  /// velocity, so the step unfolds off its plan.
  double push_probability{0.0};
  double push_speed{0.3};

  static constexpr std::string_view kSection = "robot";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("gravity", p.gravity, "m/s^2", open_closed(0, 100), "g of the ALIP model");
    v.number("com_height", p.com_height, "m", open_closed(0, 10), "centre-of-mass height H");
    v.number("step_duration", p.step_duration, "s", open_closed(0, 5), "nominal step time tau");
    v.number("step_time_jitter", p.step_time_jitter, "s", closed(0, 2.5),
             "each step lasts tau + U(-j, j), j at most tau/2 (0: off)");
    v.number("foot_placement_noise", p.foot_placement_noise, "m", closed(0, 1),
             "std dev of the foot error per axis (0: off)");
    v.number("push_probability", p.push_probability, "1", closed(0, 1),
             "probability that a step starts with a push (0: off)");
    v.number("push_speed", p.push_speed, "m/s", closed(0, 2),
             "velocity a push adds in a random direction");
  }

  /// Empty when valid; otherwise names the field and value.
  [[nodiscard]] ValidationError validate() const;
  /// rho = sqrt(g / H) [1/s].
  [[nodiscard]] double rho() const noexcept;
};

/// Position [m] and velocity [m/s] of the centre of mass along one axis.
struct AlipAxis {
  double position{0.0};
  double velocity{0.0};
};

/// The step-to-step map above, evaluated after @p duration [s] with the
/// stance foot at @p foot [m]; also valid for any time inside the step.
[[nodiscard]] AlipAxis alip_flow(const AlipAxis& state, double foot, double rho,
                                 double duration) noexcept;

/// The foot position that makes the step of @p duration end at velocity
/// @p end_velocity: p = x + (cosh(xi) xdot - v) / (rho sinh(xi)).
[[nodiscard]] double alip_foot_for_end_velocity(const AlipAxis& state, double end_velocity,
                                                double rho, double duration) noexcept;

/// The robot's state at one instant.
struct AlipState {
  double t{0.0};    ///< [s] simulated time.
  Pose2 pose;       ///< world-frame CoM position and heading.
  Vec2 velocity_W;  ///< [m/s] world-frame CoM velocity.
};

/// One step: what the robot decided at its start, and how it unfolds.
struct AlipStep {
  AlipState start;       ///< state at touchdown, when the command was read.
  BodyCommand command;   ///< the command held for the whole step.
  Vec2 foot_W;           ///< [m] stance foot position (world frame), including placement noise.
  double duration{0.0};  ///< [s] actual duration, including jitter.
  Vec2 push_W{};         ///< [m/s] velocity a push added at the start of the step (0: none).
  double rho{1.0};       ///< [1/s] sqrt(g/H) of the robot that took the step.

  /// The state at time @p t [s], clamped to [start.t, start.t + duration].
  [[nodiscard]] AlipState at(double t) const noexcept;
  /// The state at the end of the step.
  [[nodiscard]] AlipState end() const noexcept { return at(start.t + duration); }
};

/// A simulated ALIP biped: take a body-frame command at each touchdown,
/// place the foot so that the step ends at the commanded world velocity
/// (body command rotated by the heading at touchdown), turn by
/// yaw_rate * duration over the step. The foot is planned for the nominal
/// tau; jitter changes the actual touchdown time, as on a real robot.
class AlipRobot {
 public:
  /// Starts at rest at @p start_WB. Throws ParameterError for invalid params
  /// or a non-finite start pose. @p seed drives jitter and foot noise.
  AlipRobot(const AlipParams& params, const Pose2& start_WB, std::uint64_t seed = 0);

  /// Executes one step under @p command (a non-finite command is treated as
  /// the zero command) and returns its record; state() moves to its end.
  const AlipStep& step(const BodyCommand& command) noexcept;

  /// The state at the current touchdown (end of the last step).
  [[nodiscard]] const AlipState& state() const noexcept { return state_; }
  /// The last step taken (a zero-length step at the start before any step).
  [[nodiscard]] const AlipStep& last_step() const noexcept { return last_step_; }
  [[nodiscard]] const AlipParams& params() const noexcept { return params_; }

 private:
  AlipParams params_;
  double rho_;
  AlipState state_;
  AlipStep last_step_;
  Rng rng_;
  std::size_t steps_taken_{0};
};

}  // namespace clfnav::sim
