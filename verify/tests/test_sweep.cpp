// Sharded sweeps as a user runs them: nurbs-stress and nurbs-verify with --shard K/N --json,
// merged by nurbs-merge into exactly what the unsharded run writes; a set of shards that is not
// one whole sweep is refused, naming the file or shard.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"

namespace {

using nlohmann::json;

std::string temp(const std::string& name) { return ::testing::TempDir() + "sweep_" + name; }

json read_json(const std::string& path) { return json::parse(read_file(path)); }

/// A result without what tells a merge from an unsharded run: its shard record (times) and
/// verify's context (host, date).
json comparable(json doc) {
  doc.erase("shard");
  doc.erase("context");
  return doc;
}

/// Runs `tool args` once unsharded and as N shards, merges them; returns (unsharded, merged).
std::pair<json, json> sharded_and_whole(const std::string& tool, const std::string& name, const std::string& args,
                                        std::size_t shards, int expected_exit) {
  const std::string whole = temp(name + "-whole.json");
  EXPECT_EQ(run_tool(tool, args + " --json " + whole).exit_code, expected_exit);
  std::string files;
  for (std::size_t k = 0; k < shards; ++k) {
    const std::string shard = temp(name + "-" + std::to_string(k) + ".json");
    const Result r = run_tool(
        tool, args + " --shard " + std::to_string(k) + "/" + std::to_string(shards) + " --threads 1 --json " + shard);
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
    files += " " + shard;
  }
  const std::string merged = temp(name + "-merged.json");
  const Result m = run_tool(NURBS_MERGE_BIN, files + " --json " + merged);
  EXPECT_EQ(m.exit_code, expected_exit) << m.err;
  return {read_json(whole), read_json(merged)};
}

TEST(Sweep, StressShardsMergeToTheUnshardedRunBitForBit) {
  // The bare C plug-in fails some cases: failures, their replay commands and worst figures merge too.
  const std::string args =
      "--seed 3 --count 60 --quiet --variant taylor2,chord-limited,batched --plugin " NURBS_C_PLUGIN ":c-taylor2-bare";
  const auto [whole, merged] = sharded_and_whole(NURBS_STRESS_BIN, "stress", args, 4, 1);
  EXPECT_GT(whole["failed_cases"].get<int>(), 0);
  EXPECT_EQ(whole["figures"]["runs"], 60 * 4 * 2);  // each case and its curl companion
  EXPECT_EQ(comparable(merged), comparable(whole));
  EXPECT_EQ(merged["shard"]["merged_shards"], 4);
  const std::string replay = whole["failures"][0]["replay"];
  EXPECT_NE(replay.find("--case"), std::string::npos) << replay;
  EXPECT_NE(replay.find(":c-taylor2-bare"), std::string::npos) << "the replay runs the plug-in: " << replay;
}

TEST(Sweep, VerifyShardsMergeToTheUnshardedRunBitForBit) {
  // A toolpath of two segments (its totals stay in one shard), a curve, a plug-in and batched lanes.
  const std::string args = "--curve " + std::string(NURBS_DATA_DIR) + "/toolpaths/two-lobes-g52.ngc," +
                           curve("paper-table1") +
                           " --variant taylor2,chord-limited,batched,plugin:" NURBS_C_PLUGIN
                           " --chord-tol 0.001 --feed 200 --period 0.001 --max-chord-error 0.001 --quiet";
  const auto [whole, merged] = sharded_and_whole(NURBS_VERIFY_BIN, "verify", args, 3, 1);
  EXPECT_EQ(whole["runs_total"], 3 * 4);  // 3 segments x 4 kinds
  EXPECT_FALSE(whole["paths"].empty());
  EXPECT_FALSE(whole["failures"].empty());
  EXPECT_EQ(comparable(merged), comparable(whole));
  // A failure's replay command runs that run alone and fails it again.
  const json& failure = whole["failures"][0];
  const std::string replay = failure["replay"];
  const std::string alone = temp("alone.json");
  const Result r = run_tool(NURBS_VERIFY_BIN, replay.substr(replay.find(' ') + 1) + " --json " + alone);
  EXPECT_EQ(r.exit_code, 1) << replay;
  EXPECT_EQ(read_json(alone)["runs"][0]["run_index"], failure["run_index"]);
}

TEST(Sweep, AMissingDuplicatedOrForeignShardIsRefusedByName) {
  std::vector<std::string> shard;
  for (int k = 0; k < 3; ++k) {
    shard.push_back(temp("set-" + std::to_string(k) + ".json"));
    ASSERT_EQ(run_tool(NURBS_STRESS_BIN, "--seed 5 --count 9 --quiet --variant taylor2 --shard " + std::to_string(k) +
                                             "/3 --json " + shard.back())
                  .exit_code,
              0);
  }
  const std::string foreign = temp("foreign.json");
  ASSERT_EQ(run_tool(NURBS_STRESS_BIN, "--seed 6 --count 9 --quiet --variant taylor2 --shard 1/3 --json " + foreign)
                .exit_code,
            0);
  auto refused = [](const std::string& files, const std::string& part) {
    const Result r = run_tool(NURBS_MERGE_BIN, files);
    EXPECT_EQ(r.exit_code, 2) << files << ": " << r.out;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
  };
  refused(shard[0] + " " + shard[2], "shard 1 of 3 missing");
  refused(shard[0] + " " + shard[1] + " " + shard[1] + " " + shard[2], "shard 1/3 given twice");
  refused(shard[0] + " " + foreign + " " + shard[2], "foreign.json: a shard of another sweep: command");
  refused(shard[0] + " " + curve("paper-table1"), "paper-table1.json: no \"shard\" record");
  EXPECT_EQ(run_tool(NURBS_MERGE_BIN, shard[0] + " " + shard[1] + " " + shard[2]).exit_code, 0);
}

// A merge checks each stress shard's counts against what it holds, and the shards against the
// files given (not a table of the count they claim), refusing what does not add up by name.
/// nurbs-merge of `good` changed by `change`, beside the shard at `other`: exit 2 saying `what`.
void expect_merge_refused(const json& good, const std::function<void(json&)>& change, const std::string& other,
                          const std::string& what) {
  json bad = good;
  change(bad);
  // Named after the test: two tests that use this run side by side under ctest -j.
  const std::string path =
      temp(std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-changed-shard.json");
  std::ofstream(path) << bad.dump();
  const Result r = run_tool(NURBS_MERGE_BIN, path + " " + other);
  EXPECT_EQ(r.exit_code, 2) << what << ": " << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
}

TEST(Sweep, AStressShardWhoseCountsDoNotAddUpIsRefusedByName) {
  std::string files[2];
  for (int k = 0; k < 2; ++k) {
    files[k] = temp("counts-" + std::to_string(k) + ".json");
    run_tool(NURBS_STRESS_BIN, "--seed 3 --count 20 --quiet --variant taylor2 --plugin " NURBS_C_PLUGIN
                               ":c-taylor2-bare --threads 1 --shard " +
                                   std::to_string(k) + "/2 --json " + files[k]);
  }
  const json good = read_json(files[0]);
  ASSERT_GT(good["failed_cases"].get<int>(), 0);
  const auto refused = [&](const std::function<void(json&)>& change, const std::string& what) {
    expect_merge_refused(good, change, files[1], what);
  };
  refused([](json& d) { d["failed_cases"] = 1ull << 63; }, "\"failed_cases\" 9223372036854775808 is more than its 10");
  refused([](json& d) { d["failed_cases"] = -5; }, "\"failed_cases\" -5 is no whole number");
  refused([](json& d) { d["failures"] = json::array(); }, "0 failures listed for \"failed_cases\"");
  refused([](json& d) { d["failures"][0]["case"] = 15; }, "failures[0] is case 15, outside its cases 0..9");
  refused([](json& d) { d["figures"]["runs"] = "many"; }, "\"figures.runs\" \"many\" is no whole number");
  // Both shards claiming a sweep of 1e9 shards: the answer names the first missing, no 8 GB table.
  json a = good, b = read_json(files[1]);
  a["shard"]["count"] = b["shard"]["count"] = 1000000000;
  std::ofstream(temp("counts-a.json")) << a.dump();
  std::ofstream(temp("counts-b.json")) << b.dump();
  const Result r = run_tool(NURBS_MERGE_BIN, temp("counts-a.json") + " " + temp("counts-b.json"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("shards 2, 3, 4, 5, 6, 7, 8, 9, 10, 11 and 999999988 more of 1000000000 missing"),
            std::string::npos)
      << r.err;
}

// Shards a merge must not read (a FIFO, a folder, one over kMaxShardBytes, one nested 50,000
// deep) and verify shards whose counts do not add up: each named, exit 2, in bounded work.
TEST(Sweep, AShardThatCannotBeReadOrDoesNotAddUpIsRefusedByName) {
  const std::string fifo = temp("fifo-shard.json"), folder = temp("folder-shard.json");
  std::remove(fifo.c_str());
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::filesystem::create_directories(folder);
  const std::string big = temp("big-shard.json"), deep = temp("deep-shard.json");
  std::ofstream(big) << "{}";
  std::filesystem::resize_file(big, (64u << 20) + 1);  // nurbs_merge::kMaxShardBytes + 1, sparse
  std::ofstream(deep) << R"({"shard": )" << std::string(50000, '[') << std::string(50000, ']') << "}";
  for (const auto& [path, what] : std::vector<std::pair<std::string, std::string>>{
           {fifo, "fifo-shard.json: the shard result is not a regular file"},
           {folder, "folder-shard.json: the shard result is not a regular file"},
           {big, "big-shard.json: the shard result of 67108865 bytes exceeds the limit of 67108864"},
           {deep, "deep-shard.json: JSON nested deeper than 64 levels"}}) {
    const Result r = run_tool(NURBS_MERGE_BIN, path);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  }
  std::string files[2];
  for (int k = 0; k < 2; ++k) {
    files[k] = temp("verify-counts-" + std::to_string(k) + ".json");
    run_tool(NURBS_VERIFY_BIN, "--curve " + curve("paper-table1") + "," + curve("circle-r10") +
                                   " --variant taylor2 --feed 200 --period 0.001 --max-chord-error 0.001 --quiet "
                                   "--threads 1 --shard " +
                                   std::to_string(k) + "/2 --json " + files[k]);
  }
  const json good = read_json(files[0]);
  ASSERT_FALSE(good["failures"].empty());
  const auto refused = [&](const std::function<void(json&)>& change, const std::string& what) {
    expect_merge_refused(good, change, files[1], what);
  };
  refused([](json& d) { d["failures"][0]["run_index"] = 1; }, "a failure of run 1, which is not among its runs");
  refused([](json& d) { d["failures"][0].erase("run_index"); }, "a failure without a whole run_index");
  // A plan of 1e12 runs claimed alike by both: the first missing are named at once, no 1e12 loop.
  json a = good, b = read_json(files[1]);
  a["runs_total"] = b["runs_total"] = 1000000000000;
  std::ofstream(temp("verify-a.json")) << a.dump();
  std::ofstream(temp("verify-b.json")) << b.dump();
  const Result r = run_tool(NURBS_MERGE_BIN, temp("verify-a.json") + " " + temp("verify-b.json"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("runs 2, 3, 4, 5, 6, 7, 8, 9, 10, 11 and 999999999988 more of 1000000000000 are in no shard"),
            std::string::npos)
      << r.err;
}

TEST(Sweep, AKilledShardLeavesNoResultAndTheMergeNamesItMissing) {
  // Shard 0 is the butterfly at 10 mm/s (about 12 s by the 50-digit tier: long enough to be
  // killed in its run; 0.5 s certified), shard 1 the circle (about 1 s).
  const std::string args = "--curve " + curve("butterfly") + "," + curve("circle-r10") +
                           " --variant taylor2 --feed 10 --period 0.001 --quiet --threads 1 --reference mp50 --shard ";
  const std::string killed = temp("killed.json"), pid_file = temp("killed.pid");
  std::filesystem::remove(killed);
  const std::string cmd =
      std::string(NURBS_VERIFY_BIN) + " " + args + "0/2 --json " + killed + " >/dev/null 2>&1 & echo $! > " + pid_file;
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(kill(std::stoi(read_file(pid_file)), SIGKILL), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_FALSE(std::filesystem::exists(killed));  // and no temporary file beside it
  for (const auto& entry : std::filesystem::directory_iterator(::testing::TempDir()))
    EXPECT_EQ(entry.path().filename().string().find("sweep_killed.json."), std::string::npos) << entry.path();
  const std::string survivor = temp("survivor.json");
  ASSERT_EQ(run(args + "1/2 --json " + survivor).exit_code, 0);
  const Result r = run_tool(NURBS_MERGE_BIN, survivor);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("shard 0 of 2 missing"), std::string::npos) << r.err;
}

TEST(Sweep, BadShardOptionsAreOneLineAndExitTwo) {
  for (const std::string& bad : {"2/2", "x", "1/0", "-1/3", "1/", "''"}) {  // '': given empty, no whole sweep
    const Result s = run_tool(NURBS_STRESS_BIN, "--count 4 --shard " + bad);
    EXPECT_EQ(s.exit_code, 2) << bad;
    EXPECT_NE(s.err.find("--shard"), std::string::npos) << s.err;
    const Result v =
        run("--curve " + curve("paper-table1") + " --variant taylor2 --feed 30 --period 0.001 --shard " + bad);
    EXPECT_EQ(v.exit_code, 2) << bad;
    EXPECT_NE(v.err.find("--shard"), std::string::npos) << v.err;
  }
  const Result v = run("--curve " + curve("paper-table1") + " --variant taylor2 --feed 30 --period 0.001 --run 1");
  EXPECT_EQ(v.exit_code, 2);
  EXPECT_NE(v.err.find("--run 1: the plan has runs 0 to 0"), std::string::npos) << v.err;
  const Result negative =
      run("--curve " + curve("paper-table1") + " --variant taylor2 --feed 30 --period 0.001 --run -1");
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_NE(negative.err.find("--run: '-1' is not a whole number >= 0"), std::string::npos) << negative.err;
}

}  // namespace
