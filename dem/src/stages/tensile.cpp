// The tensile stage (thesis §6, Figures 10–15): in-plane tension of a (bonded) sheet to failure.
// The periodic sheet is cut open in x (bonds across the x boundary removed); beads within
// grip_length of each end become grips: the left one held, the right one pulled at the strain
// rate. Walls and gravity are removed (a free sheet); with `relax` the sheet first rests for that
// time between the still grips (it springs back from a platen and rings down from the cut), and
// its thickness is measured after that, from the height profile as in the network report. The
// beads between the grips then start with the affine velocity of the stretch, so that the test
// begins in steady loading instead of with a shock from the grip. With method = "quasistatic"
// the sheet is instead brought to a force balance by FIRE, then stretched in strain increments of
// the right grip, each followed by a FIRE relaxation (a sequence of equilibria; docs/model.md
// §7). Records stress = grip force / (width × thickness) against strain, broken bonds
// and energies by mode, and the curve's modulus, strength and strain at failure (tensile_fit.hpp).
// Figures it did not measure it does not report: for a specimen that breaks bonds during the rest
// (not at rest: left springing back), that no chain of bonds joins between the grips, or whose
// curve has no measured peak (fit_tensile), it writes the curve and stops with an error that
// says why.
#include "fibredem/io/curve.hpp"
#include "fibredem/analysis/contact_clusters.hpp"
#include "fibredem/generate/network_report.hpp"
#include "fibredem/analysis/sample_geometry.hpp"
#include "fibredem/analysis/tensile_fit.hpp"
#include "mechanical_test.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace fibredem {

namespace {

using T = Parameter::Type;
using B = Parameter::Bound;

// The share of its fibre–fibre bonds a specimen may break during its rest between the still
// grips and still be tested: a sheet at rest breaks none; a few near their strength may go as the
// cut and the removed walls and gravity unload it.
constexpr double kRestBreaks = 0.01;

class Tensile final : public Stage {
 public:
  explicit Tensile(Section& k)
      : load_(k),
        method_(k),
        grip_(k.quantity("grip_length")),
        drop_(k.quantity("stop_drop")),
        relax_(k.quantity("relax")) {}

  void check(const System& scene) const override {
    check_sheet_box(scene.scene().domain);
    const double L = scene.scene().domain.length().x();
    if (2 * grip_ >= L)
      throw Error(fmt::format("grip_length {} leaves no gauge in a sample {} long",
                              format_quantity(grip_, dim::length),
                              format_quantity(L, dim::length)));
  }
  // Not restored, the sheet stays cut open in x and free of walls.
  void leave(System& scene) const override {
    if (load_.restore) return;
    scene.edit().domain.periodic[0] = false;
    scene.edit().remove_walls();
  }
  double mass_scaling() const override { return load_.mass_scaling; }

