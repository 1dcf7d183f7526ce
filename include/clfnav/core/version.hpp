#pragma once
/// @file
/// What code a binary was built from: the project version and the git
/// commit (written at build time by cmake/BuildInfo.cmake). `clfnav
/// --version` prints it and every run record (summary.json) carries it, so a
/// result can be traced to the code that made it.

#include <string_view>

namespace clfnav {

struct BuildInfo {
  std::string_view version;  ///< the project version, e.g. "0.1.0".
  /// The git commit, 12 hex digits, with "-dirty" when tracked files had
  /// changed; "unknown" outside a git checkout (set CLFNAV_GIT_COMMIT then).
  std::string_view commit;
};

/// This build's version and commit.
[[nodiscard]] BuildInfo build_info() noexcept;

}  // namespace clfnav
