#include "nurbs_verify/run_source.hpp"

#include "nurbs_plugin/host.hpp"

namespace nurbs_verify {
namespace {

/// std::visit over one lambda per alternative.
template <class... F>
struct Overload : F... {
  using F::operator()...;
};
template <class... F>
Overload(F...) -> Overload<F...>;

}  // namespace

const char* scalar_name(CoreScalar s) { return s == CoreScalar::kFloat ? "float" : "double"; }

std::string source_name(const RunSource& source) {
  return std::visit(Overload{[](const CoreSource& c) -> std::string { return nurbs::variant_name(c.variant); },
                             [](const BatchedSource&) -> std::string { return "batched"; },
                             [](const PluginSource& p) -> std::string { return p.plugin->name(); },
                             [](const RecordedSource&) -> std::string { return "recorded"; }},
                    source);
}

CoreScalar source_scalar(const RunSource& source) {
  const auto* core = std::get_if<CoreSource>(&source);
  return core ? core->scalar : CoreScalar::kDouble;
}

bool plans_under_motion_limits(const RunSource& source) {
  if (const nurbs_plugin::Plugin* plugin = source_plugin(source)) return plugin->is_planner();
  const auto* core = std::get_if<CoreSource>(&source);
  return core && nurbs::variant_needs_motion_limits(core->variant);
}

bool needs_chord_tolerance(const RunSource& source) {
  if (std::holds_alternative<BatchedSource>(source)) return true;
  const auto* core = std::get_if<CoreSource>(&source);
  return core && nurbs::variant_needs_chord_tolerance(core->variant);
}

const nurbs_plugin::Plugin* source_plugin(const RunSource& source) {
  const auto* p = std::get_if<PluginSource>(&source);
  return p ? p->plugin.get() : nullptr;
}

}  // namespace nurbs_verify
