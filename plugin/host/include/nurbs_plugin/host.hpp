#pragma once
// The plug-in host: an interpolator its user compiled against plugin/include/nurbs_interp/plugin.h,
// loaded at run time and run like a core variant by nurbs-verify, nurbs-stress and nurbs-bench;
// never trusted: every period it returns is checked before anyone measures it.

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "nurbs/period.hpp"
#include "nurbs_interp/plugin.h"
#include "nurbs_io/curve_file.hpp"
#include "nurbs_plugin/stdout_capture.hpp"
#include "nurbs_verify/gates.hpp"

namespace nurbs_plugin {

/// A plug-in that cannot be used at all (exit 2): a file that is no shared library, a missing
/// symbol, another ABI version, no interpolator of the name asked, create() refusing.
class PluginError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Where a plug-in's library is loaded: in this process, or (--isolate) only in child processes,
/// so that its constructors, like its calls, cannot end or crash the tool.
enum class Loading { kHere, kInChildren };

class Plugin {
 public:
  /// Loads `path` and the interpolator `name` of it (its default when empty): kHere in this
  /// process (exit() from a constructor of the library ends the tool with one line, exit 1);
  /// kInChildren in a child that reports what it found and ends (its crash, exit or hang while
  /// loading is a PluginError). Throws PluginError, also for a name of its own that is empty,
  /// longer than kMaxPluginNameLength, or holds a '/', a '\\' or a non-printable character.
  Plugin(const std::string& path, const std::string& name, Loading loading = Loading::kHere);
  ~Plugin();
  Plugin(const Plugin&) = delete;
  Plugin& operator=(const Plugin&) = delete;

  /// The library's table; a Plugin of Loading::kInChildren has none (loaded_here() is false).
  const nurbs_plugin_api& api() const { return *api_; }
  bool loaded_here() const { return api_ != nullptr; }
  const std::string& path() const { return path_; }
  const std::string& selector() const { return selector_; }  ///< the NAME it was asked for ("" for its default)
  const std::string& name() const { return name_; }          ///< the interpolator's own name
  const std::string& sha256() const { return sha256_; }      ///< of the file, hex
  int abi_version() const { return abi_version_; }
  /// What it declares itself (ABI 2; a version-1 plug-in is a constant-feed update).
  nurbs_plugin_kind kind() const { return kind_; }
  bool is_planner() const { return kind_ == NURBS_PLUGIN_PLANNER; }
  /// The NURBS_PLUGIN_KEEPS_* limits a planner keeps (0 for a constant-feed update).
  std::uint32_t keeps() const { return keeps_; }

 private:
  /// `on_exit` reports exit() from the library's constructors or its entry (call_watch.hpp).
  void load_here(const std::string& name, void (*on_exit)(const void*, const char*, const char*), const void* context);
  void probe_in_child();
  Plugin() = default;  ///< the probing child's, loaded by load_here

  std::string path_, selector_, name_, sha256_;
  int abi_version_ = 0;
  nurbs_plugin_kind kind_ = NURBS_PLUGIN_CONSTANT_FEED;
  std::uint32_t keeps_ = 0;
  void* handle_ = nullptr;
  const nurbs_plugin_api* api_ = nullptr;
};

/// One interpolator of a plug-in over one curve: create() on construction (PluginError with its
/// message when it refuses), destroy() on destruction; the curve is viewed, not copied, and must
/// outlive it. The settings it is handed are given_settings(plugin, settings).
class PluginInstance {
 public:
  PluginInstance(const Plugin& plugin, const nurbs_io::CurveData& curve, const nurbs_plugin_settings& settings);
  ~PluginInstance();
  PluginInstance(const PluginInstance&) = delete;
  PluginInstance& operator=(const PluginInstance&) = delete;
  /// The plug-in's step(): its return code (0 is success), the period filled.
  int step(nurbs_plugin_period& out) { return api_->step(self_, &out); }
  /// The plug-in's reset(): back to the curve's start.
  void reset() { api_->reset(self_); }
  /// Calls f(pointer, bytes) for the memory the suite hands the plug-in (this object, the knots,
  /// control points and weights), for cold-cache benchmarks; the plug-in's own state is its own.
  template <class F>
  void for_each_buffer(F&& f) const {
    f(static_cast<const void*>(this), sizeof(*this));
    f(static_cast<const void*>(curve_.knots), curve_.knot_count * sizeof(double));
    f(static_cast<const void*>(curve_.points), curve_.point_count * 3 * sizeof(double));
    f(static_cast<const void*>(curve_.weights), curve_.point_count * sizeof(double));
  }

