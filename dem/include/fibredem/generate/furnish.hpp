// The `generate` part of forming (thesis §4.2): a furnish described as a user would describe it,
// turned into fibre centre-lines placed without overlaps in a slab periodic in x and y.
// Every parameter, unit, default and construction is in docs/forming.md, "Fibre generation".
#pragma once
#include "fibredem/state/domain.hpp"
#include "fibredem/state/material.hpp"
#include <cstdint>
#include <random>

namespace fibredem {

class System;

// A portable random stream: std::mt19937_64 (fully specified by the standard) with our own
// uniform and normal transforms, since the std:: distributions differ between library versions.
class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}
  double uniform();  // [0, 1), 53 random bits
  double normal();   // standard normal (Marsaglia polar method)
 private:
  std::mt19937_64 engine_;
  double spare_ = 0;
  bool has_spare_ = false;
};

// Contour-length distribution of a furnish, truncated to [min, max] by rejection.
struct LengthDistribution {
  enum class Kind { Fixed, Normal, LogNormal, Table };
  Kind kind = Kind::Fixed;
  double mean = 2e-3;               // [m] Fixed: the length; Normal, LogNormal: the mean of L
  double sd = 0;                    // [m] Normal, LogNormal: the standard deviation of L itself
  std::vector<double> lengths;      // [m] Table: the lengths that occur ...
  std::vector<double> weights;      //     ... and their relative frequencies by number
  double min = 0, max = kInfinity;  // [m] truncation; the lower bound is at least 2 beads (ℓ)
};

struct Furnish {
  std::string name;
  int material = 0;      // index into the materials; its density is the wall density
  double fraction = 1;   // share of the fibre mass when several furnishes are mixed
  double width = 30e-6;  // fibre diameter [m]; bead radius a = width / 2
  LengthDistribution length;
  double shape_factor = 1;    // curl: end-to-end / contour length, in [0.5, 1]
  int kinks = 0;              // kinks per fibre
  double kink_angle = 0;      // [rad], in [0, π)
  double twist = 0;           // [rad/m] about the fibre axis (bead-orientation field)
  double anisotropy = 1;      // in-plane ⟨cos²φ⟩/⟨sin²φ⟩, φ from x = MD; 1 = isotropic
  double inclination_sd = 0;  // standard deviation of the inclination out of the plane [rad]
  double bead_spacing = 0;    // ℓ [m], ≤ 2a; 0 = 2a
};

struct FormingSpec {
  double size_x = 2e-3, size_y = 2e-3;  // sample [m], periodic in x and y
  double z0 = 0, z1 = 1e-3;             // slab [m]; its height sets the consistency
  double basis_weight = 0;              // [kg/m²] (20 g/m² = 0.02); or ...
  int fibre_count = 0;                  // ... a number of fibres (exactly one of the two > 0)
  std::vector<Furnish> furnishes;
  uint64_t seed = 1;
  int max_tries = 10000;  // random positions tried per fibre before giving up
  // The slab: [0, size_x] × [0, size_y] × [z0, z1], periodic in x and y.
  Domain domain() const;
};

struct GeneratedFibre {
  std::vector<Vec3> centres;       // bead centres, unwrapped across x/y; spacing exactly ℓ
  std::vector<Quat> orientations;  // per bead: body x along the tangent, turned by the twist
  double radius = 0;               // a [m]
  int material = 0;
  int furnish = 0;                // index into FormingSpec::furnishes
  double spacing() const;         // ℓ [m]
  double contour_length() const;  // (n − 1) ℓ [m]
  double volume() const;          // π a² (n − 1) ℓ [m³]; the mass is ρ × volume
};

// One fibre of the furnish with its centroid at the origin, oriented, checked free of
// self-overlap in the given (periodic) domain. Throws Error on an invalid furnish.
GeneratedFibre make_fibre(const Furnish& furnish, int furnish_index, const Domain& domain,
                          Random& random);

// The whole network: fibres drawn until the basis weight (or count) is met, then placed by
// random sequential placement. Throws Error on an invalid spec or a slab too dense to fill.
std::vector<GeneratedFibre> generate_network(const FormingSpec& spec,
                                             const std::vector<Material>& materials);

// Adds the fibres with System::add_fibre (mass-corrected beads), then takes their bead
// orientations as the bonds' reference state, so the twist persists. Returns the fibre ids.
std::vector<int> add_to_system(System& system, const std::vector<GeneratedFibre>& fibres);

}  // namespace fibredem
