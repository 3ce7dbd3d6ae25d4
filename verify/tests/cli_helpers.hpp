#pragma once
// Running the suite's tools as a user does, for the CLI tests: exit code, stdout, stderr.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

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
