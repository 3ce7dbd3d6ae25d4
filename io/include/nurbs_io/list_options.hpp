#pragma once
// Lists on command lines (--feed 30,60,100): an empty item ("1,2,,3", "30,") is a typo, not a
// shorter list. CLI11 drops empty items silently, so every tool scans its list options' values
// before parsing (Cli.AnEmptyListItemIsATypo).

#include <CLI/CLI.hpp>

#include <cstddef>
#include <string>
#include <string_view>

namespace nurbs_io {

/// The 1-based index of the first empty item of `list` split at `delimiter`, or 0 (also for an
/// empty list: the option's own check names that).
inline std::size_t empty_list_item(std::string_view list, char delimiter) {
  if (list.empty()) return 0;
  std::size_t item = 1;
  for (std::size_t at = 0;; ++item) {
    const std::size_t end = std::min(list.find(delimiter, at), list.size());
    if (end == at) return item;
    if (end == list.size()) return 0;
    at = end + 1;
  }
}

/// Throws CLI::ValidationError naming the option, the item and the list where a value given to a
/// list option of `app` (one with a delimiter) has an empty item.
inline void refuse_empty_list_items(const CLI::App& app, int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg.size() < 3 || arg.substr(0, 2) != "--") continue;
    const std::size_t eq = arg.find('=');
    const std::string name(arg.substr(0, eq));
    const CLI::Option* option = app.get_option_no_throw(name);
    if (!option || option->get_delimiter() == '\0') continue;
    std::string_view value;
    if (eq != std::string_view::npos)
      value = arg.substr(eq + 1);
    else if (i + 1 < argc)
      value = argv[++i];
    else
      continue;  // CLI11 reports the missing value
    if (const std::size_t item = empty_list_item(value, option->get_delimiter()))
      throw CLI::ValidationError(name, "item " + std::to_string(item) + " of '" + std::string(value) +
                                           "' is empty (a typo: the list would run without it)");
  }
}

}  // namespace nurbs_io
