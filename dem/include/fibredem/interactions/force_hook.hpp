// A force of a stage's own, added every step after the interaction forces (System::
// push_force_hook): a fluid's drag, a test load, a servo control.
#pragma once
#include "fibredem/state/scene.hpp"
#include <functional>

namespace fibredem {

// What a force hook is given each step.
struct HookStep {
  // The beads to add forces to. On MPI ranks this rank's part: its first `owned` beads are its
  // own, the rest ghosts, whose forces are dropped (a force computed for a ghost is computed again
  // by its owner).
  Scene& scene;
  double dt;
  size_t owned;
  // The whole scene with every bead where it is now, for what needs more than the part's beads
  // (a solid fraction over the box). On ranks a collective (every rank calls it in the same
  // step); on one process `scene` itself.
  const std::function<const Scene&()>& whole;
};

// `on_ranks`: the hook is right on a part (it adds forces bead by bead or site by site and reads
// the rest through HookStep::whole), so a run with it may step on MPI ranks.
struct ForceHook {
  std::function<void(const HookStep&)> apply;
  bool on_ranks = false;
};

}  // namespace fibredem
