// The deposit stage (thesis §4.2, Figure 4): fibres settle onto the wire (a wall of the scene)
// under gravity and the drag of a flow toward the wire: an embedded uniform flow, or the flow of
// a CFD solver (fibreFoam) that the DEM sub-steps (docs/coupling.md, "Exchange"). The stage ends
// when the kinetic energy has fallen below `settled_fraction` of its peak (after
// `min_duration`), or at its duration.
#include "fibredem/interactions/embedded_flow.hpp"
#include "fibredem/interactions/grid_coupling.hpp"
#include "fibredem/stages/stage.hpp"
#include <cmath>
#include <fmt/format.h>

namespace fibredem {

namespace {

using T = Parameter::Type;
using B = Parameter::Bound;

// The flows the stage may take: true for the CFD solver's.
const std::vector<Option<bool>>& flows() {
  static const std::vector<Option<bool>> all = {{"embedded",
                                                 "a uniform embedded flow, the fluid_* keys",
                                                 false},
                                                {"coupled", "the CFD flow of fibreFoam", true}};
  return all;
}

// How often the embedded flow's stage tests whether it has settled, over its planned steps: each
// test sums the kinetic energy (a pass over the beads), so a few hundred cost little and still end
// the stage within 0.25 % of its length after settling.
constexpr int64_t kSettlingChecks = 400;

class Deposit final : public Stage {
 public:
  explicit Deposit(Section& k) : coupled_(k.choice("fluid", flows()).value) {
    if (coupled_)
      for (const char* key : {"fluid_velocity", "fluid_density", "fluid_viscosity"})
        if (k.has(key)) k.fail(key, "the coupled fluid's properties come from fibreFoam's case");
    kernel_width_ = k.quantity("kernel_width");
    flow_.mat = k.boolean("mat_drag");
    flow_.mat_cell = k.quantity("mat_cell");
    flow_.mat_cell_z = k.quantity("mat_cell_z");
    flow_.mat_refresh = k.quantity("mat_refresh");
    if (coupled_)
      for (const char* key : {"mat_cell", "mat_refresh"})
        if (k.has(key))
          k.fail(key, "the coupled flow measures the mat on its mesh, each fluid step");
    flow_.velocity = k.vector("fluid_velocity");
    flow_.density = k.quantity("fluid_density");
    flow_.viscosity = k.quantity("fluid_viscosity");
    flow_.drag = k.choice("drag", fibre_drag_laws()).value;
    flow_.sphere_law = k.choice("sphere_drag", fibrecfd::sphere_drag_laws()).law;
    flow_.buoyancy = k.boolean("buoyancy");
    flow_.rotation = k.boolean("rotational_drag");
    settled_ = k.quantity("settled_fraction");
    min_duration_ = k.quantity("min_duration");
  }

  bool needs_fluid() const override { return coupled_; }
  bool resumable() const override { return !coupled_; }  // the fluid's state is not saved

  // fibrecfd (the drag laws, the void-fraction grid), which only this stage drives, refuses an
  // input with std::invalid_argument and a position off a closed mesh with std::out_of_range;
  // here, the one place, they become the DEM's Error (fibreFoam turns that into its FatalError).
  void run(StageRun& run) override {
    try {
      if (coupled_)
        run_coupled(run);
      else
        run_embedded(run);
    } catch (const std::invalid_argument& e) {
      throw Error(fmt::format("deposit: the fluid coupling refused its input: {}", e.what()));
    } catch (const std::out_of_range& e) {
      throw Error(
          fmt::format("deposit: a bead or fibre segment left the fluid mesh: {}", e.what()));
    }
    // (G11) the drag per area along z, −Σ F_z / (L_x L_y): the pressure drop across the
    // suspension and the mat in a steady flow toward the wire.
    const Vec3 L = run.system().scene().domain.length();
    const double dp = -drag_.z() / (L.x() * L.y());
    Curve c;
    c.attributes = {{"pressure_drop", dp}};
    run.output().write_curve(c);
    run.log(fmt::format("pressure drop across the fibres {:.4g} Pa (drag {:.4g} N along z)", dp,
                        drag_.z()));
    run.output().write_structure(run.system());
  }

 private:
  void run_embedded(StageRun& run) {
    System& s = run.system();
    const SavedState saved{[&run](const std::string& key) -> double& {
                             return run.saved_value(key);
                           },
                           [&run](const std::string& key) -> std::vector<double>& {
                             return run.saved_array(key);
                           }};
    s.push_force_hook(embedded_flow_hook(s.scene(), flow_, &drag_, saved));
    const int64_t total = run.planned_steps(),
                  chunk = std::max<int64_t>(1, total / kSettlingChecks);
    Settling settling(run, *this);
    for (int64_t done = 0; done < total; done += chunk)
      if (run.advance(std::min(chunk, total - done)) && settling.settled(s)) break;
    s.pop_force_hook();
    s.communicator().sum(drag_.data(), 3);  // on ranks each holds the drag on its own beads
  }

