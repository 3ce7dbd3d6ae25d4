#pragma once
// Sweeps split into shards: --shard K/N of nurbs-stress and nurbs-verify, and the record every
// shard result carries so that nurbs-merge can check that a set of shards is one whole sweep.
// A shard result is written once, at the end, through a temporary file renamed over its name:
// a shard that crashes or is killed leaves none, and the merge names it as missing.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace nurbs_verify {

/// Bad --shard value, or a shard set that is not one sweep (exit 2): one line naming it.
struct SweepError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// Shard `index` of `count` (--shard K/N, K from 0).
struct Shard {
  std::size_t index = 0, count = 1;
};

/// Most shards one sweep may have (far above a default Slurm's MaxArraySize of 1001).
inline constexpr std::size_t kMaxShards = 1'000'000;

/// Most failures a result lists (the lowest cases; its count stays exact), so that a sweep where
/// most cases fail keeps bounded memory. A merge keeps the same lowest ones: shards are blocks
/// in case order, so the first of their lists are the first of the whole.
inline constexpr std::size_t kMaxListedFailures = 10000;

/// "K/N" as a shard; throws SweepError naming the text.
Shard parse_shard(const std::string& text);

/// Shard s's cases of [first, first + count): a contiguous block, block sizes differing by at
/// most one, the blocks in shard order. Returns (first case, number of cases).
std::pair<std::uint64_t, std::uint64_t> shard_block(const Shard& s, std::uint64_t first, std::uint64_t count);

/// The command that names a sweep: the tool's name and its arguments without the ones that
/// change no result (`ignored_values` take a value, `ignored_flags` none), shell-quoted.
/// Every shard of one sweep has the same; an unsharded run of it too.
std::string sweep_command(const std::string& tool, int argc, const char* const* argv,
                          const std::vector<std::string>& ignored_values,
                          const std::vector<std::string>& ignored_flags);

/// User plus system CPU time of this process so far, s.
double process_cpu_seconds();

/// The "shard" object of a result file: tool, command, commit, shard index and count (count 1
/// for an unsharded run), threads, wall and CPU time.
nlohmann::json shard_record(const std::string& tool, const std::string& command, const Shard& shard, unsigned threads,
                            double wall_s, double cpu_s);

}  // namespace nurbs_verify
