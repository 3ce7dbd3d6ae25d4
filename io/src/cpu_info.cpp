#include "nurbs_io/cpu_info.hpp"

#include <fstream>
#include <utility>

namespace nurbs_io {
namespace {

/// The name of an Arm core from /proc/cpuinfo's "CPU part" (aarch64 kernels print no model
/// name; the boards CNC retrofits use).
std::string arm_core_name(const std::string& implementer, const std::string& part) {
  if (implementer != "0x41") return "Arm implementer " + implementer + " part " + part;
  static const std::pair<const char*, const char*> kParts[] = {
      {"0xd03", "Cortex-A53"},  {"0xd04", "Cortex-A35"},  {"0xd05", "Cortex-A55"},  {"0xd07", "Cortex-A57"},
      {"0xd08", "Cortex-A72"},  {"0xd09", "Cortex-A73"},  {"0xd0a", "Cortex-A75"},  {"0xd0b", "Cortex-A76"},
      {"0xd0c", "Neoverse-N1"}, {"0xd0d", "Cortex-A77"},  {"0xd40", "Neoverse-V1"}, {"0xd41", "Cortex-A78"},
      {"0xd44", "Cortex-X1"},   {"0xd46", "Cortex-A510"}, {"0xd47", "Cortex-A710"}, {"0xd49", "Neoverse-N2"},
      {"0xd4f", "Neoverse-V2"}, {"0xd4b", "Cortex-A78C"}};
  for (const auto& [id, name] : kParts)
    if (part == id) return name;
  return "Arm part " + part;
}

}  // namespace

CpuInfo cpu_info() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model_name, board, implementer, part;
  bool x86 = false, arm = false;
  auto value = [&] { return line.substr(line.find(':') + 2); };
  while (std::getline(in, line)) {
    if (line.find(':') == std::string::npos) continue;
    if (line.rfind("model name", 0) == 0 && model_name.empty()) model_name = value();
    if (line.rfind("vendor_id", 0) == 0) x86 = true;
    if (line.rfind("Model", 0) == 0) board = value();  // Raspberry Pi and other device-tree boards
    if (line.rfind("CPU implementer", 0) == 0 && implementer.empty()) implementer = value(), arm = true;
    if (line.rfind("CPU part", 0) == 0 && part.empty()) part = value();
  }
  CpuInfo out;
  out.arch = x86 ? "x86_64" : arm ? "aarch64" : "unknown";
  if (!model_name.empty())
    out.model = model_name;
  else if (arm)
    out.model = arm_core_name(implementer, part);
  else
    out.model = "unknown";
  if (!board.empty()) out.model += " (" + board + ")";
  return out;
}

}  // namespace nurbs_io
