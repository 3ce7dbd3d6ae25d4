#pragma once
// The error raised when curve data break a NURBS rule. Raised only while a curve is
// built (never by evaluation or by a period step), so a loader can turn it into one line
// naming the field, the index and the offending value.

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

namespace nurbs {

class CurveError : public std::invalid_argument {
 public:
  /// field: the curve-file field ("degree", "knots", "control_points", "weights");
  /// index: the element, if the rule concerns one; value: the offending value as text.
  CurveError(std::string field, std::optional<std::size_t> index, std::string value, const std::string& rule)
      : std::invalid_argument(compose(field, index, value, rule)),
        field_(std::move(field)),
        index_(index),
        value_(std::move(value)) {}

  const std::string& field() const noexcept { return field_; }
  const std::optional<std::size_t>& index() const noexcept { return index_; }
  const std::string& value() const noexcept { return value_; }

 private:
  static std::string compose(const std::string& field, std::optional<std::size_t> index, const std::string& value,
                             const std::string& rule) {
    std::string s = "field '" + field + "'";
    if (index) s += ", index " + std::to_string(*index);
    if (!value.empty()) s += ", value " + value;
    return s + ": " + rule;
  }

  std::string field_;
  std::optional<std::size_t> index_;
  std::string value_;
};

}  // namespace nurbs
