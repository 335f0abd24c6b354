// The press and emboss stages (thesis §4.2: "pressing the surface of the simulated network
// either with flat or patterned surfaces"): a platen driven down onto the network on the floor at
// `speed` until the gap reaches `target_thickness` or the platen pressure reaches
// `target_pressure`, held for `hold`, then lifted off at `release_speed` (`release`) and the
// network left to spring back for `relax`. The emboss platen carries bumps or ridges
// (WallPattern); its gap is measured at the pattern's tips. The spring-back (thickness after
// release against the pressed gap) is reported. With method = "quasistatic" the platen moves in
// increments instead, each relaxed by FIRE to a force balance (a sequence of equilibria, as the
// quasistatic ZD test), down to the target and back up until it carries no load; the released
// sheet is relaxed by FIRE too.
//
// To keep a density (thesis §6: networks "compressed to a range of densities"):
// - `set_shape`: the fibres' shape at the end of the hold becomes their stress-free shape
//   (System::set_bond_shapes; a wet-pressed sheet dried under the press). The contacts stay
//   elastic, so the sheet still springs back by their overlaps.
// - bonding in the pressed state: a press with `release = false` leaves its platen held, a bond
//   stage bonds the network under it, and the next press stage presses on with that platen (or,
//   with neither target, holds it where it is) and releases it.
#include "fibredem/io/curve.hpp"
#include "fibredem/generate/network_report.hpp"
#include "fibredem/analysis/sample_geometry.hpp"
#include "fibredem/stages/stage.hpp"
#include "mechanical_test.hpp"
#include <cmath>
#include <fmt/format.h>

namespace fibredem {

namespace {

using T = Parameter::Type;
using B = Parameter::Bound;

// The emboss platen's patterns (fibredem/state/wall.hpp).
const std::vector<Option<WallPattern::Kind>>& patterns() {
  static const std::vector<Option<WallPattern::Kind>> all = {{"bumps", "on a square lattice",
                                                              WallPattern::Kind::Bumps},
                                                             {"ridges", "along y",
                                                              WallPattern::Kind::Ridges}};
  return all;
}

class Press final : public Stage {
 public:
  Press(Section& k, bool emboss)
      : thickness_(k.quantity("target_thickness")),
        pressure_(k.quantity("target_pressure")),
        speed_(k.quantity("speed")),
        hold_(k.quantity("hold")),
        release_(k.boolean("release")),
        release_speed_(k.quantity("release_speed")),
        relax_(k.quantity("relax")),
        set_shape_(k.boolean("set_shape")),
        method_(k) {
    if (thickness_ > 0 && pressure_ > 0)
      k.fail("target_thickness", "give either target_thickness or target_pressure, not both");
    if (emboss) {
      pattern_.kind = k.choice("pattern", patterns()).value;
      pattern_.height = k.quantity("pattern_height");
      pattern_.radius = k.quantity("pattern_radius");
      pattern_.pitch = k.quantity("pattern_pitch");
      if (2 * pattern_.radius > pattern_.pitch)
        k.fail("pattern_radius",
               "bumps or ridges wider than the pitch overlap: use a radius ≤ pitch / 2");
    }
  }

  void check(const System& scene) const override {
    check_sheet_box(scene.scene().domain);
    check_floor(scene);
    if (thickness_ == 0 && pressure_ == 0 && top_platen(scene) < 0)
      throw Error(
          "give target_thickness or target_pressure (only a press that releases a platen "
          "held by an earlier press, one with release = false, may have neither)");
  }
  // Released, the platen is gone; else it stays, held for the next press.
  void leave(System& scene) const override {
    const int top = top_platen(scene);
    if (release_ && top >= 0) scene.edit().remove_wall(top);
    if (!release_ && top < 0) add_top_platen(scene, 0, 0, floor_wall(scene));
  }

