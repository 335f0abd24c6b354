// The zd_compression stage (thesis §5, Figures 6–9): the network between the floor (fixed) and a
// top platen driven down at a constant engineering strain rate, optionally back up (hysteresis);
// or, with method = "quasistatic", moved in strain increments, each followed by a FIRE relaxation
// to a force balance (a sequence of equilibria; docs/model.md §7).
// Records stress = platen force / area against density = basis weight / platen gap, the strain
// energy by mode, contacts per fibre, contact clusters and the clusters bridging both platens,
// and the kinetic/strain energy ratio that shows how quasi-static the run was. A loading branch of
// fewer than 3 points, or whose platen stress never rises above its start or zero, is no curve:
// the stage writes it and stops with an error that says why.
#include "fibredem/analysis/contact_clusters.hpp"
#include "fibredem/io/curve.hpp"
#include "fibredem/analysis/sample_geometry.hpp"
#include "mechanical_test.hpp"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>

namespace fibredem {

namespace {

using T = Parameter::Type;
using B = Parameter::Bound;

// The fewest recorded points on the loading branch that make a stress–density curve, as the
// tensile fit's fewest up to the peak (tensile_fit.cpp): the start and two loaded points.
constexpr size_t kMeasuredPoints = 3;

// The platen over the network: the sample's geometry, the floor's height z0 and the gap h0 at the
// start; wall indices.
struct Platen {
  SampleGeometry g;
  double z0, h0;
  int top, floor;
  double strain(const System& s) const { return 1 - (s.scene().walls[top].point.z() - z0) / h0; }
};

class ZdCompression final : public Stage {
 public:
  explicit ZdCompression(Section& k) : load_(k), method_(k), unload_(k.boolean("unload")) {}

  void check(const System& scene) const override {
    check_sheet_box(scene.scene().domain);
    check_floor(scene);
  }
  double mass_scaling() const override { return load_.mass_scaling; }

  void run(StageRun& run) override {
    System& s = run.system();
    Specimen specimen(s, load_.restore);
    const int floor = floor_wall(s);
    const SampleGeometry g = sample_geometry(s);
    const double z0 = s.scene().walls[floor].point.z();
    const double h0 = g.top - z0;
    const int top =
        add_top_platen(s, g.top, method_.quasistatic ? 0 : -load_.strain_rate * h0, floor);
    s.edit().scale_mass(load_.mass_scaling);
    s.set_up();

    const double fibre_density = s.scene().materials[s.scene().beads.material[0]].density;
    curve_.attributes = {{"basis_weight", g.basis_weight},
                         {"area", g.area},
                         {"initial_thickness", h0},
                         {"fibre_density", fibre_density},
                         {"transverse_modulus",
                          s.scene().materials[s.scene().beads.material[0]].transverse_modulus},
                         {"strain_rate", load_.strain_rate},
                         {"mass_scaling", load_.mass_scaling}};
    for (auto& a : method_.attributes(load_.record_strain)) curve_.attributes.push_back(a);
    const Platen p{g, z0, h0, top, floor};
    load_keeping_the_curve(run, curve_, [&] {
      record(s, p);
      if (method_.quasistatic)
        load_quasistatically(run, s, p);
      else
        load_dynamically(run, s, p);
    });
    run.output().write_curve(curve_);
    if (!specimen.put_back()) {  // the tested network goes on: without the platen, real masses
      s.edit().remove_wall(top);
      s.edit().scale_mass(1 / load_.mass_scaling);
      s.set_up();
      if (method_.quasistatic) {  // the step did not advance: the tested state is recorded here
        run.output().write_snapshot(s);
        run.output().append_timeseries(s);
      }
    }
    const std::string unmeasured = unmeasured_loading();
    if (!unmeasured.empty())
      throw Error(
          fmt::format("zd_compression: no stress–density curve: {}; the stage's file keeps "
                      "the {} recorded point{} (/curve)",
                      unmeasured, curve_.rows(), curve_.rows() == 1 ? "" : "s"));
  }

  // The platen at −ε̇ h0 (and back up to unload), the curve recorded every record_strain; the
  // duration bounds the steps.
  void load_dynamically(StageRun& run, System& s, const Platen& p) {
    const double speed = load_.strain_rate * p.h0;
    const int64_t chunk =
        std::max<int64_t>(1, std::llround(load_.record_strain * p.h0 / speed / s.dt()));
    int64_t budget = run.planned_steps();
    auto step = [&] {
      const int64_t n = std::min(chunk, budget);  // not beyond the duration
      run.advance(n);
      budget -= n;
      record(s, p);
      return budget > 0;
    };
    while (p.strain(s) < load_.max_strain && step()) {}
    if (unload_) {
      s.drive().walls[p.top].velocity = Vec3(0, 0, speed);
      while (p.strain(s) > 0 && s.scene().walls[p.top].force.z() > 0 && step()) {}
    }
  }

