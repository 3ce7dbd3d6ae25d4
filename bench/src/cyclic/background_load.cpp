#include "background_load.hpp"

#include <chrono>
#include <cmath>
#include <thread>

namespace nurbs_cyclic {
namespace {

std::string cpu_list(const std::vector<int>& cpus) {
  std::string out;
  for (int c : cpus) out += (out.empty() ? "" : ",") + std::to_string(c);
  return out;
}

}  // namespace

BackgroundLoad::BackgroundLoad(const std::vector<int>& cpus, double seconds) {
  const std::string n = std::to_string(cpus.size());
  const std::vector<std::string> args = {"stress-ng",
                                         "--cpu",
                                         n,
                                         "--cache",
                                         n,
                                         "--vm",
                                         n,
                                         "--vm-bytes",
                                         "128M",
                                         "--taskset",
                                         cpu_list(cpus),
                                         "--timeout",
                                         std::to_string(static_cast<long>(std::ceil(seconds))) + "s",
                                         "--quiet"};
  for (const auto& a : args) command_ += (command_.empty() ? "" : " ") + a;
  try {
    stress_ng_.emplace(args, "", "");
  } catch (const nurbs_io::SpawnError& e) {
    throw LoadError(std::string("--load: ") + e.what() + " (Debian's stress-ng; ci/install-deps installs it)");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // its workers start, or it fails
  if (const auto code = stress_ng_->poll()) {
    stress_ng_.reset();
    throw LoadError("--load: stress-ng exited at once (exit code " + std::to_string(*code) + "): " + command_);
  }
}

}  // namespace nurbs_cyclic
