#include "clfnav/steer_command.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <clfnav/clf/clf.hpp>
#include <clfnav/clf/rollout.hpp>
#include <clfnav/core/angle.hpp>
#include <clfnav/sim/alip_rollout.hpp>
#include <clfnav/viz/canvas.hpp>
#include <clfnav/viz/path.hpp>

#include "clfnav/cli_util.hpp"

namespace clfnav::app {
namespace {

/// Raw option text as typed; parsed strictly after CLI11 is done so that
/// every error names the option and the value the same way.
struct SteerOptions {
  std::string pose;
  std::string target;
  std::string alpha{"10"};
  std::string beta{"1.2"};
  std::string gamma{"1"};
  std::string kr1{"1"};
  std::string kr2{"5"};
  std::string kd1{"0.1"};
  std::string kd2{"10"};
  std::string model{"kinematic"};
  std::string dt{"0.02"};
  std::string tolerance{"0.05"};
  std::string step_duration{"0.3"};
  std::string max_length{"inf"};
  std::string max_steps{"200000"};
  std::string csv;
  std::string png;
  std::string figure;
  std::string out{"."};
};

enum class Model { kKinematic, kStepped, kAlip };

/// Everything needed to roll out a closed loop, parsed and validated.
struct SteerSetup {
  clf::ClfParams clf;
  clf::RolloutParams rollout;
  sim::AlipParams alip;
  Model model{Model::kKinematic};
};

SteerSetup parse_setup(const SteerOptions& o) {
  SteerSetup s;
  const auto positive = [](std::string_view option, const std::string& text) {
    const double value = parse_number(option, text);
    require_positive_option(option, value);
    return value;
  };
  s.clf.alpha = positive("--alpha", o.alpha);
  s.clf.beta = positive("--beta", o.beta);
  s.clf.gamma = positive("--gamma", o.gamma);
  s.clf.k_r1 = positive("--kr1", o.kr1);
  s.clf.k_r2 = positive("--kr2", o.kr2);
  s.clf.k_delta1 = positive("--kd1", o.kd1);
  s.clf.k_delta2 = positive("--kd2", o.kd2);
  if (o.model == "kinematic") {
    s.model = Model::kKinematic;
  } else if (o.model == "stepped") {
    s.model = Model::kStepped;
  } else if (o.model == "alip") {
    s.model = Model::kAlip;
  } else {
    throw UsageError(
        fmt::format("--model: '{}' is invalid: must be kinematic, stepped or alip", o.model));
  }
  s.rollout.dt = positive("--dt", o.dt);
  if (s.rollout.dt > 1.0)
    throw UsageError(fmt::format("--dt: {} is invalid: must be <= 1 s", s.rollout.dt));
  s.rollout.tolerance = positive("--tolerance", o.tolerance);
  s.rollout.step_duration = positive("--step-duration", o.step_duration);
  s.alip.step_duration = s.rollout.step_duration;
  if (o.max_length != "inf") s.rollout.max_length = positive("--max-length", o.max_length);
  const double max_steps = positive("--max-steps", o.max_steps);
  if (max_steps != std::floor(max_steps) || max_steps > 1e8) {
    throw UsageError(
        fmt::format("--max-steps: '{}' is invalid: must be an integer in [1, 1e8]", o.max_steps));
  }
  s.rollout.max_steps = static_cast<std::size_t>(max_steps);
  s.rollout.mode = s.model == Model::kStepped ? clf::CommandMode::kPiecewiseConstant
                                              : clf::CommandMode::kContinuous;
  throw_if_invalid(s.clf.validate());
  throw_if_invalid(s.rollout.validate());
  throw_if_invalid(s.alip.validate());
  return s;
}

clf::Rollout run_model(const SteerSetup& s, const Pose2& start, Vec2 target) {
  if (s.model == Model::kAlip) return sim::alip_rollout(start, target, s.clf, s.rollout, s.alip);
  return clf::rollout(start, target, s.clf, s.rollout);
}

std::vector<Pose2> poses_of(const clf::Rollout& r) {
  std::vector<Pose2> poses;
  poses.reserve(r.samples.size());
  for (const auto& sample : r.samples) poses.push_back(sample.pose);
  return poses;
}

void write_csv(std::FILE* file, const clf::Rollout& r) {
  fmt::print(file, "t,x,y,theta,vx,vy,yaw_rate,r,delta,lyapunov\n");
  for (const auto& s : r.samples) {
    fmt::print(file, "{:.6f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", s.t,
               s.pose.x, s.pose.y, s.pose.theta, s.command.v_x, s.command.v_y, s.command.yaw_rate,
               s.polar.r, s.polar.delta, s.lyapunov);
  }
}

/// One closed-loop curve of a figure panel.
struct Curve {
  clf::Rollout rollout;
  std::string label;
  viz::Color color;
};

/// Draws @p curves with heading arrows on axes covering all of them.
void draw_panel(viz::Canvas& canvas, viz::PixelRect rect, const std::vector<Curve>& curves,
                Vec2 target, const std::string& title) {
  std::vector<Vec2> points{target};
  for (const Curve& c : curves) {
    for (const auto& s : c.rollout.samples) points.push_back(s.pose.position());
  }
  viz::Bounds bounds = viz::Bounds::around(points);
  const double extent = std::max(bounds.x_max - bounds.x_min, bounds.y_max - bounds.y_min);
  bounds = bounds.padded(0.08 * extent + 0.1);
  viz::Axes axes = canvas.axes(rect, bounds, {.equal_aspect = true, .title = title});
  axes.grid();
  std::vector<std::pair<std::string, viz::Color>> legend;
  for (const Curve& c : curves) {
    const std::vector<Pose2> poses = poses_of(c.rollout);
    viz::draw_posed_path(axes, poses, c.color, extent / 10.0, extent / 22.0);
    axes.dot(poses.front().position(), 3.5, c.color);
    if (!c.label.empty()) legend.emplace_back(c.label, c.color);
  }
  axes.cross(target, 12.0, {0.0, 0.0, 0.0});
  axes.label(target, "target", {0.0, 0.0, 0.0});
  axes.legend(legend);
  axes.finish();
}

std::string figure_5(const SteerSetup& setup, const std::string& out_dir) {
  // Fig. 5: delta0 = 60 deg, start on the diagonal at r = k sqrt(2) so that
  // the bearing to the target is 45 deg; three yaw penalties.
  const double distances[] = {2.0, 6.0, 15.0};
  const double alphas[] = {1.0, 10.0, 100.0};
  constexpr int kPanel = 560;
  viz::Canvas canvas(3 * kPanel, kPanel + 40);
  canvas.text(
      20.0, 26.0,
      "Fig. 5: CLF closed loops from delta0 = 60 deg; light / medium / heavy yaw penalty alpha",
      17.0);
  const Vec2 target{0.0, 0.0};
  for (int i = 0; i < 3; ++i) {
    const double d = distances[i];
    const Pose2 start{-d, -d, deg_to_rad(45.0 - 60.0)};
    std::vector<Curve> curves;
    for (std::size_t a = 0; a < 3; ++a) {
      SteerSetup s = setup;
      s.clf.alpha = alphas[a];
      curves.push_back(
          {run_model(s, start, target), fmt::format("alpha = {:g}", alphas[a]), viz::palette(a)});
    }
    draw_panel(canvas, {static_cast<double>(i * kPanel), 40.0, kPanel, kPanel}, curves, target,
               fmt::format("r0 = {:g} sqrt(2) m", d));
  }
  const std::string path = out_dir + "/fig5.png";
  canvas.save_png(path);
  return path;
}

std::string figure_6(const SteerSetup& setup, const std::string& out_dir) {
  // Fig. 6: r0 = 15 m, alpha = 10, a fan of initial relative headings.
  const double deltas_deg[] = {-75.0, -60.0, -40.0, -20.0, 0.0, 20.0, 40.0, 60.0, 75.0};
  SteerSetup s = setup;
  s.clf.alpha = 10.0;
  const Vec2 target{0.0, 0.0};
  std::vector<Curve> curves;
  for (std::size_t i = 0; i < std::size(deltas_deg); ++i) {
    const Pose2 start{-15.0, 0.0, deg_to_rad(-deltas_deg[i])};
    curves.push_back({run_model(s, start, target), fmt::format("delta0 = {:g} deg", deltas_deg[i]),
                      viz::palette(i)});
  }
  viz::Canvas canvas(900, 760);
  canvas.text(20.0, 26.0, "Fig. 6: r0 = 15 m, alpha = 10, beta = 1.2 (FoV +-75 deg)", 17.0);
  draw_panel(canvas, {0.0, 40.0, 900.0, 720.0}, curves, target, "closed loops for a fan of delta0");
  const std::string path = out_dir + "/fig6.png";
  canvas.save_png(path);
  return path;
}

int run_steer(const SteerOptions& o) {
  const SteerSetup setup = parse_setup(o);
  if (!o.figure.empty()) {
    if (o.figure != "5" && o.figure != "6") {
      throw UsageError(fmt::format("--figure: '{}' is invalid: must be 5 or 6", o.figure));
    }
    ensure_directory(o.out);
    const std::string path = o.figure == "5" ? figure_5(setup, o.out) : figure_6(setup, o.out);
    std::printf("%s\n", path.c_str());
    return kExitOk;
  }
  if (o.pose.empty()) throw UsageError("--pose: required (X,Y,THETA) unless --figure is given");
  if (o.target.empty()) throw UsageError("--target: required (X,Y) unless --figure is given");
  const std::vector<double> p = parse_numbers("--pose", o.pose, 3);
  const std::vector<double> t = parse_numbers("--target", o.target, 2);
  const Pose2 start{p[0], p[1], p[2]};
  const Vec2 target{t[0], t[1]};
  const clf::Rollout result = run_model(setup, start, target);

  if (o.csv.empty()) {
    write_csv(stdout, result);
  } else {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(o.csv.c_str(), "w"),
                                                         &std::fclose);
    if (!file) throw std::runtime_error(fmt::format("cannot write CSV '{}'", o.csv));
    write_csv(file.get(), result);
  }
  if (!o.png.empty()) {
    viz::Canvas canvas(800, 800);
    draw_panel(canvas, {0.0, 0.0, 800.0, 800.0},
               {Curve{result, fmt::format("{} model, alpha = {:g}", o.model, setup.clf.alpha),
                      viz::palette(0)}},
               target,
               fmt::format("CLF closed loop: {} after {:.2f} m, {:.2f} s",
                           clf::to_string(result.end), result.length(), result.samples.back().t));
    canvas.save_png(o.png);
  }
  if (result.end != clf::RolloutEnd::kReachedTarget) {
    std::fprintf(stderr, "clfnav steer: stopped before the target: %s at r = %.3f m\n",
                 std::string(clf::to_string(result.end)).c_str(), result.samples.back().polar.r);
  }
  return kExitOk;
}

}  // namespace

