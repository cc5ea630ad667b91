// Where the benchmark tools find the repository when run from a workspace (private to tools/).
#pragma once

#include <unistd.h>

#include <string>

namespace am_planning::tools {

/// <ws>/devel/lib/am_planning/<exe> -> <ws>/src/am_planning/.. (the workspace symlinks the
/// package sources) when it holds config/scenarios/s1.yaml, else the current directory.
inline std::string defaultRepoDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) {
    std::string p(buf, static_cast<size_t>(n));
    for (int up = 0; up < 4; ++up) p = p.substr(0, p.find_last_of('/'));
    const std::string c = p + "/src/am_planning/..";
    if (access((c + "/config/scenarios/s1.yaml").c_str(), R_OK) == 0) return c;
  }
  return ".";
}

}  // namespace am_planning::tools
