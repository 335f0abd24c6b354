// The results file of a run (docs/output.md).
#include "fibredem/output.hpp"
#include "fibredem/network_report.hpp"
#include <set>
#include "io/hdf5_file.hpp"
#include "io/xdmf.hpp"
#include <filesystem>
#include <fmt/format.h>

namespace fibredem {

namespace {
constexpr int32_t kOutputFormat = 1;  // layout version of docs/output.md
using IndexPair = std::pair<int32_t, int32_t>;
}  // namespace

struct OutputFile::Impl {
  h5::File file;
  std::string xdmf_path, h5_name;
  std::vector<xdmf::Snapshot> snapshots;
  size_t broken_written = 0;
};

OutputFile::OutputFile(const std::string& path, const std::string& resolved_parameters)
    : path_(path) {
  const std::filesystem::path p(path);
  impl_.reset(new Impl{h5::File::create(path),
                       std::filesystem::path(p).replace_extension(".xdmf").string(),
                       p.filename().string(), {}, 0});
  h5::File& f = impl_->file;
  unsigned major = 0, minor = 0, release = 0;
  H5get_libversion(&major, &minor, &release);
  f.set_attribute("/", "fibrenet_output_format", kOutputFormat);
  f.set_attribute("/", "hdf5_version", fmt::format("{}.{}.{}", major, minor, release));
  f.write_text("/parameters", resolved_parameters);
  f.flush();
}

OutputFile::~OutputFile() = default;

void OutputFile::write_snapshot(const System& s) {
  s.check_stability();  // between the run's checks a blow-up must not reach the file as NaN
  h5::File& f = impl_->file;
  const std::string g = fmt::format("/snapshots/{:06d}", impl_->snapshots.size());
  const Beads& b = s.beads;
  f.group(g);
  f.set_attribute(g, "time", s.time);
  f.set_attribute(g, "step", s.step);
  f.write(g + "/position", b.x);
  f.write(g + "/velocity", b.v);
  f.write(g + "/angular_velocity", b.w);
  if (b.has_orientation()) f.write(g + "/orientation", b.q);
  f.write(g + "/radius", b.radius);
  f.write(g + "/fibre", b.fibre);
  f.write(g + "/global_id", b.gid);

  std::vector<IndexPair> ends(s.bonds.size());
  for (size_t k = 0; k < ends.size(); ++k) ends[k] = {s.bonds.i[k], s.bonds.j[k]};
  f.write(g + "/bonds/pairs", ends);
  f.write(g + "/bonds/gid", s.bonds.gid);
  f.write(g + "/bonds/type", s.bonds.type);

  // Pairs of the neighbour list that overlap now: δ = a_i + a_j − |x_i − x_j| > 0.
  std::vector<IndexPair> touching;
  std::vector<double> overlap;
  const NeighborList& nl = s.neighbors;
  for (size_t k = 0; k < nl.size(); ++k) {
    const int i = nl.i[k], j = nl.j[k];
    const double delta = b.radius[i] + b.radius[j] - s.domain.minimum_image(b.x[i] - b.x[j]).norm();
    if (delta > 0) {
      touching.emplace_back(i, j);
      overlap.push_back(delta);
    }
  }
  f.write(g + "/contacts/pairs", touching);
  f.write(g + "/contacts/overlap", overlap);

  impl_->snapshots.push_back({g, s.time, b.size(), s.bonds.size()});
  xdmf::write(impl_->xdmf_path, impl_->h5_name, impl_->snapshots);
  f.flush();
}

void OutputFile::append_timeseries(System& s) {
  s.check_stability();
  h5::File& f = impl_->file;
  const Energies E = s.energies();
  const std::pair<const char*, double> values[] = {
      {"time", s.time},
      {"kinetic", E.kinetic},
      {"rotational", E.rotational},
      {"bond_normal", E.bond_normal},
      {"bond_shear", E.bond_shear},
      {"bond_bending", E.bond_bending},
      {"bond_twist", E.bond_twist},
      {"contact_normal", E.contact_normal},
      {"contact_tangential", E.contact_tangential},
      {"wall", E.wall},
      {"potential", E.potential},
      {"total", E.total()}};
  for (const auto& [name, v] : values) f.append(std::string("/timeseries/") + name, &v, 1);
  const std::pair<const char*, int64_t> counts[] = {
      {"step", s.step},
      {"bonds", static_cast<int64_t>(s.bonds.size())},
      {"broken", static_cast<int64_t>(s.broken_bonds.size())}};
  for (const auto& [name, n] : counts) f.append(std::string("/timeseries/") + name, &n, 1);
  for (size_t k = 0; k < s.walls.size(); ++k) {
    const PlaneWall& w = s.walls[k];
    const std::string g =
        "/timeseries/walls/" + (w.name.empty() ? fmt::format("wall{}", k) : w.name);
    f.append(g + "/force", &w.force, 1);
    f.append(g + "/position", &w.point, 1);
  }
  f.flush();
}

void OutputFile::write_broken_bonds(const System& s) {
  const size_t n = s.broken_bonds.size(), done = impl_->broken_written;
  if (n < done)
    impl_->file.fail(fmt::format("the broken-bond log shrank from {} to {} entries", done, n));
  h5::append_broken_bonds(impl_->file, "/broken_bonds", s.broken_bonds.data() + done, n - done);
  impl_->broken_written = n;
  impl_->file.flush();
}

void OutputFile::write_curve(const Curve& c, const std::string& group) {
  h5::File& f = impl_->file;
  const std::string g = "/" + group;
  f.remove(g);
  f.group(g);
  for (const auto& [name, values] : c.columns) f.write(g + "/" + name, values);
  for (const auto& [name, value] : c.attributes) f.set_attribute(g, name, value);
  f.flush();
}

void OutputFile::write_structure(const System& s) {
  const NetworkReport r = report_network(s);
  std::set<std::pair<int64_t, int64_t>> joined;  // fibre pairs in contact or bonded
  int64_t contacts = 0, bonds = 0;
  for (size_t n = 0; n < s.neighbors.size(); ++n) {
    const int i = s.neighbors.i[n], j = s.neighbors.j[n];
    if (s.beads.fibre[i] == s.beads.fibre[j]) continue;
    if (s.beads.radius[i] + s.beads.radius[j] > s.domain.minimum_image(s.beads.x[j] - s.beads.x[i]).norm()) ++contacts;
  }
  for (size_t k = 0; k < s.bonds.size(); ++k) bonds += !s.bond_types[s.bonds.type[k]].fibre_bond;
  Curve c;
  const double per_fibre = r.fibres > 0 ? 2.0 / r.fibres : 0;
  c.attributes = {{"fibres", static_cast<double>(r.fibres)}, {"beads", static_cast<double>(r.beads)},
                  {"length_mean", r.length_mean}, {"length_sd", r.length_sd},
                  {"shape_factor", r.shape_factor_mean}, {"basis_weight", r.basis_weight},
                  {"thickness", r.thickness}, {"density", r.density},
                  {"relative_density", r.relative_density}, {"anisotropy", r.anisotropy},
                  {"contacts_per_fibre", per_fibre * contacts}, {"bonds_per_fibre", per_fibre * bonds}};
  c.columns = {{"orientation", {r.a_xx, r.a_xy, r.a_xy, r.a_yy}}};
  write_curve(c, "structure");
}

void OutputFile::flush() { impl_->file.flush(); }

}  // namespace fibredem