  void run(StageRun& run) override {
    System& s = run.system();
    const int floor = floor_wall(s);
    const SampleGeometry g = sample_geometry(s);
    const double z0 = s.scene().walls[floor].point.z();
    int top = top_platen(s);  // held by an earlier press (release = false): pressed on as it is
    if (top < 0) {
      if (thickness_ > 0 && thickness_ >= g.top - z0)
        throw Error(
            fmt::format("press: target_thickness {:.4g} m is not below the network's "
                        "thickness {:.4g} m",
                        thickness_, g.top - z0));
      top = add_top_platen(s, g.top + pattern_.height, -speed_, floor);
      s.edit().walls[top].pattern = pattern_;
    } else {
      s.edit().walls[top].velocity = Vec3(0, 0, -speed_);
    }
    const double tip = s.scene().walls[top].pattern.height;
    s.set_up();
    // A recorded point each time the platen moves 0.2 % of the sheet's thickness, or (quasistatic)
    // by an increment.
    const double move = method_.quasistatic ? method_.increment : kRecordedMove;
    const double record = move * (g.top - z0);
    auto chunk = [&](double v) { return std::max<int64_t>(1, std::llround(record / v / s.dt())); };
    int64_t budget = run.planned_steps();
    auto gap = [&] { return s.scene().walls[top].point.z() - tip - z0; };  // at the tips
    auto pressure = [&] { return s.scene().walls[top].force.z() / g.area; };
    auto add_row = [&] {
      curve_.add_row({{"time", s.scene().time}, {"gap", gap()}, {"stress", pressure()}});
      return budget > 0;
    };
    auto steps = [&](int64_t n) {  // within the duration
      n = std::min(n, budget);
      run.advance(n);
      budget -= n;
    };
    // Quasistatic: each balance is to tolerance × the press's load, target_pressure × area or
    // the largest platen force so far (0 before it touches: the largest force after the move).
    double load = pressure_ * g.area;
    // One recorded point: the platen driven for it (dynamic), or moved by `dz` and relaxed
    // (quasistatic).
    auto advance = [&](double dz, double speed) {
      if (!method_.quasistatic) {
        steps(chunk(speed));
        return add_row();
      }
      s.drive().walls[top].point.z() += dz;
      method_.relax_within(s, budget,
                           fmt::format("press: the increment to a gap of {:.4g} m", gap()), load);
      run.check_stop();
      load = std::max(load, s.scene().walls[top].force.z());
      return add_row();
    };
    if (method_.quasistatic) s.drive().walls[top].velocity.setZero();
    auto pressing = [&] { return thickness_ > 0 ? gap() > thickness_ : pressure() < pressure_; };
    double below_gap = gap(), below = pressure();  // the last balance short of the target
    auto next_move = [&] {  // quasistatic: an increment, not past a target thickness
      below_gap = gap();
      below = pressure();
      return -(thickness_ > 0 ? std::min(record, gap() - thickness_) : record);
    };
    while (pressing() && advance(method_.quasistatic ? next_move() : 0, speed_)) {}
    // Quasistatic, past the target pressure: the gap of the target found by the secant between
    // the balances either side of it, to within kPressureTolerance (a few balances).
    double above_gap = gap(), above = pressure();
    for (int n = 0; method_.quasistatic && pressure_ > 0 && budget > 0 && n < 8 &&
                    std::fabs(pressure() / pressure_ - 1) > kPressureTolerance;
         ++n) {
      const double to = above_gap + (above - pressure_) / (above - below) * (below_gap - above_gap);
      advance(to - gap(), 0);
      (pressure() < pressure_ ? below_gap : above_gap) = gap();
      (pressure() < pressure_ ? below : above) = pressure();
    }
    s.drive().walls[top].velocity.setZero();
    const double pressed = gap();
    if (!method_.quasistatic) {  // a sequence of equilibria has nothing to ring down
      steps(std::llround(hold_ / s.dt()));
      add_row();
    }
    const double peak = pressure();
    const double released = set_shape_ ? s.set_bond_shapes() : 0;
    // The set takes the fibres' elastic forces away from the contacts and walls they balanced:
    // quasistatic, the sheet is balanced again under the held platen (the dynamic press moves on
    // from the unbalanced state).
    if (set_shape_ && method_.quasistatic && budget > 0) {
      method_.relax_within(s, budget, "press: the set sheet under the platen", load);
      add_row();
    }
    double dropped = 0, dropped_gap = 0;  // the platen's pressure and gap when the budget ran out
    if (release_) {
      if (!method_.quasistatic) s.drive().walls[top].velocity = Vec3(0, 0, release_speed_);
      while (s.scene().walls[top].force.z() > 0 && advance(record, release_speed_)) {}
      if (s.scene().walls[top].force.z() > 0) {
        dropped = pressure();
        dropped_gap = gap();
      }
      s.edit().remove_wall(top);
      s.set_up();
      if (method_.quasistatic) {
        if (budget > 0 && dropped == 0)
          method_.relax_within(s, budget, "press: the released sheet", load);
      } else {
        steps(std::llround(relax_ / s.dt()));  // the platen is gone: no more points
      }
    }
    if (method_.quasistatic) {  // the step did not advance: the pressed state is recorded here
      run.output().write_snapshot(s);
      run.output().append_timeseries(s);
    }
    const NetworkReport r = report_network(s);
    curve_.attributes = {{"pressed_thickness", pressed},
                         {"pressure_at_hold", peak},
                         {"thickness_after", r.thickness},
                         {"set_energy", released},
                         {"spring_back", release_ ? (r.thickness - pressed) / pressed : 0}};
    for (auto& a : method_.attributes(method_.increment)) curve_.attributes.push_back(a);
    run.log(fmt::format("pressed to {:.4g} m at {:.4g} Pa; thickness after {:.4g} m", pressed, peak,
                        r.thickness));
    run.output().write_curve(curve_);
    run.output().write_structure(s);
    // A platen lifted off a sheet that still pushes on it releases the sheet at once: it springs
    // back freely (and rings) instead of following the platen up at release_speed, and a bond or
    // test stage after it would take that moving sheet for a pressed one.
    if (dropped > 0)
      throw Error(fmt::format(
          "press: the duration ended before the release was done: the platen still carried "
          "{:.4g} Pa at a gap of {:.4g} m (pressed to {:.4g} m) and was removed at once, "
          "releasing the sheet from there; give the stage a longer duration (it ends when the "
          "platen carries no more load)",
          dropped, dropped_gap, pressed));
  }

