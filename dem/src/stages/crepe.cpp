// The crepe stage (thesis §4, Figure 5; docs/creping.md): the sheet glued to the floor (the
// Yankee's surface, locally flat) travels with it at the machine speed into a fixed doctor blade,
// a mesh wall whose face rises from the surface at the pocket angle; the sheet crepes in the
// pocket and leaves up the blade face, where beads past the take-off height are drawn away at the
// reel speed V (1 − crepe ratio) along the face. The box is opened in MD (x) and stays periodic
// in CD (y). Recorded: the blade force, the shares of fibre–fibre and adhesive bonds broken
// against the time since the impact, then the crepe frequency and amplitude of the sheet on the
// blade face, and the fragments that left the sheet (dust ≤ 0.4 mm, lint).
#include "fibredem/analysis/crepe_analysis.hpp"
#include "fibredem/analysis/sample_geometry.hpp"
#include "fibredem/io/stl.hpp"
#include "fibredem/keys/units.hpp"
#include "fibredem/stages/stage.hpp"
#include "fibredem/state/doctor_blade.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace fibredem {

namespace {

using T = Parameter::Type;
using B = Parameter::Bound;

// The thesis' figure: the share of bonds lost within this time of the impact.
constexpr double kThesisWindow = 0.375e-3;  // [s]

class Crepe final : public Stage {
 public:
  explicit Crepe(Section& k) {
    speed_ = k.quantity("machine_speed");
    ratio_ = k.quantity("crepe_ratio");
    pocket_ = k.quantity("pocket_angle");
    if (!(pocket_ > 0.2 && pocket_ < kPi - 0.2))
      k.fail("pocket_angle", "must lie between 11° and 169°");
    gap_ = k.quantity("blade_gap");
    tip_radius_ = k.quantity("tip_radius");
    const std::string file = k.file("blade_file");
    const double unit = k.quantity("blade_unit");
    if (!file.empty()) {
      if (tip_radius_ > 0) k.fail("tip_radius", "a blade from blade_file has the file's tip");
      try {
        blade_file_ = read_stl(file, unit);
      } catch (const Error& e) {
        k.fail("blade_file", e.what());
      }
      blade_name_ = file;
    }
    height_ =
        k.has("blade_height") ? std::optional<double>(k.quantity("blade_height")) : std::nullopt;
    step_factor_ = k.quantity("step_factor");
    frames_ = k.small_integer("frames");
  }

  void check(const System& s) const override {
    check_floor(s);
    check_sheet_box(s.scene().domain);
  }

