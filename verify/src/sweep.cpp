#include "nurbs_verify/sweep.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>

namespace nurbs_verify {
namespace {

/// A whole number >= 0 written in decimal digits only, or nothing.
bool parse_count(const std::string& text, std::size_t& out) {
  if (text.empty() || text.size() > 18 ||
      !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  out = static_cast<std::size_t>(std::strtoull(text.c_str(), nullptr, 10));
  return true;
}

std::string shell_quoted(const std::string& arg) {
  const bool plain = !arg.empty() && std::all_of(arg.begin(), arg.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           std::string("-_./,:=+%@").find(c) != std::string::npos;
  });
  if (plain) return arg;
  std::string out = "'";
  for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  if (slash == std::string::npos || !parse_count(text.substr(0, slash), s.index) ||
      !parse_count(text.substr(slash + 1), s.count))
    throw SweepError("--shard: '" + text.substr(0, 40) + "' is not K/N (shard K of N, K from 0)");
  if (s.count == 0 || s.count > kMaxShards)
    throw SweepError("--shard: " + text + ": N must be 1 to " + std::to_string(kMaxShards));
  if (s.index >= s.count)
    throw SweepError("--shard: " + text + ": K must be 0 to N - 1 = " + std::to_string(s.count - 1));
  return s;
}

std::pair<std::uint64_t, std::uint64_t> shard_block(const Shard& s, std::uint64_t first, std::uint64_t count) {
  // first + floor(k count / N) without overflow: (count mod N) k < N^2 <= 10^12.
  auto start = [&](std::uint64_t k) { return first + (count / s.count) * k + (count % s.count) * k / s.count; };
  return {start(s.index), start(s.index + 1) - start(s.index)};
}

std::string sweep_command(const std::string& tool, int argc, const char* const* argv,
                          const std::vector<std::string>& ignored_values,
                          const std::vector<std::string>& ignored_flags) {
  auto listed = [](const std::vector<std::string>& names, const std::string& arg) {
    return std::find(names.begin(), names.end(), arg) != names.end();
  };
  std::string out = tool;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const std::string name = arg.substr(0, arg.find('='));
    if (listed(ignored_flags, arg)) continue;
    if (listed(ignored_values, name)) {
      if (name == arg) ++i;  // "--json OUT": skip the value too
      continue;
    }
    out += " " + shell_quoted(arg);
  }
  return out;
}

double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

nlohmann::json shard_record(const std::string& tool, const std::string& command, const Shard& shard, unsigned threads,
                            double wall_s, double cpu_s) {
  return {{"tool", tool},         {"command", command}, {"commit", NURBS_GIT_COMMIT}, {"index", shard.index},
          {"count", shard.count}, {"threads", threads}, {"wall_s", wall_s},           {"cpu_s", cpu_s}};
}

}  // namespace nurbs_verify
