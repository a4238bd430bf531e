#pragma once
// Runs the gale program built with the tests (GALE_CLI) and captures what it prints.

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace gale::testing {

struct CliResult {
  int status = -1;     // exit status; -1 when it did not exit normally
  std::string output;  // stdout and stderr together
};

/// `gale ARGS` through the shell, with `env` (for example "GALE_X=1") in front when not empty.
inline CliResult runCli(const std::string& args, const std::string& env = "") {
  const std::string command = env + (env.empty() ? "" : " ") + GALE_CLI + " " + args + " 2>&1";
  CliResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.output.append(buffer, n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// Path of a shipped scene, scenes/NAME.scene.
inline std::string shippedScene(const std::string& name) {
  return std::string(GALE_SOURCE_DIR) + "/scenes/" + name + ".scene";
}

/// The cells of a comma-separated file, row by row (no quoting: gale's CSV has none).
inline std::vector<std::vector<std::string>> readCsvCells(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace gale::testing
