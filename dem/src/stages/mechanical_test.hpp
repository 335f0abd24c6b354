// What the mechanical test stages (zd_compression, tensile) share: their loading keys, the
// loading method (the press's too), and a specimen tested at rest, on a copy unless `restore` is
// false (the next stage then gets the network as it was before the test, as from a fresh sample).
#pragma once
#include "fibredem/integrate/relaxation.hpp"
#include "fibredem/io/curve.hpp"
#include "fibredem/stages/stage.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace fibredem {

struct LoadingKeys {
  double strain_rate, max_strain, record_strain, mass_scaling;
  bool restore;
  explicit LoadingKeys(Section& k)
      : strain_rate(k.quantity("strain_rate")),
        max_strain(k.quantity("max_strain")),
        record_strain(k.quantity("record_strain")),
        mass_scaling(k.quantity("mass_scaling")),
        restore(k.boolean("restore")) {}

  // The declarations, with each test's defaults; `extra` follows them.
  static std::vector<Parameter> declare(const char* rate, const char* max_strain,
                                        const char* record, std::vector<Parameter> extra) {
    using T = Parameter::Type;
    using B = Parameter::Bound;
    std::vector<Parameter> keys = {
        {"strain_rate", T::Quantity, dim::rate, rate, "engineering strain rate", B::Positive},
        {"max_strain", T::Quantity, dim::none, max_strain, "strain at which loading stops",
         B::Positive},
        {"record_strain", T::Quantity, dim::none, record, "strain between recorded points",
         B::Positive},
        {"mass_scaling", T::Quantity, dim::none, "1",
         "factor on all masses during the test (quasi-static speed-up)", B::Positive},
        {"restore", T::Boolean, dim::none, "true",
         "test a copy: the next stage gets the network as it was before the test"}};
    keys.insert(keys.end(), extra.begin(), extra.end());
    return keys;
  }
};

// How a test loads its specimen: "dynamic", the platen or grip driven at the strain rate through
// the scene's dynamics; "quasistatic", a sequence of equilibria: strain increments, each relaxed
// by FIRE (relaxation.hpp, docs/model.md §7) to a force balance.
struct LoadingMethod {
  bool quasistatic;
  double increment;    // Δε of an increment (quasistatic)
  RelaxSettings fire;  // its tolerance (quasistatic)
  explicit LoadingMethod(Section& k)
      : quasistatic(k.choice("method", methods()).value), increment(k.quantity("increment")) {
    fire.tolerance = k.quantity("tolerance");
  }

  static const std::vector<Option<bool>>& methods() {
    static const std::vector<Option<bool>> all = {
        {"dynamic", "the platen or grip driven at strain_rate in simulated time", false},
        {"quasistatic",
         "increments of strain, each relaxed by FIRE to a force balance in pseudo-time", true}};
    return all;
  }
  static std::vector<Parameter> declare(const char* increment, const char* tolerance) {
    using T = Parameter::Type;
    using B = Parameter::Bound;
    return {choice_key("method", methods(), "how the specimen is loaded"),
            {"increment", T::Quantity, dim::none, increment,
             "quasistatic: the strain of one increment (record_strain is divided into a whole "
             "number of them, none larger)",
             B::Positive},
            {"tolerance", T::Quantity, dim::none, tolerance,
             "quasistatic: an increment is in balance when every free bead's force (and torque "
             "/ radius) is below tolerance × the largest bead or wall force after the platen or "
             "grip moved",
             B::Positive}};
  }
  // The increments per recorded point: record_strain in a whole number of them, none larger
  // than `increment`.
  int per_record(double record_strain) const {
    return std::max(1, static_cast<int>(std::ceil(record_strain / increment * (1 - 1e-12))));
  }
  // The curve's attributes of a quasistatic test (none for a dynamic one): the increment taken
  // and the tolerance.
  std::vector<std::pair<std::string, double>> attributes(double record_strain) const {
    if (!quasistatic) return {};
    return {{"increment", record_strain / per_record(record_strain)},
            {"tolerance", fire.tolerance}};
  }
  // The increments of one recorded point: each `move()` (the platen or grip by one increment),
  // then relaxed within `budget`; `what()` names the increment in the error if it does not
  // balance. Stops early when the budget runs out.
  template <class Move, class What>
  void increments(StageRun& run, System& s, double record_strain, int64_t& budget, Move&& move,
                  What&& what) const {
    for (int n = 0; n < per_record(record_strain) && budget > 0; ++n) {
      move();
      relax_within(s, budget, what());
      run.check_stop();
    }
  }
  // One increment's relaxation, within `budget` force evaluations (the stage's duration or
  // steps, counted down); `what` names the increment in the error if it does not balance.
  // `force_scale` [N]: what the tolerance is a share of (0: the largest force after the move).
  void relax_within(System& s, int64_t& budget, const std::string& what,
                    double force_scale = 0) const {
    RelaxSettings c = fire;
    c.max_iterations = budget;
    c.force_scale = force_scale;
    try {
      budget -= relax(s, c).force_evaluations;
    } catch (const Error& e) {
      throw Error(
          fmt::format("{}: {} (method = \"quasistatic\": the stage's duration or steps "
                      "bound the force evaluations of all its increments)",
                      what, e.what()));
    }
  }
};

// Saves the specimen and brings it to rest; put_back() restores it when `restore` is set and
// says whether it did.
class Specimen {
 public:
  Specimen(System& s, bool restore) : s_(s), restore_(restore), saved_(s) {
    for (size_t i = 0; i < s.scene().beads.size(); ++i) {
      s.drive().beads.v[i].setZero();
      s.drive().beads.w[i].setZero();
    }
  }
  bool put_back() {
    if (restore_) s_ = saved_;
    return restore_;
  }

 private:
  System& s_;
  bool restore_;
  System saved_;
};

// Runs a test's loading. If it stops with an Error (an instability at a large strain, say), the
// points recorded so far are still written, marked by the attribute stopped_by_error = 1, with
// the figures `summarise` adds to the curve's attributes, and the error goes on to the caller.
template <class Loading, class Summary>
void load_keeping_the_curve(StageRun& run, Curve& curve, Loading&& loading, Summary&& summarise) {
  try {
    loading();
  } catch (const Error&) {
    curve.attributes.emplace_back("stopped_by_error", 1.0);
    if (curve.rows() > 0) summarise();
    run.output().write_curve(curve);
    throw;
  }
}
template <class Loading>
void load_keeping_the_curve(StageRun& run, Curve& curve, Loading&& loading) {
  load_keeping_the_curve(run, curve, loading, [] {});
}

}  // namespace fibredem
