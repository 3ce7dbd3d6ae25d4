#include "nurbs_io/position_stream.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "nurbs_io/curve_file.hpp"
#include "nurbs_io/read_file.hpp"

namespace nurbs_io {

namespace {

/// Where each read column sits in a row (-1: absent).
struct ColumnMap {
  int x = -1, y = -1, z = -1, t = -1, line = -1;
  double x_mm = 1, y_mm = 1, z_mm = 1;  ///< mm per unit of the column: 1, or 1e-3 for x_um etc.
  std::size_t count = 0;                ///< fields a row has
};

/// mm per micrometre: a column named x_um (y_um, z_um) holds micrometres.
constexpr double kMmPerUm = 1e-3;

std::string quoted(std::string_view v) {
  constexpr std::size_t kShown = 40;
  std::string s(v.substr(0, kShown));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  return "'" + s + (v.size() > kShown ? "...'" : "'");
}

/// Row 0: no row of the file (an option's fault).
[[noreturn]] void fail(const std::string& path, std::size_t row, const std::string& what) {
  throw StreamError(path + (row ? ":" + std::to_string(row) : std::string()) + ": " + what);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

/// A row's fields: split at commas (CSV) or at runs of blanks (halsampler's table).
std::vector<std::string_view> fields_of(std::string_view row, bool csv) {
  std::vector<std::string_view> out;
  if (csv) {
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = row.find(',', start);
      out.push_back(trim(row.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
      if (comma == std::string_view::npos) return out;
      start = comma + 1;
    }
  }
  std::size_t i = 0;
  while (i < row.size()) {
    while (i < row.size() && (row[i] == ' ' || row[i] == '\t' || row[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < row.size() && row[i] != ' ' && row[i] != '\t' && row[i] != '\r') ++i;
    if (i > start) out.push_back(row.substr(start, i - start));
  }
  return out;
}

ColumnMap map_columns(const std::vector<std::string_view>& names, const std::string& path, std::size_t row,
                      const char* source) {
  ColumnMap m;
  m.count = names.size();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string_view n = names[i];
    int* slot = n == "x" || n == "x_um"   ? &m.x
                : n == "y" || n == "y_um" ? &m.y
                : n == "z" || n == "z_um" ? &m.z
                : n == "t"                ? &m.t
                : n == "line"             ? &m.line
                                          : nullptr;
    if (!slot) continue;  // a column the verifier does not read (halsampler's tag, a velocity, ...)
    if (slot == &m.x || slot == &m.y || slot == &m.z)
      (slot == &m.x ? m.x_mm : slot == &m.y ? m.y_mm : m.z_mm) = n.size() > 1 ? kMmPerUm : 1.0;
    if (*slot >= 0) fail(path, row, std::string(source) + " names column " + quoted(names[i]) + " twice");
    *slot = static_cast<int>(i);
  }
  if (m.x < 0 || m.y < 0)
    fail(path, row,
         std::string(source) +
             " has no x and y columns (it needs x, y; z, t, line optional; x_um, y_um, z_um for micrometres)");
  return m;
}

double number(std::string_view v, const char* column, const std::string& path, std::size_t row) {
  double out = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  if (v.empty() || ec != std::errc() || end != v.data() + v.size() || !std::isfinite(out))
    fail(path, row, std::string("column ") + column + ": " + quoted(v) + " is not a finite number");
  return out;
}

long whole_number(std::string_view v, const std::string& path, std::size_t row) {
  long out = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  if (v.empty() || ec != std::errc() || end != v.data() + v.size())
    fail(path, row, "column line: " + quoted(v) + " is not a whole number");
  return out;
}

/// The period from `t` (or the one given, checked against `t`): every step within
/// kStreamTimeStepTolerance of it.
void settle_period(PositionStream& s, const std::vector<std::size_t>& rows, const StreamFormat& format) {
  const auto& v = s.samples;
  if (format.period_s && !(std::isfinite(*format.period_s) && *format.period_s > 0))
    throw StreamError(s.path + ": --period must be a finite number > 0 s");
  if (!s.has_time) {
    if (!format.period_s) throw StreamError(s.path + ": no period: give --period S or a t column");
    s.period_s = *format.period_s;
    return;
  }
  const double mean = (*v.back().t - *v.front().t) / static_cast<double>(v.size() - 1);
  // A t that never advances gives no period (PositionStream.ATimeColumnThatNeverAdvancesGivesNoPeriodAndIsRefused).
  if (!format.period_s && !(mean > 0)) {
    char what[160];
    std::snprintf(what, sizeof what, "t does not advance (from %.9g s to %.9g s over the stream): no period",
                  *v.front().t, *v.back().t);
    fail(s.path, rows.back(), what);
  }
  s.period_s = format.period_s.value_or(mean);
  for (std::size_t k = 1; k < v.size(); ++k) {
    const double step = *v[k].t - *v[k - 1].t;
    if (!(std::abs(step - s.period_s) <= kStreamTimeStepTolerance * s.period_s)) {
      char what[200];
      std::snprintf(what, sizeof what,
                    "t steps by %.9g s from the row before, not the period %.9g s (%s, within %g %%)", step, s.period_s,
                    format.period_s ? "--period" : "the mean step of t", kStreamTimeStepTolerance * 100);
      fail(s.path, rows[k], what);
    }
  }
}

}  // namespace

PositionStream parse_position_stream(const std::string& text, const std::string& path, const StreamFormat& format) {
  PositionStream s;
  s.path = path;
  const bool csv = format.columns.empty();
  std::optional<ColumnMap> map;
  if (!csv) {
    std::vector<std::string_view> names(format.columns.begin(), format.columns.end());
    map = map_columns(names, path, 0, "--columns");
  }
  std::vector<std::size_t> rows;  // each sample's line in the file
  std::size_t row = 0, start = 0;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) start = 3;  // a UTF-8 byte order mark, as spreadsheets write
  while (start < text.size()) {
    // Lines end at LF, CR LF or a lone CR (old Mac exports): PositionStream.EveryLineEndingReads.
    std::size_t end = text.find_first_of("\r\n", start);
    if (end == std::string::npos) end = text.size();
    const std::string_view line = trim(std::string_view(text).substr(start, end - start));
    start = end + (text.compare(end, 2, "\r\n") == 0 ? 2 : 1);
    ++row;
    if (line.empty() || line.front() == '#') continue;
    if (line.find('\0') != std::string_view::npos) fail(path, row, "a NUL byte: not a text stream");
    const auto fields = fields_of(line, csv);
    if (!map) {  // the CSV header
      map = map_columns(fields, path, row, "the header");
      continue;
    }
    if (fields.size() != map->count)
      fail(path, row,
           std::to_string(fields.size()) + " fields where " + (csv ? "the header" : "--columns") + " names " +
               std::to_string(map->count));
    StreamSample sample;
    sample.x = number(fields[map->x], "x", path, row) * map->x_mm;
    sample.y = number(fields[map->y], "y", path, row) * map->y_mm;
    if (map->z >= 0) sample.z = number(fields[map->z], "z", path, row) * map->z_mm;
    if (map->t >= 0) sample.t = number(fields[map->t], "t", path, row);
    if (map->line >= 0) sample.line = whole_number(fields[map->line], path, row);
    s.samples.push_back(sample);
    rows.push_back(row);
  }
  if (s.samples.size() < kMinStreamSamples)
    throw StreamError(path + ": " + std::to_string(s.samples.size()) + " samples: a stream needs at least " +
                      std::to_string(kMinStreamSamples));
  s.has_time = map->t >= 0;
  s.has_line = map->line >= 0;
  settle_period(s, rows, format);
  return s;
}

PositionStream read_position_stream(const std::string& path, const StreamFormat& format) {
  std::string text;
  try {
    text = read_file_limited(path, kMaxStreamFileBytes, "the stream");
  } catch (const CurveFileError& e) {  // a stream's faults are StreamErrors, whoever found them
    throw StreamError(e.what());
  }
  return parse_position_stream(text, path, format);
}

}  // namespace nurbs_io