  // Each fluid step: the DEM sub-steps it in the fluid velocity of its start (C1), then hands the
  // exchange fields to the fluid (C3)-(C5).
  void run_coupled(StageRun& run) {
    System& s = run.system();
    FluidSolver& fluid = *run.fluid();
    const FluidDrag drag(s.scene(), flow_.drag, fluid.density(), fluid.viscosity(), flow_.buoyancy,
                         flow_.sphere_law, flow_.rotation, flow_.mat);
    GridCoupling coupling(s.scene(), fluid.grid(), drag, kernel_width_,
                          Vec3(flow_.mat_cell, flow_.mat_cell, flow_.mat_cell_z));
    // (C6) the DEM step divides the fluid step and is not above the DEM's own step or a fifth of
    // the shortest drag relaxation time (explicit drag).
    const double dt_fluid = fluid.time_step(), dt_dem = s.dt(),
                 tau = drag.relaxation_time(s.scene());
    const auto substeps = static_cast<int64_t>(std::ceil(dt_fluid / std::min(dt_dem, 0.2 * tau)));
    s.set_dt(dt_fluid / static_cast<double>(substeps));
    fluid.message(
        fmt::format("fibreFoam: DEM step {:.4g} s = fluid step / {} (DEM critical step "
                    "× safety {:.4g} s, shortest drag relaxation time {:.4g} s)",
                    s.dt(), substeps, dt_dem, tau));
    const int64_t fluid_steps = (run.planned_steps() + substeps - 1) / substeps;
    s.push_force_hook({[&coupling](const HookStep& h) { coupling.apply(h.scene, h.dt); }});
    Settling settling(run, *this);
    for (int64_t k = 0; k < fluid_steps; ++k) {
      coupling.set_fluid_velocity(fluid.velocity(), s.scene());
      run.advance(substeps);
      fluid.advance(coupling.exchange(s.scene(), dt_fluid, fluid.exchange()));
      if (settling.settled(s)) break;
    }
    drag_ = coupling.drag();
    const GridCoupling::Mat mat = coupling.mat(s.scene());
    if (mat.spacing > 0)
      fluid.message(fmt::format(
          "fibreFoam: the mat's segments (mean solid fraction of the other fibres {:.3g}, fibre "
          "spacing {:.3g} m) read the flow averaged over a half-width of {:.3g} m "
          "(docs/coupling.md, (G12))",
          mat.solid_fraction, mat.spacing, coupling.mat_average_half_width()));
    s.pop_force_hook();
    s.set_dt(dt_dem);
  }

  // The end criterion: kinetic energy below settled_fraction of its peak after min_duration.
  class Settling {
   public:
    Settling(StageRun& run, const Deposit& d)
        : t0_(run.stage_start()), peak_(run.saved_value("peak_kinetic")), d_(d) {}
    bool settled(System& s) {
      const double ke = s.energies().kinetic;
      peak_ = std::max(peak_, ke);
      return s.scene().time - t0_ >= d_.min_duration_ && ke <= d_.settled_ * peak_;
    }

   private:
    double t0_;
    double& peak_;  // saved, so a resumed stage settles where the uninterrupted one does
    const Deposit& d_;
  };

  bool coupled_;
  EmbeddedFlow flow_;
  double kernel_width_ = fibrecfd::VoidFractionGrid::kDefaultWidthFactor;
  Vec3 drag_ = Vec3::Zero();  // the fluid's drag on the beads at the last step [N]
  double settled_ = 1e-3, min_duration_ = 0;
};

std::unique_ptr<Stage> make(Section& keys) { return std::make_unique<Deposit>(keys); }

}  // namespace

StageType deposit_stage() {
  const EmbeddedFlow f;
  return {
      "deposit",
      "Fibres settle onto the wire under gravity and the drag of a uniform flow toward it (or "
      "of fibreFoam's flow); "
      "ends when the kinetic energy has fallen to settled_fraction of its peak, else at the "
      "duration.",
      {"beads"},
      {"network"},
      {choice_key("fluid", flows(), "the flow"),
       {"kernel_width", T::Quantity, dim::none,
        fmt::format("{}", fibrecfd::VoidFractionGrid::kDefaultWidthFactor),
        "coupled: half-width of the void-fraction kernel in largest cell edges (> 0.5)",
        B::Positive},
       {"mat_drag", T::Boolean, dim::none, "true",
        "segment drag: the dense-mat branch (Happel's cell model at the solid fraction of the "
        "other fibres)"},
       {"mat_cell", T::Quantity, dim::length, fmt::format("{}", f.mat_cell),
        "the largest cell edge in x and y of the grid on which the mat's solid fraction is "
        "measured (a few fibre spacings)",
        B::Positive},
       {"mat_cell_z", T::Quantity, dim::length, fmt::format("{}", f.mat_cell_z),
        "the same in z, across the sheet (a sixth of its thickness or less)", B::Positive},
       {"mat_refresh", T::Quantity, dim::time, fmt::format("{}", f.mat_refresh),
        "embedded: how often the mat's solid fraction is measured again", B::Positive},
       {"fluid_velocity", T::Vector, dim::velocity, "[0, 0, 0]",
        "velocity of the fluid (toward the wire)"},
       {"fluid_density", T::Quantity, dim::density, fmt::format("{}", f.density),
        "fluid density (air 1.2, water 998 kg/m³)", B::NonNegative},
       {"fluid_viscosity", T::Quantity, dim::pressure * dim::time, fmt::format("{}", f.viscosity),
        "dynamic viscosity (air 1.8e-5, water 1.0e-3 Pa s)", B::Positive},
       choice_key("drag", fibre_drag_laws(), "fibre drag law"),
       choice_key("sphere_drag", fibrecfd::sphere_drag_laws(),
                  "the law of loose beads (fibrecfd/sphere_drag.hpp; the dense ones see a void "
                  "fraction below 1 only when coupled)"),
       {"buoyancy", T::Boolean, dim::none, "true", "buoyancy −ρ_f V g on each bead"},
       {"rotational_drag", T::Boolean, dim::none, "false",
        "each bead's rotational Stokes drag 8πμa³(Ω − ω), Ω half the fluid's vorticity"},
       {"settled_fraction", T::Quantity, dim::none, "1e-3",
        "the stage ends when the kinetic energy falls below this share of its peak", B::Fraction},
       {"min_duration", T::Quantity, dim::time, "0", "the stage runs at least this long",
        B::NonNegative}},
      make};
}

}  // namespace fibredem
