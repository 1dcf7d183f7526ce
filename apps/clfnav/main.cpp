// The clfnav command-line tool. Each verb lives in its own file; main()
// owns argv, the exit status and the one-line error reporting.

#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <clfnav/core/validate.hpp>
#include <clfnav/core/version.hpp>
#include <clfnav/io/image.hpp>

#include "clfnav/cli_util.hpp"
#include "clfnav/link_commands.hpp"
#include "clfnav/map_command.hpp"
#include "clfnav/plan_command.hpp"
#include "clfnav/simulate_command.hpp"
#include "clfnav/steer_command.hpp"
#include "clfnav/suite_command.hpp"

int main(int argc, char** argv) {
  using namespace clfnav::app;
  CLI::App app{
      "clfnav: anytime CLF reactive planning for bipedal and omnidirectional robots.\n"
      "Units are SI (m, s, rad); frames follow REP-103 (x forward, y left, yaw CCW).\n"
      "Exit status: 0 success, 1 runtime failure, 2 bad usage or bad input file, 3 no plan or\n"
      "mission not completed.",
      "clfnav"};
  app.require_subcommand(1, 1);
  app.set_help_all_flag("--help-all", "Describe every verb and option");
  const clfnav::BuildInfo build = clfnav::build_info();
  app.set_version_flag("--version",
                       fmt::format("clfnav {} (commit {})", build.version, build.commit),
                       "The version and the git commit this clfnav was built from");
  std::function<int()> run_steer = add_steer_command(app);
  std::function<int()> run_map = add_map_command(app);
  std::function<int()> run_schema = add_schema_command(app);
  std::function<int()> run_plan = add_plan_command(app);
  std::function<int()> run_simulate = add_simulate_command(app);
  std::function<int()> run_suite = add_suite_command(app);
  std::function<int()> run_serve = add_serve_command(app);
  std::function<int()> run_robot = add_robot_command(app);
  std::function<int()> run_keygen = add_keygen_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    // CLI11 reports sub-command help as an error whose exit code is 0.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "clfnav: error: %s\n", e.what());
    return kExitUsage;
  }

  try {
    if (app.got_subcommand("steer")) return run_steer();
    if (app.got_subcommand("map")) return run_map();
    if (app.got_subcommand("schema")) return run_schema();
    if (app.got_subcommand("plan")) return run_plan();
    if (app.got_subcommand("simulate")) return run_simulate();
    if (app.got_subcommand("suite")) return run_suite();
    if (app.got_subcommand("serve")) return run_serve();
    if (app.got_subcommand("robot")) return run_robot();
    if (app.got_subcommand("keygen")) return run_keygen();
    std::fprintf(stderr, "clfnav: error: no verb given (try --help)\n");
    return kExitUsage;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "clfnav: error: %s\n", e.what());
    return kExitUsage;
  } catch (const clfnav::io::FormatError& e) {
    // A bad input file is bad usage: one line naming the file and the problem.
    std::fprintf(stderr, "clfnav: error: %s\n", e.what());
    return kExitUsage;
  } catch (const clfnav::ParameterError& e) {
    std::fprintf(stderr, "clfnav: error: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "clfnav: error: %s\n", e.what());
    return kExitFailure;
  }
}
