// The generate stage (thesis §4.2): fibres of one or more furnishes placed at random, free of
// overlaps, in a slab of the scene's box (periodic in x and y); the slab height sets the
// consistency. Reports what it made (counts, lengths, curl, orientation tensor) in /structure.
#include "fibredem/generate/furnish.hpp"
#include "fibredem/generate/network_report.hpp"
#include "fibredem/analysis/sample_geometry.hpp"
#include "fibredem/stages/stage.hpp"
#include <fmt/format.h>

namespace fibredem {

namespace {

using T = Parameter::Type;
using B = Parameter::Bound;

// The length distributions a furnish may take (fibredem/generate/furnish.hpp; a table of lengths is for
// programs, not case files).
const std::vector<Option<LengthDistribution::Kind>>& length_distributions() {
  using K = LengthDistribution::Kind;
  static const std::vector<Option<K>> all = {{"fixed", "every fibre `length`", K::Fixed},
                                             {"normal",
                                              "of mean `length` and standard deviation `length_sd`",
                                              K::Normal},
                                             {"lognormal", "likewise", K::LogNormal}};
  return all;
}

TableSchema furnish_schema() {
  const Furnish f;
  return {"stages.furnish",
          "[[stages.furnish]]",
          "One furnish of a generate stage.",
          {{"name", T::Text, dim::none, "\"\"", "a label"},
           {"material", T::Text, dim::none, kRequired, "the fibres' material (a [materials.NAME])"},
           {"fraction", T::Quantity, dim::none, "1", "share of the fibre mass (mixed furnishes)",
            B::Positive},
           {"width", T::Quantity, dim::length, fmt::format("{}", f.width), "fibre width (diameter)",
            B::Positive},
           {"length", T::Quantity, dim::length, kRequired, "mean fibre (contour) length",
            B::Positive},
           {"length_sd", T::Quantity, dim::length, "0", "standard deviation of the length",
            B::NonNegative},
           choice_key("length_distribution", length_distributions(), "the length distribution"),
           {"length_min", T::Quantity, dim::length, "0", "shortest length kept", B::NonNegative},
           {"length_max", T::Quantity, dim::length, "inf", "longest length kept", B::Positive},
           {"shape_factor", T::Quantity, dim::none, "1", "curl: end-to-end / contour length, 0.5–1",
            B::Positive},
           {"kinks", T::Integer, dim::none, "0", "kinks per fibre"},
           {"kink_angle", T::Quantity, dim::angle, "0", "angle of each kink", B::NonNegative},
           {"twist", T::Quantity, dim::angle * dim::length.power(-1), "0", "twist about the axis"},
           {"anisotropy", T::Quantity, dim::none, "1", "MD/CD ratio ⟨cos²φ⟩/⟨sin²φ⟩ (1: isotropic)",
            B::Positive},
           {"inclination_sd", T::Quantity, dim::angle, "0", "spread of the out-of-plane angle",
            B::NonNegative},
           {"bead_spacing", T::Quantity, dim::length, "0", "bead spacing ℓ ≤ 2a (0: 2a)",
            B::NonNegative}}};
}

class Generate final : public Stage {
 public:
  explicit Generate(Section& k) {
    spec_.basis_weight = k.quantity("basis_weight");
    spec_.fibre_count = k.small_integer("fibre_count");
    spec_.z0 = k.quantity("slab_bottom");
    spec_.z1 = k.quantity("slab_top");
    spec_.seed = static_cast<uint64_t>(k.integer("seed"));
    spec_.max_tries = k.small_integer("max_tries");
    if ((spec_.basis_weight > 0) == (spec_.fibre_count > 0))
      k.fail("basis_weight", "give either basis_weight or fibre_count (> 0), not both");
    if (spec_.z1 <= spec_.z0) k.fail("slab_top", "the slab must be above slab_bottom");
    const toml::array& list = k.tables("furnish");
    if (list.empty()) k.fail("furnish", "a generate stage needs at least one [[stages.furnish]]");
    for (const toml::node& entry : list) {
      Section f(*entry.as_table(), furnish_schema(), "stages.furnish");
      Furnish fu;
      fu.name = f.text("name");
      materials_.push_back(f.text("material"));
      material_lines_.push_back(entry.as_table()->get("material")->source().begin.line);
      fu.fraction = f.quantity("fraction");
      fu.width = f.quantity("width");
      fu.length.kind = f.choice("length_distribution", length_distributions()).value;
      fu.length.mean = f.quantity("length");
      fu.length.sd = f.quantity("length_sd");
      fu.length.min = f.quantity("length_min");
      fu.length.max = f.quantity("length_max");
      fu.shape_factor = f.quantity("shape_factor");
      fu.kinks = f.small_integer("kinks");
      fu.kink_angle = f.quantity("kink_angle");
      fu.twist = f.quantity("twist");
      fu.anisotropy = f.quantity("anisotropy");
      fu.inclination_sd = f.quantity("inclination_sd");
      fu.bead_spacing = f.quantity("bead_spacing");
      spec_.furnishes.push_back(fu);
      k.resolved.insert_or_assign("furnish", toml::array{});  // replaced below
      furnish_resolved_.push_back(std::move(f.resolved));
    }
    k.resolved.insert_or_assign("furnish", furnish_resolved_);
  }

