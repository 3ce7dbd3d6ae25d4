#pragma once
// nurbs-merge's work: shard results (nurbs-stress or nurbs-verify --shard K/N --json) read and
// checked to be one whole sweep, then merged into the result the unsharded run writes: the same
// counts, failures and worst figures, bit for bit; only the "shard" record (times summed over
// the shards) and verify's context (the first shard's) tell them apart.

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "nurbs_verify/sweep.hpp"

namespace nurbs_merge {

/// The largest shard result read, bytes (a stress shard is a few KB, a verify shard ~2 KB a run).
inline constexpr std::size_t kMaxShardBytes = std::size_t{64} << 20;
/// The most all the shards of one merge may hold together, bytes: parsed, JSON takes ~15x.
inline constexpr std::size_t kMaxSweepBytes = std::size_t{256} << 20;

struct Merged {
  nlohmann::json doc;    ///< the merged result, in the unsharded run's format
  std::size_t failures;  ///< failed cases (stress) or gate failures (verify)
  std::string summary;   ///< one line for stdout
};

/// Reads and merges the shard results. Throws nurbs_verify::SweepError, one line naming the
/// file, shard or run: a file that is no shard result, a shard of another tool, command, commit
/// or shard count, a shard given twice, shards missing.
Merged merge_shards(const std::vector<std::string>& paths);

}  // namespace nurbs_merge