 private:
  const nurbs_plugin_api* api_;  ///< the library's table, not the Plugin: a call left running outlives it
  std::vector<double> points_;   ///< x, y, z of each control point, as the ABI lays them out
  nurbs_plugin_curve curve_{};
  nurbs_plugin_settings settings_{};
  nurbs_plugin_instance* self_ = nullptr;
};

/// The settings as the plug-in gets them: a limit it does not keep (Plugin::keeps) is 0; a
/// version-1 plug-in gets the run's A and J, as that version did, and no later field.
nurbs_plugin_settings given_settings(const Plugin& plugin, const nurbs_plugin_settings& settings);

/// A line a plug-in wrote (nurbs_plugin_period.message, create()'s error): its bytes up to the
/// first NUL within `size`, each control character as '?'.
std::string plugin_text(const char* text, std::size_t size);

/// Which plug-in a tool was given: the file and the interpolator's name in it ("" for its default).
struct PluginSpec {
  std::string path, name;
};

/// "PATH.so[:NAME]", the one spelling of every tool's --plugin: NAME follows the last ':' after
/// a ".so" (a name never holds '/').
PluginSpec parse_plugin_spec(const std::string& spec);

/// Loads the plug-in a spec names, each tool's way: throws PluginError naming its path.
std::shared_ptr<const Plugin> load_plugin(const std::string& spec, Loading loading = Loading::kHere);

/// Longest name a plug-in may call itself: names become file-name parts and table cells.
inline constexpr std::size_t kMaxPluginNameLength = 64;

/// The names the tools' own sources go by: every core variant's, "batched", "recorded".
std::vector<std::string> built_in_source_names();

/// Throws PluginError, naming both, if a plug-in calls itself like a built-in source
/// (built_in_source_names) or like another plug-in given with it: its runs, traces and
/// benchmarks would be told apart by nothing.
void refuse_shared_names(const std::vector<std::shared_ptr<const Plugin>>& plugins);

/// A plug-in's run besides its periods (PluginRunSettings::on_period took those, up to the end or
/// to the first that breaks a rule): the fault, one line naming the period and the value (the run
/// is then measured up to there and fails).
struct PluginRun {
  std::optional<std::string> fault;
  /// Its periods' messages, the first gates::kPluginKeptMessages (period, text), and how many.
  std::vector<std::pair<std::size_t, std::string>> messages;
  std::size_t message_count = 0;
  /// Heap allocations of its step() calls (PluginRunSettings::allocations; none when not counted).
  std::optional<std::size_t> step_allocations;
  /// What it printed on stdout while it ran, kept out of the tool's output (stdout_capture.hpp).
  Printed printed;
  /// Isolated: its child crashed, exited, or was ended for a call that did not return (a run in
  /// this process would have ended the tool or hung).
  bool ended_its_process = false;
};

/// What a run hands the plug-in, the most periods it may take (--max-periods), and how long one
/// call of it may take (--plugin-time-limit) in the tool `tool`.
struct PluginRunSettings {
  nurbs_plugin_settings settings{};
  std::size_t max_periods = 0;
  double call_time_limit_s = nurbs_verify::gates::kPluginCallTimeLimitS;
  const char* tool = "";
  /// The calling thread's heap allocations so far (allocation_counter.hpp), or null: not counted.
  std::size_t (*allocations)() noexcept = nullptr;
  /// Each good period as it comes (so a run's memory does not grow with its periods); called on
  /// the run's thread or, under --isolate, the caller's. Required.
  std::function<void(const nurbs::Period<double>&)> on_period;
  /// How long the whole run may take (--plugin-run-limit; gates::kPluginRunTimeLimitS).
  double run_time_limit_s = nurbs_verify::gates::kPluginRunTimeLimitS;
};

/// Runs the plug-in over the curve, every call within the time limit (call_watch.hpp): a call
/// over it is the run's fault naming the period, and the caller goes on; exit() inside the
/// plug-in ends the tool with one line. In `isolated` mode the plug-in runs in a child process:
/// a crash, exit() or an end before the run's is a fault naming the period too. Throws
/// PluginError when create() refuses.
PluginRun run_plugin(const Plugin& plugin, const nurbs_io::LoadedCurve& curve, const PluginRunSettings& settings,
                     bool isolated);

}  // namespace nurbs_plugin