  void run(StageRun& run) override {
    System& s = run.system();
    Specimen specimen(s, load_.restore);
    const SampleGeometry g = sample_geometry(s);  // area and basis weight
    const Domain box =
        s.scene().domain;  // the sheet's periodic box, before the cut and the room to stretch
    const double L = s.scene().domain.length().x(), width = s.scene().domain.length().y();
    const double grip = grip_ > 0 ? grip_ : 0.1 * L;
    const size_t cut = cut_open_in_x(s);
    // Grips: beads within grip_length of either end. The gauge is the distance between the
    // innermost gripped beads (the grip faces).
    std::vector<int> left, right;
    double left_face = s.scene().domain.lo.x(), right_face = s.scene().domain.hi.x();
    for (size_t i = 0; i < s.scene().beads.size(); ++i) {
      const double x = s.scene().beads.x[i].x();
      if (x < s.scene().domain.lo.x() + grip) left_face = std::max(left_face, x);
      if (x > s.scene().domain.hi.x() - grip) right_face = std::min(right_face, x);
    }
    const double gauge = right_face - left_face, speed = load_.strain_rate * gauge;
    for (size_t i = 0; i < s.scene().beads.size(); ++i) {
      const double x = s.scene().beads.x[i].x();
      if (x < s.edit().domain.lo.x() + grip || x > s.edit().domain.hi.x() - grip)
        s.edit().beads.make_kinematic(static_cast<int>(i));
      if (x < s.scene().domain.lo.x() + grip) left.push_back(static_cast<int>(i));
      if (x > s.scene().domain.hi.x() - grip) right.push_back(static_cast<int>(i));
    }
    // Room for the sample to stretch beyond the box end.
    s.edit().domain.hi.x() += 2 * load_.max_strain * gauge + 4 * grip;
    s.edit().remove_walls();
    s.edit().gravity = Vec3::Zero();
    s.edit_integration().sort_every = 0;  // keep the grip indices
    s.edit().scale_mass(load_.mass_scaling);
    s.set_up();
    int64_t budget = run.planned_steps();
    const int64_t rest = std::min(budget, static_cast<int64_t>(std::llround(relax_ / s.dt())));
    broken_before_ = s.scene().broken_bonds.size();  // the curve counts the test's own
    size_t joints = 0;                               // fibre–fibre bonds at the rest's start
    for (size_t k = 0; k < s.scene().bonds.size(); ++k)
      joints += !s.scene().bond_types[s.scene().bonds.type[k]].fibre_bond;
    run.advance(rest);
    budget -= rest;
    const size_t broken_in_rest = s.scene().broken_bonds.size() - broken_before_;
    for (size_t i = 0; i < s.scene().beads.size(); ++i)
      s.drive().beads.v[i] =
          Vec3(speed * std::clamp((s.scene().beads.x[i].x() - left_face) / gauge, 0.0, 1.0), 0, 0);

    double scale = 1;  // the fibre–fibre bonds' strength factor (thesis τ_b), for sweeps
    for (const BondType& t : s.scene().bond_types)
      if (!t.fibre_bond) scale = t.strength_scale;
    const double thickness = thickness_from_height_profile(s, box);  // as the network report's
    const double area = width * thickness;
    curve_.attributes = {{"basis_weight", g.basis_weight},
                         {"thickness", thickness},
                         {"density", g.basis_weight / thickness},
                         {"width", width},
                         {"gauge_length", gauge},
                         {"strain_rate", load_.strain_rate},
                         {"mass_scaling", load_.mass_scaling},
                         {"bond_strength_scale", scale}};
    for (auto& a : method_.attributes(load_.record_strain)) curve_.attributes.push_back(a);
    double peak = 0, pulled = 0;  // pulled: the right grip's displacement (quasistatic) [m]
    const double t0 = s.scene().time;
    auto point = [&] {
      const double strain =
          method_.quasistatic ? pulled / gauge : speed * (s.scene().time - t0) / gauge;
      double force = 0;  // the sample pulls the right grip back: −Σ f_x on its beads
      for (int i : right) force -= s.scene().beads.f[i].x();
      const double stress = force / area;
      record(s, strain, stress);
      if (strain > 0) peak = std::max(peak, stress);  // not a residual stress of the sheet at rest
      return strain >= load_.max_strain || budget <= 0 || (peak > 0 && stress < drop_ * peak);
    };
    // Refused before the pull, with its starting point written: a specimen that broke bonds
    // while the grips were still (at rest it breaks none; up to kRestBreaks of its fibre–fibre
    // bonds are let pass) is coming apart by itself, and one that no chain of bonds holds
    // together between the grips carries no load to measure.
    std::string unmeasured;
    if (static_cast<double>(broken_in_rest) > kRestBreaks * static_cast<double>(joints)) {
      point();
      unmeasured = fmt::format(
          "the specimen was not at rest: {} bonds broke during the rest between the still grips, "
          "more than {:.0f} % of its {} fibre–fibre bonds (a sheet at rest breaks none), so the "
          "pull would measure it coming apart by itself (was it left springing back, by a press "
          "whose duration ended before its release?)",
          broken_in_rest, 100 * kRestBreaks, joints);
    } else if (!joined_by_bonds(s, left, right)) {
      point();
      unmeasured = fmt::format(
          "the specimen is not connected between the grips: no chain of bonds joins the left "
          "grip's {} beads to the right grip's {} (after the cut across the x boundary, which "
          "removed {} bonds, and the rest, in which {} broke)",
          left.size(), right.size(), cut, broken_in_rest);
    } else {
      load_keeping_the_curve(
          run, curve_,
          [&] {
        if (method_.quasistatic)
          pull_quasistatically(run, s, right, gauge, pulled, budget, point);
        else
          pull_dynamically(run, s, gauge, speed, budget, point);
          },
          [this] { summarise(); });
      unmeasured = summarise();
    }
    run.output().write_curve(curve_);
    if (!specimen.put_back()) {
      s.edit().scale_mass(1 / load_.mass_scaling);
      s.set_up();
      if (method_.quasistatic) {  // the step did not advance: the tested state is recorded here
        run.output().write_snapshot(s);
        run.output().append_timeseries(s);
      }
    }
    if (!unmeasured.empty())
      throw Error(
          fmt::format("tensile: no modulus or strength: {}; the stage's file keeps the {} "
                      "recorded point{} (/curve)",
                      unmeasured, curve_.rows(), curve_.rows() == 1 ? "" : "s"));
  }

  std::string figure(System&) const override {
    if (curve_.rows() == 0) return "";
    return fmt::format("strain {:.4f}, stress {:.4g} Pa, broken {}", curve_.column("strain").back(),
                       curve_.column("stress").back(),
                       curve_.column("broken_bonds").back() +
                           curve_.column("broken_fibre_bonds").back());
  }

