#pragma once
// The machine's processor as /proc/cpuinfo describes it, for the context every tool's JSON
// records (x86: its model name; aarch64 kernels print none: the Arm core's name from
// "CPU part", and the board's "Model" where the device tree gives one).

#include <string>

namespace nurbs_io {

struct CpuInfo {
  std::string model;  ///< "AMD EPYC 9R14", "Cortex-A72 (Raspberry Pi 4 Model B Rev 1.4)"
  std::string arch;   ///< the architecture /proc/cpuinfo describes: x86_64, aarch64, unknown
};

/// Reads /proc/cpuinfo ("unknown" model and arch where it says nothing usable).
CpuInfo cpu_info();

}  // namespace nurbs_io
