#include "fibredem/interactions/embedded_flow.hpp"
#include "fibredem/interactions/mat_fraction.hpp"
#include <memory>

namespace fibredem {

ForceHook embedded_flow_hook(const Scene& s, const EmbeddedFlow& flow, Vec3* drag_sum,
                             SavedState saved) {
  const FluidDrag drag(s, flow.drag, flow.density, flow.viscosity, flow.buoyancy, flow.sphere_law,
                       flow.rotation, flow.mat);
  // φ_o, the mat's branch and the interstitial velocity U / (1 − φ_o) by bond gid, and the time
  // they were measured; kept in `saved` as the array "mat.phi" and the value "mat.measured_at".
  struct Mat {
    std::vector<double> phi;
    std::vector<fibrecfd::SlenderResistance> branch;
    std::vector<Vec3> u;
    double measured_at = 0;
    bool measured = false, looked = false;
    void set(const FluidDrag& d, const Vec3& superficial, std::vector<double> values) {
      phi = std::move(values);
      branch.resize(phi.size());
      u.resize(phi.size());
      for (size_t g = 0; g < phi.size(); ++g) {
        branch[g] = d.mat_resistance(phi[g]);
        u[g] = (1 / (1 - phi[g])) * superficial;
      }
      measured = true;
    }
  };
  auto mat = std::make_shared<Mat>();
  return {[drag, flow, mat, drag_sum, saved](const HookStep& step) {
    Scene& sys = step.scene;
    const double dt = step.dt;
    Mat& m = *mat;
    if (drag.mat() && !m.looked && saved.array) {  // resumed: the measurement it was using
      m.looked = true;
      if (!saved.array("mat.phi").empty()) {
        m.set(drag, flow.velocity, saved.array("mat.phi"));
        m.measured_at = saved.value("mat.measured_at");
      }
    }
    if (drag.mat() && (!m.measured || sys.time - m.measured_at >= flow.mat_refresh - 0.5 * dt)) {
      m.set(drag, flow.velocity,
            mat_solid_fraction(step.whole(), Vec3(flow.mat_cell, flow.mat_cell, flow.mat_cell_z)));
      m.measured_at = sys.time;
      if (saved.array) {
        saved.array("mat.phi") = m.phi;
        saved.value("mat.measured_at") = m.measured_at;
      }
    }
    Vec3 total = Vec3::Zero();
    drag.apply(
        sys, step.owned,
        [&](const FluidDrag::Site& x) {
      const auto g = static_cast<size_t>(x.key);
      if (x.key < 0 || g >= m.branch.size()) return FluidDrag::Local{flow.velocity};
      return FluidDrag::Local{m.u[g], 1.0, m.branch[g]};
        },
        [&total](const FluidDrag::Site&, const Vec3& f, double, double share) {
      total += share * f;
    });
    drag.apply_rotation(sys, [](size_t) { return Vec3::Zero(); });  // a uniform flow has no spin
    if (drag_sum) *drag_sum = total;
          },
          true};
}

}  // namespace fibredem
