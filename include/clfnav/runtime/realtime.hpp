#pragma once
/// @file
/// The real-time runner of the reactive planning system (paper Sec. V): the
/// planning loop (default 5 Hz, a wall-time budget per cycle) and the
/// reactive loop (default 300 Hz) as two std::jthread loops at fixed rates
/// (absolute deadlines, no drift) that drive one system::Navigator (its plan
/// step and its react step), exchanging the plan as an immutable snapshot
/// and the reactive loop's progress under a short lock. The loops
/// talk to a robot through RobotLink: the simulated ALIP biped in its own
/// thread (SimulatedRobot), or a UDP peer. The core library stays free of
/// threads; this module owns them.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <clfnav/core/history.hpp>
#include <clfnav/system/components.hpp>
#include <clfnav/system/lockstep.hpp>
#include <clfnav/system/run_record.hpp>
#include <clfnav/system/simulated_biped.hpp>

namespace clfnav::runtime {

/// The runner's clock: seconds since an origin on std::chrono::steady_clock.
class RunClock {
 public:
  RunClock() : origin_(std::chrono::steady_clock::now()) {}
  explicit RunClock(std::chrono::steady_clock::time_point origin) : origin_(origin) {}
  [[nodiscard]] double now() const noexcept { return seconds(std::chrono::steady_clock::now()); }
  [[nodiscard]] double seconds(std::chrono::steady_clock::time_point t) const noexcept {
    return std::chrono::duration<double>(t - origin_).count();
  }
  [[nodiscard]] std::chrono::steady_clock::time_point at(double t) const noexcept {
    return origin_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(t));
  }

 private:
  std::chrono::steady_clock::time_point origin_;
};

/// A pose estimate and when it was measured, on the RunClock.
struct StampedPose {
  Pose2 pose;
  double t{0.0};
};

/// What the loops talk to. latest_pose() is called from the planning and the
/// reactive thread, send() from the reactive thread: implementations must be
/// thread-safe and must not block for long.
class RobotLink {
 public:
  virtual ~RobotLink() = default;
  /// The newest pose estimate, or nothing before the first one.
  [[nodiscard]] virtual std::optional<StampedPose> latest_pose() = 0;
  /// The reactive loop's command of time @p t.
  virtual void send(const reactive::ReactiveOutput& out, double t) = 0;
  /// The status of each planning cycle (planning thread); ignored by default.
  virtual void planner_status(planning::PlanStatus /*status*/) {}
  /// Each planning cycle's record and new plan (null when none), on the
  /// planning thread, with the cycle's state (its tree, local map and global
  /// layer, e.g. to draw): @p planning may be read during the call only.
  /// Ignored by default.
  virtual void cycle(const system::CycleRecord& /*record*/,
                     const std::shared_ptr<const planning::Plan>& /*plan*/,
                     const system::PlanningCycle& /*planning*/) {}
  /// After the loops have ended: leave the robot standing (a stop command).
  virtual void stand_still(double t) { send(reactive::ReactiveOutput{}, t); }
};

/// The simulated ALIP biped behind a RobotLink (paper Sec. VI-A): its own
/// thread advances the walk in wall time, reads the latest command at every
/// touchdown, publishes noisy pose estimates and measures the true
/// trajectory against the true world.
class SimulatedRobot final : public RobotLink {
 public:
  /// @p config as for run_lockstep (its world, start, alip, seed, pose noise);
  /// @p rate [Hz] of the simulation thread.
  SimulatedRobot(const system::SimConfig& config, const system::TrueWorld& truth,
                 const RunClock& clock, double rate = 500.0);
  ~SimulatedRobot() override;
  SimulatedRobot(const SimulatedRobot&) = delete;
  SimulatedRobot& operator=(const SimulatedRobot&) = delete;

  void start();
  /// Stops and joins the thread; safe to call twice.
  void stop();

  std::optional<StampedPose> latest_pose() override;
  void send(const reactive::ReactiveOutput& out, double t) override;

  /// After stop(): the true trajectory and its measures.
  void write(system::SimResult& r) const;

 private:
  void loop(const std::stop_token& token);

  RunClock clock_;
  double rate_;
  std::mutex mutex_;  ///< guards the walk, command_ and pose_.
  system::SimulatedBiped biped_;
  BodyCommand command_{};
  std::optional<StampedPose> pose_;
  std::jthread thread_;
};

/// Timing of the real-time loops.
struct RealtimeStats {
  // Per tick, in bounded memory (core/history.hpp): every tick for 2^20 ticks, then evenly fewer.
  DecimatingHistory<double> tick_lateness_us;  ///< reactive tick start minus its deadline.
  DecimatingHistory<double> tick_period_us;    ///< between consecutive tick starts.
  std::size_t missed_deadlines{0};             ///< ticks that started a whole period late.
  /// Planning cycles skipped because the one before ran past its period.
  std::size_t planner_skipped_cycles{0};
  /// Walking commands replaced by a stop because their tick ran so late that
  /// the pose they rest on had grown older than reactive.max_pose_age.
  std::size_t late_stops{0};
};

/// @p stats as the run record has them (median and p99).
[[nodiscard]] system::LoopTiming loop_timing(const RealtimeStats& stats);

/// Options of the real-time runner.
struct RealtimeOptions {
  double planner_budget{0.8};  ///< fraction of the planning period given to CLF-RRT*, (0, 1].
  /// When set, the run also stops once this is set (e.g. by a signal handler).
  const std::atomic<bool>* cancel{nullptr};
  /// When set, the reactive loop stores the goals reached here after every
  /// tick (for a progress display on another thread).
  std::atomic<std::size_t>* goals_reached{nullptr};
  /// Test hook: called on the planning thread after each planning cycle with
  /// its number (from 0), e.g. to slow the planner down (overload tests).
  std::function<void(std::size_t)> after_cycle;
};

/// Throws ParameterError when @p c has movers: the real-time runners have no
/// perception of them (they are simulated in lockstep runs).
void require_no_movers(const system::SimConfig& c);

/// Runs the planning and reactive loops in real time against @p robot until
/// the mission completes or fails, c.system.time_limit passes (kTimeout), or
/// options.cancel is set (kCancelled), and then leaves it standing. Mission progress follows the
/// pose estimates (all a real robot gives). @p truth supplies the goal checks. Throws
/// ParameterError for invalid parameters; bad starts and goals give status kInvalid.
[[nodiscard]] system::SimResult run_realtime(const system::SimConfig& c,
                                             const system::TrueWorld& truth, RobotLink& robot,
                                             const RunClock& clock, const RealtimeOptions& options,
                                             RealtimeStats& stats);

/// The whole simulated run in real time: a SimulatedRobot and run_realtime.
[[nodiscard]] system::SimResult simulate_realtime(const system::SimConfig& c,
                                                  const RealtimeOptions& options,
                                                  RealtimeStats& stats);

}  // namespace clfnav::runtime