  void run(StageRun& run) override {
    System& s = run.system();
    const int floor = floor_wall(s);
    const SampleGeometry g = sample_geometry(s);
    const Beads& b = s.scene().beads;
    double x_front = -kInfinity, a_max = 0;
    for (size_t i = 0; i < b.size(); ++i) {
      x_front = std::max(x_front, b.x[i].x() + b.radius[i]);
      a_max = std::max(a_max, b.radius[i]);
    }
    const double length = s.scene().domain.length().x();
    const double H = height_.value_or(std::max(0.3 * length, 5 * (g.top - g.bottom)));
    const double z0 = s.scene().walls[floor].point.z();
    tip_ = Vec3(x_front + gap_, 0, z0 - blade_tip_lift(pocket_, tip_radius_));  // touches z0
    face_ = Vec3(-std::cos(pocket_), 0, std::sin(pocket_));     // up the face from the tip
    normal_ = Vec3(-std::sin(pocket_), 0, -std::cos(pocket_));  // the face's side of the pocket
    takeoff_ = 0.8 * H;
    const double reel = speed_ * (1 - ratio_);
    const size_t cut = cut_open_in_x(s);
    Scene& sc = s.edit();
    Domain& d = sc.domain;
    d.hi.x() = std::max(d.hi.x(), tip_.x() + H) + 4 * a_max;
    d.lo.x() = std::min(d.lo.x(), tip_.x() - H) - 4 * a_max;
    d.hi.z() = std::max(d.hi.z(), z0 + H + reel * run.planned_steps() * s.dt() + 4 * a_max);
    sc.walls[floor].velocity = Vec3(speed_, 0, 0);
    // No global damping: it would drag the sheet against the lab frame at the machine speed.
    s.set_damping(0, s.integration().local_damping);
    for (size_t i = 0; i < sc.beads.size(); ++i)
      if (sc.beads.inv_mass[i] > 0) sc.beads.v[i] += Vec3(speed_, 0, 0);
    // The blade across the box in y and a period beyond (periodic: the mesh spans it).
    const double y0 = d.lo.y() - d.length().y(), y1 = d.hi.y() + d.length().y();
    sc.meshes.push_back(blade_file_ ? file_blade(y0, y1, sc.walls[floor].material)
                                    : doctor_blade_mesh({tip_, pocket_, H, tip_radius_}, y0, y1,
                                                        sc.walls[floor].material));
    s.set_up();
    if (step_factor_ != 1) {
      if (!s.integration().auto_dt)
        throw Error("crepe: step_factor needs integration.dt = \"auto\"");
      const TimeStepEstimate est = s.estimate_step();
      if (step_factor_ * s.dt() > est.dt_critical)
        throw Error(
            fmt::format("crepe: step_factor {} makes dt {:.4g} s, above the critical "
                        "step {:.4g} s set by {}",
                        step_factor_, step_factor_ * s.dt(), est.dt_critical, est.limited_by));
      s.set_dt(step_factor_ * s.dt());  // the stability monitor still watches every step
    }

    const double bonds0 = inter_fibre_bonds(s), adhesives0 = s.scene().adhesives.size();
    const size_t broken0 = s.scene().broken_bonds.size();
    const double caliper0 = g.top - g.bottom;
    const int blade_index = static_cast<int>(s.scene().meshes.size()) - 1;
    const int64_t steps = run.planned_steps();
    const int64_t chunk = std::max<int64_t>(1, steps / 400);
    const int64_t frame_every = frames_ > 0 ? std::max<int64_t>(1, 400 / frames_) : 0;
    double impact = -1;
    Curve curve;
    for (int64_t done = 0, rows = 0; done < steps; ++rows) {
      const int64_t n = std::min(chunk, steps - done);
      run.advance(n);
      done += n;
      if (frame_every > 0 && rows % frame_every == 0) run.output().write_snapshot(s);
      take_off(s, reel);
      const MeshWall& bl = s.scene().meshes[blade_index];
      if (impact < 0 && bl.force.norm() > 0) impact = s.scene().time;
      const double t = s.scene().time - run.stage_start();
      curve.add_row(
          {{"time", t},
           {"time_since_impact", impact < 0 ? 0.0 : s.scene().time - impact},
           {"blade_force_x", bl.force.x()},
           {"blade_force_z", bl.force.z()},
           {"fibre_bonds_broken", bonds0 > 0 ? broken_fibre_bonds(s, broken0) / bonds0 : 0.0},
           {"adhesives_broken", adhesives0 > 0 ? 1 - s.scene().adhesives.size() / adhesives0 : 0.0},
           {"taken_off", static_cast<double>(taken_)}});
    }
    // The sheet on the blade face: each bead's distance up the face s and from it h.
    std::vector<std::pair<double, double>> profile;
    for (size_t i = 0; i < b.size(); ++i) {
      const Vec3 r = s.scene().beads.x[i] - tip_;
      const double up = r.dot(face_), off = r.dot(normal_);
      if (up > 0 && up * std::sin(pocket_) < takeoff_ && off > -2 * a_max && off < H)
        profile.emplace_back(up, off + s.scene().beads.radius[i]);
    }
    const CrepeProfile p = crepe_profile(profile, 2 * a_max);
    const Fragments f = fragments(s.scene());
    const double share_window = share_at(curve, kThesisWindow);
    curve.attributes = {{"machine_speed", speed_},
                        {"reel_speed", reel},
                        {"pocket_angle", pocket_},
                        {"impact_time", impact < 0 ? -1 : impact - run.stage_start()},
                        {"crepe_frequency", p.frequency},
                        {"crepe_amplitude", p.amplitude},
                        {"profile_length", p.length},
                        {"caliper_before", caliper0},
                        {"fibre_bonds_before", bonds0},
                        {"adhesives_before", adhesives0},
                        {"fibre_bonds_broken_at_0375ms", share_window},
                        {"fragments", static_cast<double>(f.count)},
                        {"dust_mass", f.dust_mass},
                        {"lint_mass", f.lint_mass},
                        {"fragment_speed", f.mean_speed}};
    run.output().write_curve(curve);
    run.output().write_structure(s);
    summary_ = fmt::format(
        "{:.3g} crepes/cm, amplitude {}; {:.1f} % of the fibre–fibre bonds and {:.1f} % of the "
        "adhesive bonds broken; {} fragments (dust {}, lint {})",
        p.frequency / 100, format_quantity(p.amplitude, dim::length),
        100 * curve.column("fibre_bonds_broken").back(),
        100 * curve.column("adhesives_broken").back(), f.count,
        format_quantity(f.dust_mass, dim::mass), format_quantity(f.lint_mass, dim::mass));
    run.log(fmt::format("cut open in MD: {} bonds across the periodic x boundary removed", cut));
    run.log(summary_);
  }

  std::string figure(System&) const override { return summary_; }

