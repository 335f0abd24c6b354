// What the mechanical test stages (zd_compression, tensile) share: their loading keys, and a
// specimen tested at rest, on a copy unless `restore` is false (the next stage then gets the
// network as it was before the test, as from a fresh sample).
#pragma once
#include "fibredem/io/curve.hpp"
#include "fibredem/stages/stage.hpp"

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