  // A sequence of equilibria: every increment the platen moves by Δε h0 and FIRE relaxes the
  // network; the curve is recorded every record_strain (a whole number of increments). The
  // tangential springs advance with FIRE's pseudo-time displacements, capped at each iteration
  // (docs/model.md §7). Simulated time stands still; the duration bounds the force evaluations.
  void load_quasistatically(StageRun& run, System& s, const Platen& p) {
    const int per_record = method_.per_record(load_.record_strain);
    const double dz = load_.record_strain / per_record * p.h0;
    const int64_t planned = run.planned_steps();
    int64_t budget = planned;
    auto last_log = std::chrono::steady_clock::now();
    auto point = [&](double direction) {
      method_.increments(
          run, s, load_.record_strain, budget,
          [&] { s.drive().walls[p.top].point.z() -= direction * dz; },
          [&] {
        return fmt::format("zd_compression: the increment to strain {:.4g}", p.strain(s));
          });
      record(s, p);
      if (std::chrono::steady_clock::now() - last_log >= std::chrono::seconds(2)) {
        last_log = std::chrono::steady_clock::now();
        run.log(fmt::format("strain {:.4g}, stress {:.4g} Pa in balance, {} force evaluations",
                            p.strain(s), curve_.column("stress").back(), planned - budget));
      }
      return budget > 0;
    };
    // Recorded strains are whole multiples of dz: they meet max_strain up to rounding.
    const double end = load_.max_strain - 1e-6 * dz / p.h0;
    while (p.strain(s) < end && point(1)) {}
    if (unload_)
      while (p.strain(s) > 1e-6 * dz / p.h0 && s.scene().walls[p.top].force.z() > 0 && point(-1)) {}
    run.log(fmt::format("{} force evaluations in {} increments of strain {:.4g}", planned - budget,
                        (curve_.rows() - 1) * per_record, dz / p.h0));
  }

  std::string figure(System& s) const override {
    if (curve_.rows() == 0) return "";
    return fmt::format("strain {:.3f}, stress {:.4g} Pa", curve_.column("strain").back(),
                       curve_.column("stress").back());
  }

 private:
  void record(System& s, const Platen& p) {
    const SampleGeometry& g = p.g;
    const int top = p.top, floor = p.floor;
    const double h = s.scene().walls[top].point.z() - p.z0, h0 = p.h0;
    const Energies E = s.energies();
    const ClusterStats c = contact_clusters(s, floor, top);
    const double strain_energy = E.strain();
    curve_.add_row(
        {{"time", s.scene().time},
         {"strain", 1 - h / h0},
         {"thickness", h},
         {"density", g.basis_weight / h},
         {"stress", s.scene().walls[top].force.z() / g.area},
         {"floor_stress", -s.scene().walls[floor].force.z() / g.area},
         {"energy_normal", E.bond_normal},
         {"energy_shear", E.bond_shear},
         {"energy_bending", E.bond_bending},
         {"energy_twist", E.bond_twist},
         {"energy_contact", E.contact_normal + E.contact_tangential},
         {"energy_wall", E.wall},
         {"kinetic", E.kinetic + E.rotational},
         {"kinetic_to_strain", strain_energy > 0 ? (E.kinetic + E.rotational) / strain_energy : 0},
         {"contacts_per_fibre", c.contacts_per_fibre},
         {"clusters", static_cast<double>(c.clusters)},
         {"bridging_clusters", static_cast<double>(c.bridging)},
         {"bridging_energy_share", c.bridging_energy_share()}});
  }

  // Why the loading branch (the start to the largest strain) measures no stress–density curve:
  // fewer than kMeasuredPoints points, or a platen stress that never rose above its value at the
  // start or above zero; "" when it measures one.
  std::string unmeasured_loading() const {
    const std::vector<double>& e = curve_.column("strain");
    const std::vector<double>& p = curve_.column("stress");
    if (e.empty()) return "the curve has no point";
    const size_t end = std::max_element(e.begin(), e.end()) - e.begin() + 1;
    if (end < kMeasuredPoints)
      return fmt::format(
          "only {} points on the loading branch (to strain {:.4g}, of max_strain {:.4g}, "
          "a point every {:.4g} in strain); a curve needs {}",
          end, e[end - 1], load_.max_strain, load_.record_strain, kMeasuredPoints);
    const size_t peak = std::max_element(p.begin(), p.begin() + end) - p.begin();
    if (peak == 0)
      return fmt::format(
          "the platen stress is largest at the first point ({:.4g} Pa): it never rose above "
          "its value at the start",
          p[0]);
    if (p[peak] <= 0)
      return fmt::format("the platen stress never rose above zero (at most {:.4g} Pa)", p[peak]);
    return "";
  }

  LoadingKeys load_;
  LoadingMethod method_;
  bool unload_;
  Curve curve_;
};

std::unique_ptr<Stage> make(Section& keys) { return std::make_unique<ZdCompression>(keys); }

}  // namespace

StageType zd_compression_stage() {
  std::vector<Parameter> keys = LoadingMethod::declare("0.005", "1e-5");
  keys.push_back(
      {"unload", T::Boolean, dim::none, "false", "move the platen back until it carries no load"});
  return {"zd_compression",
          "Uniaxial compression in the thickness direction between the floor and a top platen "
          "(and optional unloading): at a constant strain rate, or as a sequence of FIRE "
          "equilibria (method); the duration is an upper bound (quasistatic: on the force "
          "evaluations).",
          {"fibres"},
          {},
          LoadingKeys::declare("100", "0.6", "0.01", keys),
          make};
}

}  // namespace fibredem
