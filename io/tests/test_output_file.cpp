// How the tools write: never over an input or another output (through links and ".." too),
// a failed write is an error, and an unfinished file never replaces the old one.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "nurbs_io/output_file.hpp"

namespace {

namespace fs = std::filesystem;
using nurbs_io::OutputError;

std::string folder(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string collision(const std::vector<std::pair<std::string, std::string>>& outputs,
                      const std::vector<std::string>& inputs) {
  try {
    nurbs_io::refuse_collisions(outputs, inputs);
  } catch (const OutputError& e) {
    return e.what();
  }
  return "";
}

TEST(OutputFile, AnOutputThatIsAnInputOrAnotherOutputIsRefused) {
  const std::string dir = folder("collisions");
  std::ofstream(dir + "/c.json") << "curve";
  fs::create_symlink(dir + "/c.json", dir + "/link.json");
  EXPECT_EQ(collision({{"--trace", dir + "/c.json"}}, {dir + "/c.json"}),
            "--trace: '" + dir + "/c.json' is the input file '" + dir + "/c.json'; refusing to write over it");
  EXPECT_NE(collision({{"--json", dir + "/link.json"}}, {dir + "/c.json"}).find("is the input file"),
            std::string::npos);
  EXPECT_NE(collision({{"--json", dir + "/x/../c.json"}}, {dir + "/c.json"}).find("is the input file"),
            std::string::npos);
  EXPECT_EQ(collision({{"--json", dir + "/out.json"}, {"--trace", dir + "/out.json"}}, {dir + "/c.json"}),
            "--trace: '" + dir + "/out.json' is the --json file; refusing to write over it");
  EXPECT_EQ(collision({{"--json", dir + "/out.json"}, {"--trace", dir + "/t.csv"}}, {dir + "/c.json"}), "");
}

TEST(OutputFile, AnUnfinishedFileLeavesTheOldOneWhole) {
  const std::string dir = folder("unfinished");
  const std::string path = dir + "/result.json";
  std::ofstream(path) << "old";
  {
    nurbs_io::OutputFile f(path, "--json");
    f.stream() << "new, but never committed";
  }
  EXPECT_EQ(read(path), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1) << "temporary file left";
  nurbs_io::write_file(path, "new", "--json");
  EXPECT_EQ(read(path), "new");
}

TEST(OutputFile, AFailedWriteIsAnError) {
  try {
    nurbs_io::write_file("/dev/full", std::string(1 << 16, 'x'), "--markdown");
    ADD_FAILURE() << "writing to /dev/full succeeded";
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()), "--markdown: cannot write '/dev/full' (a write failed: disk full?)");
  }
  EXPECT_TRUE(fs::exists("/dev/full")) << "the device must never be replaced";
  EXPECT_THROW(nurbs_io::write_file("/nonexistent-dir/x.json", "x", "--json"), OutputError);
}

}  // namespace
