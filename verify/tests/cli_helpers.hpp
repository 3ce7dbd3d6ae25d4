#pragma once
// Running the suite's tools as a user does, for the CLI tests: exit code, stdout, stderr.

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace cli_test {

struct Result {
  int exit_code;
  std::string out, err;
};

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The cells of a CSV (with a header) split on commas, the last one kept even if empty.
inline std::vector<std::vector<std::string>> csv_rows(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(csv);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> cells;
    std::istringstream in(line + ",");
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

/// One named column of a trace, row by row (header left out; empty if the header lacks it).
inline std::vector<std::string> trace_column(const std::string& csv, const std::string& name) {
  const auto rows = csv_rows(csv);
  std::vector<std::string> out;
  if (rows.empty()) return out;
  const auto at = std::find(rows[0].begin(), rows[0].end(), name);
  if (at == rows[0].end()) return out;
  const auto i = static_cast<std::size_t>(at - rows[0].begin());
  for (std::size_t r = 1; r < rows.size(); ++r) out.push_back(i < rows[r].size() ? rows[r][i] : "");
  return out;
}

inline Result run_tool(const std::string& tool, const std::string& args) {
  const std::string dir = ::testing::TempDir();
  // ctest runs tests as parallel processes: name the capture files after this one.
  const std::string tag = std::to_string(getpid());
  const std::string out = dir + "cli_out_" + tag + ".txt", err = dir + "cli_err_" + tag + ".txt";
  const std::string cmd = tool + " " + args + " >" + out + " 2>" + err + " </dev/null";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(out), read_file(err)};
}

inline std::string curve(const std::string& name) { return std::string(NURBS_DATA_DIR) + "/curves/" + name + ".json"; }

inline std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

inline Result run(const std::string& args) { return run_tool(NURBS_VERIFY_BIN, args); }

}  // namespace cli_test

using namespace cli_test;  // NOLINT: the tests read as calls of the tools
