#pragma once
// Counts and indices on command lines: CLI11 reads "-1" into an unsigned option as 2^64 - 1 and
// clamps 2^64, so every tool checks such values as decimal digits that fit in 64 bits first
// (Cli.BadInputIsOneLineAndExitTwo, Cyclic.BadInputIsOneLineAndExitTwo).

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdlib>
#include <string>

namespace nurbs_io {

inline const CLI::Validator kWholeNumber(
    [](std::string& v) -> std::string {
      if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos)
        return "'" + v.substr(0, 40) + "' is not a whole number >= 0";
      errno = 0;
      std::strtoull(v.c_str(), nullptr, 10);
      if (errno == ERANGE) return "'" + v.substr(0, 40) + "' does not fit in 64 bits";
      return "";
    },
    "UINT");

}  // namespace nurbs_io
