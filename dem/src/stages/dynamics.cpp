// The dynamics stage: the scene moves freely under its own forces (gravity, bonds, contacts,
// walls with their prescribed motion) for the stage's duration.
#include "fibredem/stages/stage.hpp"

namespace fibredem {

namespace {

class Dynamics final : public Stage {
 public:
  void run(StageRun& run) override { run.advance(run.planned_steps()); }
  bool resumable() const override { return true; }
};

std::unique_ptr<Stage> make(Section&) { return std::make_unique<Dynamics>(); }

}  // namespace

StageType dynamics_stage() {
  return {"dynamics", "Free motion of the scene under its forces for the stage's duration.",
          {"beads"},  {},
          {},         make};
}

}  // namespace fibredem
