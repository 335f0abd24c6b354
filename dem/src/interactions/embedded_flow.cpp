#include "fibredem/embedded_flow.hpp"

namespace fibredem {

std::function<void(System&)> embedded_flow_hook(const System& s, const EmbeddedFlow& flow) {
  const FluidDrag drag(s, flow.drag, flow.density, flow.viscosity, flow.buoyancy);
  const Vec3 u = flow.velocity;
  return [drag, u](System& sys) {
    drag.apply(
        sys, [&u](const FluidDrag::Site&) { return u; },
        [](const FluidDrag::Site&, const Vec3&, double) {});
  };
}

}  // namespace fibredem
