#pragma once
// The interpolators as the cyclic loop runs them: any scalar variant (lookahead included) on
// one channel, or the batched chord-limited variant on N channels in one call.

#include <memory>
#include <vector>

#include "cyclic_loop.hpp"
#include "nurbs/batched.hpp"
#include "nurbs/interpolator.hpp"

namespace nurbs_cyclic {

class ScalarWork final : public PeriodicWork {
 public:
  explicit ScalarWork(std::unique_ptr<nurbs::Interpolator<double>> interp) : interp_(std::move(interp)) {}
  bool period() noexcept override {
    last_ = interp_->step();
    return last_.status != nurbs::StepStatus::kFull;
  }
  void restart() noexcept override { interp_->reset(); }
  nurbs::Period<double> last() const noexcept override { return last_; }

 private:
  std::unique_ptr<nurbs::Interpolator<double>> interp_;
  nurbs::Period<double> last_;  ///< kept, so that the period is not optimised away
};

/// N channels of one curve at one feed, so that every lane works until the curve's end.
class BatchedWork final : public PeriodicWork {
 public:
  BatchedWork(const nurbs::NurbsCurve<double>& curve, const nurbs::InterpolationSettings<double>& s,
              std::size_t channels)
      : batch_(std::vector<nurbs::BatchedChordLimited::Channel>(channels, {&curve, s})) {}
  bool period() noexcept override {
    batch_.step();
    return batch_.finished();
  }
  void restart() noexcept override { batch_.reset(); }
  nurbs::Period<double> last() const noexcept override { return batch_.period(0); }

 private:
  nurbs::BatchedChordLimited batch_;
};

}  // namespace nurbs_cyclic
