// The relax stage: the scene brought to a force balance by FIRE (relaxation.hpp; Bitzek et al.,
// PRL 97, 170201 (2006)) in pseudo-time: simulated time, walls and kinematic beads stay put, the
// free beads end at rest. The stage's steps (or duration / dt) bound the force evaluations.
#include "fibredem/integrate/relaxation.hpp"
#include "fibredem/stages/stage.hpp"
#include <fmt/format.h>

namespace fibredem {

namespace {

using T = Parameter::Type;
using B = Parameter::Bound;

class Relax final : public Stage {
 public:
  explicit Relax(Section& k) {
    settings_.tolerance = k.quantity("tolerance");
    settings_.force_scale = k.quantity("force_scale");
  }

  void run(StageRun& run) override {
    System& s = run.system();
    RelaxSettings settings = settings_;
    settings.max_iterations = run.planned_steps();
    result_ = relax(s, settings);
    // The step does not advance in pseudo-time: the relaxed state is recorded here.
    run.output().write_snapshot(s);
    run.output().append_timeseries(s);
  }

  std::string figure(System&) const override {
    return fmt::format("{} force evaluations, residual {:.3g} N of {:.3g} N",
                       result_.force_evaluations, result_.residual, result_.force_scale);
  }

 private:
  RelaxSettings settings_;
  RelaxResult result_;
};

std::unique_ptr<Stage> make(Section& keys) { return std::make_unique<Relax>(keys); }

}  // namespace

StageType relax_stage() {
  const RelaxSettings d;
  return {"relax",
          "The scene relaxed to a force balance by FIRE in pseudo-time (time, walls and kinematic "
          "beads stay put); the steps (or duration / dt) bound the force evaluations, and not "
          "converging within them is an error.",
          {"beads"},
          {},
          {{"tolerance", T::Quantity, dim::none, fmt::format("{}", d.tolerance),
            "converged when every free bead's force (and torque / radius) is below tolerance × "
            "force_scale",
            B::Positive},
           {"force_scale", T::Quantity, dim::force, "0",
            "the force the tolerance is relative to; 0: the largest force on a bead or wall at "
            "the start",
            B::NonNegative}},
          make};
}

}  // namespace fibredem