 private:
  // The blade of blade_file, its origin at the tip: it must span y0 ≤ y ≤ y1.
  MeshWall file_blade(double y0, double y1, int material) const {
    MeshWall m;
    m.name = "blade";
    m.material = material;
    m.centre = tip_;
    m.vertices = blade_file_->vertices;
    m.faces = blade_file_->faces;
    double lo = kInfinity, hi = -kInfinity;
    for (const Vec3& v : m.vertices) {
      lo = std::min(lo, v.y() + tip_.y());
      hi = std::max(hi, v.y() + tip_.y());
    }
    if (lo > y0 || hi < y1)
      throw Error(fmt::format(
          "crepe: the blade of {} spans y from {} to {}; it must span {} to {} (the periodic box "
          "in CD and a period beyond it on each side)",
          blade_name_, format_quantity(lo, dim::length), format_quantity(hi, dim::length),
          format_quantity(y0, dim::length), format_quantity(y1, dim::length)));
    return m;
  }

  // Beads past the take-off height are drawn along the face at the reel speed (kinematic).
  void take_off(System& s, double reel) {
    Beads& b = s.drive().beads;
    for (size_t i = 0; i < b.size(); ++i)
      if (b.inv_mass[i] > 0 && (b.x[i] - tip_).dot(Vec3::UnitZ()) > takeoff_) {
        b.make_kinematic(static_cast<int>(i));
        b.v[i] = reel * face_;
        b.w[i].setZero();
        ++taken_;
      }
  }

  static double inter_fibre_bonds(const System& s) {
    double n = 0;
    for (int t : s.scene().bonds.type) n += s.scene().bond_types[t].fibre_bond ? 0 : 1;
    return n;
  }
  static double broken_fibre_bonds(const System& s, size_t from) {
    double n = 0;
    const auto& log = s.scene().broken_bonds;
    for (size_t k = from; k < log.size(); ++k)
      n += s.scene().bond_types[log[k].type].fibre_bond ? 0 : 1;
    return n;
  }
  // The broken fibre–fibre bond share `window` after the impact (the last row before it).
  static double share_at(const Curve& c, double window) {
    const auto& t = c.column("time_since_impact");
    const auto& share = c.column("fibre_bonds_broken");
    double v = -1;
    for (size_t k = 0; k < t.size(); ++k)
      if (t[k] > 0 && t[k] <= window) v = share[k];
    return v;
  }

  double speed_ = 0, ratio_ = 0, pocket_ = 0, gap_ = 0, tip_radius_ = 0, takeoff_ = 0,
         step_factor_ = 1;
  int frames_ = 0;
  std::optional<double> height_;
  Vec3 tip_ = Vec3::Zero(), face_ = Vec3::UnitZ(), normal_ = -Vec3::UnitX();
  std::optional<TriangleMesh> blade_file_;  // blade_file's mesh, in the blade's frame
  std::string blade_name_;
  int64_t taken_ = 0;
  std::string summary_;
};

std::unique_ptr<Stage> make(Section& keys) { return std::make_unique<Crepe>(keys); }

}  // namespace

StageType crepe_stage() {
  return {
      "crepe",
      "The sheet on the Yankee (the floor, moving at the machine speed) scraped off by a fixed "
      "doctor blade: crepe frequency and amplitude, broken bonds against time, fragments.",
      {"fibres"},
      {"creped sheet"},
      {{"machine_speed", T::Quantity, dim::velocity, "33.333", "Yankee surface speed (2000 m/min)",
        B::Positive},
       {"crepe_ratio", T::Quantity, dim::none, "0.2",
        "1 − reel speed / machine speed: the take-off draws at V (1 − crepe_ratio)", B::Fraction},
       {"pocket_angle", T::Quantity, dim::angle, "\"85 deg\"",
        "angle between the blade face and the Yankee surface ahead of the tip (74–100° typical)",
        B::Positive},
       {"blade_gap", T::Quantity, dim::length, "\"50 um\"",
        "distance from the sheet's leading edge to the blade tip at the start", B::NonNegative},
       {"blade_file", T::Text, dim::none, "\"\"",
        "an STL file of the blade in its own frame (the tip at the origin, x along MD toward "
        "the blade's back, z up from the Yankee surface, y along CD), spanning the box in y and "
        "a period beyond each side; relative to the case file; \"\": the generated blade"},
       {"blade_unit", T::Quantity, dim::length, "\"1 m\"",
        "the length of one coordinate unit of blade_file", B::Positive},
       {"tip_radius", T::Quantity, dim::length, "0",
        "radius of the blade's rounded tip (an arc tangent to the face and the back, touching "
        "the surface); 0: sharp",
        B::NonNegative},
       {"blade_height", T::Quantity, dim::length,
        "= max(0.3 × the box's MD length, 5 × the sheet's thickness)",
        "height of the blade face; the take-off starts at 0.8 of it", B::Positive},
       {"step_factor", T::Quantity, dim::none, "1",
        "the stage's step as a multiple of the automatic one (a step-convergence study of the "
        "stage alone, from one checkpoint; above the critical step it is refused)",
        B::Positive},
       {"frames", T::Integer, dim::none, "0",
        "snapshots written evenly through the stage besides the output schedule's (the frames of "
        "the report's animation, at most 400)",
        B::NonNegative}},
      make};
}

}  // namespace fibredem
