#pragma once
// A recorded position stream: the commanded positions a controller produced, one sample per
// servo period, read from a CSV file with a header or from the whitespace table LinuxCNC's
// halsampler writes (its columns named by a column map).

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace nurbs_io {

/// One sample: the commanded position (mm), its time (s) and program line when the stream has them.
struct StreamSample {
  double x = 0, y = 0, z = 0;
  std::optional<double> t;
  std::optional<long> line;
};

struct PositionStream {
  std::string path;
  std::vector<StreamSample> samples;
  double period_s = 0;  ///< from --period, or the mean step of `t`
  bool has_time = false, has_line = false;
};

/// How to read a stream: `columns` names the columns of a table without a header (halsampler's:
/// e.g. tag,x,y,z,v,line,type; x, y, z, t and line are read, every other name is skipped; x_um,
/// y_um, z_um are positions in micrometres, for tables printed to a fixed 6 decimals);
/// empty: the file is CSV whose header names them. `period_s`: the servo period, else from t.
struct StreamFormat {
  std::vector<std::string> columns;
  std::optional<double> period_s;
};

/// Raised for every defect of a stream; what() is one line naming the file, the row (1-based,
/// as an editor counts lines) and the value.
class StreamError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Largest stream file accepted, bytes (about 5 million samples of halsampler's table), and
/// the fewest samples a stream must have (two make one period).
inline constexpr std::size_t kMaxStreamFileBytes = 256u << 20;
inline constexpr std::size_t kMinStreamSamples = 2;

/// How far a step of `t` may stray from the period, as a fraction of it (dimensionless):
/// 0.1 %, above the rounding of a time printed to the microsecond at T = 1 ms.
inline constexpr double kStreamTimeStepTolerance = 1e-3;

/// Reads and checks a stream: finite numbers, at least kMinStreamSamples, t strictly uniform
/// within kStreamTimeStepTolerance of the period, the period given or derivable from t.
PositionStream read_position_stream(const std::string& path, const StreamFormat& format);

/// As read_position_stream, from the text of the file (path is used in messages only).
PositionStream parse_position_stream(const std::string& text, const std::string& path, const StreamFormat& format);

}  // namespace nurbs_io