 private:
  // The grips' motion through the dynamics, a point every record_strain, until `point` says
  // stop; the duration bounds the steps. The right grip moves at `speed` [m/s].
  template <class Point>
  void pull_dynamically(StageRun& run, System& s, double gauge, double speed, int64_t& budget,
                        Point&& point) {
    const int64_t chunk =
        std::max<int64_t>(1, std::llround(load_.record_strain * gauge / speed / s.dt()));
    while (!point()) {
      const int64_t n = std::min(chunk, budget);  // not beyond the duration
      run.advance(n);
      budget -= n;
    }
  }

  // A sequence of equilibria: the sheet balanced, then every increment the right grip moved by
  // Δε gauge and the sheet relaxed by FIRE, whose pseudo-time displacements carry the tangential
  // springs (as the ZD platen's increments); a point every record_strain (a whole number of
  // increments). Simulated time stands still; the duration bounds the force evaluations.
  template <class Point>
  void pull_quasistatically(StageRun& run, System& s, const std::vector<int>& right, double gauge,
                            double& pulled, int64_t& budget, Point&& point) {
    const int per_record = method_.per_record(load_.record_strain);
    const double dx = load_.record_strain / per_record * gauge;
    const int64_t planned = budget;
    method_.relax_within(s, budget, "tensile: the balance before the pull");
    while (!point())
      method_.increments(
          run, s, load_.record_strain, budget,
          [&] {
        for (int i : right) s.drive().beads.x[i].x() += dx;
        pulled += dx;
          },
          [&] { return fmt::format("tensile: the increment to strain {:.4g}", pulled / gauge); });
    run.log(fmt::format("{} force evaluations in {} increments of strain {:.4g}", planned - budget,
                        std::llround(pulled / dx), dx / gauge));
  }

  void record(System& s, double strain, double stress) {
    const Energies E = s.energies();
    double fibre = 0, joint = 0;
    for (size_t k = broken_before_; k < s.scene().broken_bonds.size(); ++k)
      (s.scene().bond_types[s.scene().broken_bonds[k].type].fibre_bond ? fibre : joint) += 1;
    curve_.add_row({{"time", s.scene().time},
                    {"strain", strain},
                    {"stress", stress},
                    {"broken_bonds", joint},
                    {"broken_fibre_bonds", fibre},
                    {"energy_normal", E.bond_normal},
                    {"energy_shear", E.bond_shear},
                    {"energy_bending", E.bond_bending},
                    {"energy_twist", E.bond_twist},
                    {"energy_contact", E.contact_normal + E.contact_tangential},
                    {"kinetic", E.kinetic + E.rotational}});
  }

  // The modulus, strength and strain at failure (tensile_fit.hpp), for postprocess/ to read;
  // none where the curve does not measure them, and then the reason is returned (else "").
  std::string summarise() {
    const TensileFit r = fit_tensile(curve_.column("strain"), curve_.column("stress"));
    if (!r.unmeasured.empty()) return r.unmeasured;
    curve_.attributes.insert(curve_.attributes.end(),
                             {{"modulus", r.modulus},
                              {"intercept", r.intercept},
                              {"fit_strain", r.fit_strain},
                              {"strength", r.strength},
                              {"strain_at_failure", r.strain_at_failure},
                              {"elastic_strain_at_failure", r.elastic_strain},
                              {"inelastic_strain_at_failure", r.inelastic_strain}});
    return "";
  }

  LoadingKeys load_;
  LoadingMethod method_;
  double grip_, drop_, relax_;
  size_t broken_before_ = 0;  // bonds broken before the test (earlier stages)
  Curve curve_;
};

std::unique_ptr<Stage> make(Section& keys) { return std::make_unique<Tensile>(keys); }

}  // namespace

StageType tensile_stage() {
  std::vector<Parameter> keys = LoadingMethod::declare("1e-4", "1e-4");
  keys.insert(keys.end(), {{"grip_length", T::Quantity, dim::length, "0",
                            "length of each grip; 0: a tenth of the sample", B::NonNegative},
                           {"stop_drop", T::Quantity, dim::none, "0.3",
                            "stop once the stress falls below this share of its peak", B::Fraction},
                           {"relax", T::Quantity, dim::time, "0",
                            "time the free sheet rests between the still grips before the pull",
                            B::NonNegative}});
  return {"tensile",
          "In-plane tension in x to failure between grips at both ends of the sheet (cut open "
          "across the x boundary): at a constant strain rate, or as a sequence of FIRE "
          "equilibria (method); the duration is an upper bound (quasistatic: on the force "
          "evaluations).",
          {"fibres"},
          {},
          LoadingKeys::declare("5", "0.3", "0.002", keys),
          make};
}

}  // namespace fibredem
