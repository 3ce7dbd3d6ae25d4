#pragma once
// What produces a run's periods: a core variant in a scalar, a lane of the batched (SIMD)
// kernel, a plug-in, or a controller's recorded stream. A closed set: every question whose
// answer depends on the source (its name, its scalar, whether it plans under motion limits,
// whether it needs a chord tolerance) is answered here, once.

#include <memory>
#include <string>
#include <variant>

#include "nurbs/variants.hpp"

namespace nurbs_plugin {
class Plugin;  // nurbs_plugin/host.hpp
}

namespace nurbs_verify {

/// Scalar type the core runs in.
enum class CoreScalar { kDouble, kFloat };
const char* scalar_name(CoreScalar s);

/// A core variant (BasicInterpolator) in one scalar type.
struct CoreSource {
  nurbs::Variant variant = nurbs::Variant::kTaylor2;
  CoreScalar scalar = CoreScalar::kDouble;
};

/// A lane of the batched interpolator (double), which follows chord-limited's rule.
struct BatchedSource {};

/// An interpolator compiled against nurbs_interp/plugin.h, loaded by the plug-in host.
struct PluginSource {
  std::shared_ptr<const nurbs_plugin::Plugin> plugin;
};

/// A controller's recorded position stream, its steps from sample to sample.
struct RecordedSource {
  std::string stream_path;
};

using RunSource = std::variant<CoreSource, BatchedSource, PluginSource, RecordedSource>;

/// The name a run is printed, tabled and named by: the variant's, "batched", the plug-in
/// interpolator's own name, or "recorded".
std::string source_name(const RunSource& source);

/// The scalar the source computes in: a core source's own, double for every other.
CoreScalar source_scalar(const RunSource& source);

/// Whether the source plans its motion under acceleration and jerk limits (lookahead, a plug-in
/// that declares itself a planner), so that its run is held to them (run_gates.hpp's
/// motion_failures).
bool plans_under_motion_limits(const RunSource& source);

/// Whether the source cannot run without a chord tolerance (chord-limited's rule: its variants
/// and the batched lanes).
bool needs_chord_tolerance(const RunSource& source);

/// The plug-in of a PluginSource, else null.
const nurbs_plugin::Plugin* source_plugin(const RunSource& source);

}  // namespace nurbs_verify