  void check(const System& scene) const override {
    check_sheet_box(scene.scene().domain);
    for (size_t k = 0; k < materials_.size(); ++k)
      if (material_id(scene, k) < 0) {
        std::vector<std::string> names;
        for (const Material& m : scene.scene().materials)
          names.push_back(fmt::format("\"{}\"", m.name));
        throw Error(
            fmt::format("[[stages.furnish]] {} (line {}) names material \"{}\", which "
                        "the case does not define; its materials: {}",
                        k, material_lines_[k], excerpt(materials_[k]), fmt::join(names, ", ")));
      }
  }

  void build(System& s) override {
    if (built_) return;
    built_ = true;
    for (size_t k = 0; k < spec_.furnishes.size(); ++k)
      spec_.furnishes[k].material = material_id(s, k);
    spec_.size_x = s.scene().domain.length().x();
    spec_.size_y = s.scene().domain.length().y();
    const Vec3 shift(s.scene().domain.lo.x(), s.scene().domain.lo.y(), 0);
    std::vector<GeneratedFibre> fibres = generate_network(spec_, s.scene().materials);
    for (GeneratedFibre& f : fibres)
      for (Vec3& c : f.centres) c += shift;
    add_to_system(s, fibres);
  }

  void run(StageRun& run) override {
    System& s = run.system();
    if (!built_) {
      build(s);
      s.set_up();
    }
    const NetworkReport r = report_network(s);
    summary_ = fmt::format(
        "{} fibres, {} beads, mean length {:.4g} m, shape factor {:.3f}, "
        "basis weight {:.4g} g/m², orientation a_xx {:.3f}",
        r.fibres, r.beads, r.length_mean, r.shape_factor_mean, 1e3 * r.basis_weight, r.a_xx);
    run.log(summary_);
    run.output().write_structure(s);
    run.advance(run.planned_steps());
  }

  std::string figure(System&) const override { return summary_; }

 private:
  // The id of furnish k's material in the scene, or −1.
  int material_id(const System& s, size_t k) const {
    for (size_t m = 0; m < s.scene().materials.size(); ++m)
      if (s.scene().materials[m].name == materials_[k]) return static_cast<int>(m);
    return -1;
  }

  FormingSpec spec_;
  bool built_ = false;
  std::vector<std::string> materials_;
  std::vector<toml::source_index> material_lines_;  // of each furnish's material key
  toml::array furnish_resolved_;
  std::string summary_;
};

std::unique_ptr<Stage> make(Section& keys) { return std::make_unique<Generate>(keys); }

}  // namespace

StageType generate_stage() {
  return {"generate",
          "Fibres of the furnishes placed at random without overlaps in a slab of the box "
          "(periodic in x and y); then the scene moves for the stage's duration (may be short).",
          {},
          {"beads", "fibres"},
          {{"basis_weight", T::Quantity, dim::areal_density, "0",
            "target basis weight (or fibre_count)", B::NonNegative},
           {"fibre_count", T::Integer, dim::none, "0", "number of fibres (or basis_weight)"},
           {"slab_bottom", T::Quantity, dim::length, kRequired,
            "bottom of the slab the fibres are placed in"},
           {"slab_top", T::Quantity, dim::length, kRequired,
            "top of the slab (its height sets the consistency)"},
           {"seed", T::Integer, dim::none, "1",
            "random seed: the same seed gives the same network"},
           {"max_tries", T::Integer, dim::none, "10000",
            "positions tried per fibre before the slab counts as too dense"},
           {"furnish", T::Tables, dim::none, kRequired, "the furnishes, [[stages.furnish]]"}},
          make};
}

}  // namespace fibredem
