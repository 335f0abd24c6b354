#include "fibredem/interactions/embedded_flow.hpp"

namespace fibredem {

std::function<void(Scene&, double)> embedded_flow_hook(const Scene& s, const EmbeddedFlow& flow) {
  const FluidDrag drag(s, flow.drag, flow.density, flow.viscosity, flow.buoyancy, flow.sphere_law,
                       flow.rotation);
  const FluidDrag::Local fluid{flow.velocity, 1.0};
  return [drag, fluid](Scene& sys, double) {
    drag.apply(
        sys, [&fluid](const FluidDrag::Site&) { return fluid; },
        [](const FluidDrag::Site&, const Vec3&, double) {});
    drag.apply_rotation(sys, [](size_t) { return Vec3::Zero(); });  // a uniform flow has no spin
  };
}

}  // namespace fibredem