std::function<int()> add_steer_command(CLI::App& app) {
  auto options = std::make_shared<SteerOptions>();
  CLI::App* cmd = app.add_subcommand(
      "steer",
      "Roll out the CLF closed loop (paper Sec. III) from a pose to a target position and write "
      "CSV (header t,x,y,theta,vx,vy,yaw_rate,r,delta,lyapunov; world-frame pose, body-frame "
      "commands, REP-103 yaw rate), or draw the paper's Fig. 5 / Fig. 6 families.");
  auto& o = *options;
  cmd->add_option("--pose", o.pose, "Start pose X,Y,THETA in the world frame [m, m, rad]")
      ->type_name("X,Y,THETA");
  cmd->add_option("--target", o.target, "Target position X,Y in the world frame [m, m]")
      ->type_name("X,Y");
  cmd->add_option("--alpha", o.alpha,
                  "Yaw penalty alpha in J = v_y^2 + alpha omega^2, > 0 (default 10)")
      ->type_name("A");
  cmd->add_option("--beta", o.beta, "Angular scale beta; FoV is +-pi/(2 beta), > 0 (default 1.2)")
      ->type_name("B");
  cmd->add_option("--gamma", o.gamma, "Heading weight gamma in ell [m], > 0 (default 1)")
      ->type_name("G");
  cmd->add_option("--kr1", o.kr1, "Radial gain k_r1 [m/s], > 0 (default 1)")->type_name("K");
  cmd->add_option("--kr2", o.kr2, "Radial half-speed distance k_r2 [m], > 0 (default 5)")
      ->type_name("K");
  cmd->add_option("--kd1", o.kd1, "Angular gain k_delta1 [rad/s], > 0 (default 0.1)")
      ->type_name("K");
  cmd->add_option("--kd2", o.kd2, "Angular half-gain distance k_delta2 [m], > 0 (default 10)")
      ->type_name("K");
  cmd->add_option("--model", o.model,
                  "Robot model: kinematic (continuous command, RK4), stepped (command held for "
                  "each step of --step-duration, exact kinematics) or alip (ALIP biped, g = 9.81 "
                  "m/s^2, H = 0.8 m) (default kinematic)")
      ->type_name("MODEL");
  cmd->add_option("--dt", o.dt, "Integration and sample step [s], (0, 1] (default 0.02)")
      ->type_name("S");
  cmd->add_option("--tolerance", o.tolerance,
                  "Stop within this distance of the target [m], > 0 (default 0.05)")
      ->type_name("M");
  cmd->add_option("--step-duration", o.step_duration,
                  "Step duration tau for stepped and alip [s], (0, 5] (default 0.3)")
      ->type_name("S");
  cmd->add_option("--max-length", o.max_length,
                  "Stop after this path length kappa [m], > 0 (default inf)")
      ->type_name("M");
  cmd->add_option("--max-steps", o.max_steps,
                  "Cap on integration steps / samples, >= 1 (default 200000)")
      ->type_name("N");
  cmd->add_option("--csv", o.csv, "Write the CSV to FILE instead of stdout")->type_name("FILE");
  cmd->add_option("--png", o.png, "Also draw the path with heading arrows to FILE (PNG)")
      ->type_name("FILE");
  cmd->add_option("--figure", o.figure, "Draw the paper's figure 5 or 6 instead (into --out)")
      ->type_name("5|6");
  cmd->add_option("--out", o.out, "Directory for --figure output (default .)")->type_name("DIR");
  return [options] {
    return run_steer(*options);
  };
}

}  // namespace clfnav::app