 private:
  double thickness_, pressure_, speed_, hold_;
  bool release_;
  double release_speed_;
  double relax_;
  bool set_shape_;
  LoadingMethod method_;
  WallPattern pattern_;
  Curve curve_;
  // The platen's move between recorded points, a share of the sheet's thickness.
  static constexpr double kRecordedMove = 2e-3;
  // Quasistatic: how close to target_pressure the pressed balance is brought.
  static constexpr double kPressureTolerance = 1e-2;
};

std::vector<Parameter> press_keys() {
  std::vector<Parameter> keys = {
      {"target_thickness", T::Quantity, dim::length, "0",
       "gap to press to (or target_pressure; neither: release a held platen)", B::NonNegative},
      {"target_pressure", T::Quantity, dim::pressure, "0",
       "platen pressure to press to (or target_thickness)", B::NonNegative},
      {"speed", T::Quantity, dim::velocity, "0.1", "platen speed", B::Positive},
      {"hold", T::Quantity, dim::time, "0", "time held at the target", B::NonNegative},
      {"release", T::Boolean, dim::none, "true", "lift the platen off afterwards"},
      {"release_speed", T::Quantity, dim::velocity, "0.1",
       "speed of the lift-off: the sheet follows the platen up and leaves it at this speed",
       B::Positive},
      {"relax", T::Quantity, dim::time, "0", "time left to spring back after release",
       B::NonNegative},
      {"set_shape", T::Boolean, dim::none, "false",
       "the pressed shape becomes the fibres' stress-free shape before the release (plastic set)"}};
  // Quasistatic: the platen's move per increment as a share of the sheet's thickness, a recorded
  // point each; speed, release_speed, hold and relax do not apply.
  const std::vector<Parameter> method = LoadingMethod::declare("2e-3", "1e-4");
  keys.insert(keys.end(), method.begin(), method.end());
  return keys;
}

std::unique_ptr<Stage> make_press(Section& keys) { return std::make_unique<Press>(keys, false); }
std::unique_ptr<Stage> make_emboss(Section& keys) { return std::make_unique<Press>(keys, true); }

}  // namespace

StageType press_stage() {
  return {
      "press",
      "A flat platen pressed onto the network to a thickness or a pressure, held, released "
      "(or kept for a bond stage and released by the next press); the duration bounds the stage.",
      {"fibres"},
      {},
      press_keys(),
      make_press};
}

StageType emboss_stage() {
  std::vector<Parameter> keys = press_keys();
  keys.insert(keys.end(), {choice_key("pattern", patterns(), "the pattern"),
                           {"pattern_height", T::Quantity, dim::length, kRequired,
                            "height H of the bumps or ridges", B::Positive},
                           {"pattern_radius", T::Quantity, dim::length, kRequired,
                            "radius R of a bump (half-width of a ridge)", B::Positive},
                           {"pattern_pitch", T::Quantity, dim::length, kRequired, "lattice pitch",
                            B::Positive}});
  return {"emboss",
          "A patterned platen (bumps or ridges, profile H(1 − (r/R)²)²) pressed onto the network, "
          "held and released like press; target_thickness is the gap at the pattern's tips.",
          {"fibres"},
          {},
          keys,
          make_emboss};
}

}  // namespace fibredem
