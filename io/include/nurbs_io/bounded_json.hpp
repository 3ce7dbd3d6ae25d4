#pragma once
// JSON parsed with its nesting bounded while parsing: the suite's files are a few levels deep,
// and a value nested 10^5 deep would exhaust the stack of whatever walks it (or write a merged
// file gigabytes of indentation long).

#include <string>

#include <nlohmann/json.hpp>

namespace nurbs_io {

/// Levels of nesting an input's JSON may have: a curve file has three, a result about eight.
inline constexpr int kMaxJsonDepth = 64;

/// Parses `text`. Throws CurveFileError, one line naming `path`: not JSON (with nlohmann's
/// offset), a number that overflows a double, nesting deeper than kMaxJsonDepth.
nlohmann::json parse_bounded_json(const std::string& text, const std::string& path);

}  // namespace nurbs_io
