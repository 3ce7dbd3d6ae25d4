#include "nurbs_io/bounded_json.hpp"

#include "nurbs_io/curve_file.hpp"

namespace nurbs_io {
namespace {

/// A parser's message cut to 200 characters (it quotes the offending token whole).
std::string cut(const std::string& s) { return s.size() > 200 ? s.substr(0, 197) + "..." : s; }

}  // namespace

nlohmann::json parse_bounded_json(const std::string& text, const std::string& path) {
  using nlohmann::json;
  bool too_deep = false;
  const json::parser_callback_t bounded = [&](int depth, json::parse_event_t event, json&) {
    if (depth > kMaxJsonDepth &&
        (event == json::parse_event_t::object_start || event == json::parse_event_t::array_start))
      too_deep = true;
    return !too_deep;
  };
  json root;
  try {
    root = json::parse(text, bounded);
  } catch (const json::parse_error& e) {  // nlohmann's message is one line and names the byte offset
    throw CurveFileError(path + ": not valid JSON (" + cut(e.what()) + ")");
  } catch (const json::exception& e) {  // e.g. out_of_range: a number literal overflows a double
    throw CurveFileError(path + ": unreadable number in JSON (" + cut(e.what()) + ")");
  }
  if (too_deep) throw CurveFileError(path + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  return root;
}

}  // namespace nurbs_io
