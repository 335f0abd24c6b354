// The results file of a run (docs/output.md).
#include "fibredem/io/output.hpp"
#include "fibredem/generate/network_report.hpp"
#include "io/hdf5_file.hpp"
#include "io/xdmf.hpp"
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <functional>

namespace fibredem {

namespace {
constexpr int32_t kOutputFormat = 1;  // layout version of docs/output.md
using IndexPair = std::pair<int32_t, int32_t>;
}  // namespace

struct OutputFile::Impl {
  h5::File file;
  std::string xdmf_path, snapshot_dir;  // <stem>.xdmf, <stem>.snapshots/
  std::vector<xdmf::Snapshot> snapshots;
  size_t broken_written = 0, adhesives_written = 0;
};

namespace {

std::string stem_with(const std::string& path, const std::string& extension) {
  return std::filesystem::path(path).replace_extension(extension).string();
}

void remove_or_fail(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::remove_all(p, ec);
  if (ec)
    throw Error(fmt::format("cannot remove the earlier result {}: {}", p.string(), ec.message()));
}

}  // namespace

OutputFile::OutputFile(const std::string& path, const std::string& resolved_parameters)
    : path_(path) {
  // The stage's earlier results go first, so no file left over can pass for this run's.
  for (const std::string& old : {path, stem_with(path, ".xdmf"), stem_with(path, ".snapshots")})
    remove_or_fail(old);
  impl_.reset(new Impl{
      h5::File::create(path), stem_with(path, ".xdmf"), stem_with(path, ".snapshots"), {}, 0});
  h5::File& f = impl_->file;
  f.follow(layout::File::Results);
  unsigned major = 0, minor = 0, release = 0;
  H5get_libversion(&major, &minor, &release);
  f.set_attribute("/", "fibrenet_output_format", kOutputFormat);
  f.set_attribute("/", "hdf5_version", fmt::format("{}.{}.{}", major, minor, release));
  f.write_text("/parameters", resolved_parameters);
  f.commit(false);
}

OutputFile::OutputFile(const std::string& path, const System& s, Continue) : path_(path) {
  impl_.reset(new Impl{
      h5::File::edit(path), stem_with(path, ".xdmf"), stem_with(path, ".snapshots"), {}, 0});
  h5::File& f = impl_->file;
  f.follow(layout::File::Results);
  if (!f.has_attribute("/", "fibrenet_output_format"))
    f.fail("not a FibreNet results file (no attribute 'fibrenet_output_format')");
  // What was written after the state `s` goes: later time-series rows, snapshots, log entries.
  size_t rows = 0;
  if (f.exists("/timeseries/step")) {
    const auto steps = f.read<int64_t>("/timeseries/step");
    rows = static_cast<size_t>(std::upper_bound(steps.begin(), steps.end(), s.scene().step) -
                               steps.begin());
  }
  const std::function<void(const std::string&)> cut = [&](const std::string& group) {
    for (const std::string& name : f.members(group)) {
      const std::string item = group + "/" + name;
      if (f.is_group(item))
        cut(item);
      else
        f.truncate(item, rows);
    }
  };
  cut("/timeseries");
  for (const std::string& name : f.members("/broken_bonds"))
    f.truncate("/broken_bonds/" + name, s.scene().broken_bonds.size());
  impl_->broken_written = s.scene().broken_bonds.size();
  for (const std::string& name : f.members("/broken_adhesives"))
    f.truncate("/broken_adhesives/" + name, s.scene().broken_adhesives.size());
  impl_->adhesives_written = s.scene().broken_adhesives.size();
  const std::string dir = std::filesystem::path(impl_->snapshot_dir).filename().string();
  for (const std::string& name : f.members("/snapshots")) {
    const std::string g = "/snapshots/" + name, file = dir + "/" + name + ".h5";
    if (f.attribute<int64_t>(g, "step") > s.scene().step) {
      f.remove(g);
      remove_or_fail(std::filesystem::path(impl_->snapshot_dir) / (name + ".h5"));
      continue;
    }
    impl_->snapshots.push_back({name, file, f.attribute<double>(g, "time"), f.rows(g + "/position"),
                                f.rows(g + "/bonds/gid")});
  }
  f.commit(false);
  xdmf::write(impl_->xdmf_path, impl_->snapshots);
}

OutputFile::OutputFile(Discard) {}

OutputFile::~OutputFile() = default;

void OutputFile::write_snapshot(const System& s) {
  if (!writes()) return;
  s.check_stability();  // between the run's checks a blow-up must not reach the file as NaN
  const std::string name = fmt::format("{:06d}", impl_->snapshots.size());
  const std::filesystem::path dir(impl_->snapshot_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(fmt::format("cannot create {}: {}", dir.string(), ec.message()));
  // The snapshot's own file is complete on disk before the results file links it.
  h5::File f = h5::File::create((dir / (name + ".h5")).string());
  f.follow(layout::File::Snapshot);
  const Beads& b = s.scene().beads;
  f.set_attribute("/", "time", s.scene().time);
  f.set_attribute("/", "step", s.scene().step);
  f.write("/position", b.x);
  f.write("/velocity", b.v);
  f.write("/angular_velocity", b.w);
  if (b.has_orientation()) f.write("/orientation", b.q);
  f.write("/radius", b.radius);
  f.write("/fibre", b.fibre);
  f.write("/global_id", b.gid);
  if (s.scene().bonds.size() ==
      0) {  // the XDMF file's vertex cells: ParaView's Xdmf3 reader needs them
    std::vector<int32_t> vertices(b.size());
    for (size_t i = 0; i < vertices.size(); ++i) vertices[i] = static_cast<int32_t>(i);
    f.write("/vertices", vertices);
  }

  std::vector<IndexPair> ends(s.scene().bonds.size());
  for (size_t k = 0; k < ends.size(); ++k) ends[k] = {s.scene().bonds.i[k], s.scene().bonds.j[k]};
  f.write("/bonds/pairs", ends);
  f.write("/bonds/gid", s.scene().bonds.gid);
  f.write("/bonds/type", s.scene().bonds.type);

  // Pairs of the neighbour list that overlap now: δ = a_i + a_j − |x_i − x_j| > 0.
  std::vector<IndexPair> touching;
  std::vector<double> overlap;
  const NeighborList& nl = s.neighbors();
  for (size_t k = 0; k < nl.size(); ++k) {
    const int i = nl.i[k], j = nl.j[k];
    const double delta = s.scene().overlap(i, j);
    if (delta > 0) {
      touching.emplace_back(i, j);
      overlap.push_back(delta);
    }
  }
  f.write("/contacts/pairs", touching);
  f.write("/contacts/overlap", overlap);
  f.commit();  // synced: the results file may be synced next, and must not link a lost file

  const std::string file = dir.filename().string() + "/" + name + ".h5";
  impl_->file.link_external("/snapshots/" + name, file);
  impl_->file.commit(false);
  impl_->snapshots.push_back({name, file, s.scene().time, b.size(), s.scene().bonds.size()});
  xdmf::write(impl_->xdmf_path, impl_->snapshots);
}

void OutputFile::append_timeseries(System& s) {
  if (!writes()) return;
  s.check_stability();
  h5::File& f = impl_->file;
  const Energies E = s.energies();
  const std::pair<const char*, double> values[] = {{"time", s.scene().time},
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
  for (const auto& [name, v] : values)
    if (!std::isfinite(v))
      throw Error(
          fmt::format("{}: the time-series value '{}' at step {} is {}: the state is not "
                      "physical (an unstable step?); the row is not written",
                      path_, name, s.scene().step, v));
  append_broken_bonds(s);
  for (const auto& [name, v] : values) f.append(std::string("/timeseries/") + name, &v, 1);
  const std::pair<const char*, int64_t> counts[] = {
      {"step", s.scene().step},
      {"bonds", static_cast<int64_t>(s.scene().bonds.size())},
      {"broken", static_cast<int64_t>(s.scene().broken_bonds.size())},
      {"adhesives", static_cast<int64_t>(s.scene().adhesives.size())}};
  for (const auto& [name, n] : counts) f.append(std::string("/timeseries/") + name, &n, 1);
  for (size_t k = 0; k < s.scene().walls.size(); ++k) {
    const PlaneWall& w = s.scene().walls[k];
    const std::string g =
        "/timeseries/walls/" + (w.name.empty() ? fmt::format("wall{}", k) : w.name);
    f.append(g + "/force", &w.force, 1);
    f.append(g + "/position", &w.point, 1);
  }
  for (size_t k = 0; k < s.scene().meshes.size(); ++k) {
    const MeshWall& m = s.scene().meshes[k];
    const std::string g =
        "/timeseries/meshes/" + (m.name.empty() ? fmt::format("mesh{}", k) : m.name);
    f.append(g + "/force", &m.force, 1);
    f.append(g + "/torque", &m.torque, 1);
    f.append(g + "/centre", &m.centre, 1);
  }
  f.commit(false);
}

void OutputFile::write_broken_bonds(const System& s) {
  if (!writes()) return;
  append_broken_bonds(s);
  impl_->file.commit();  // synced: the stage's results survive a power loss from here on
}

void OutputFile::append_broken_bonds(const System& s) {
  // A test that puts its specimen back shortens the log to the specimen's: the file keeps the
  // bonds that broke in the test.
  const auto append = [&](const char* group, const std::vector<BrokenBond>& log, size_t& done) {
    if (log.size() < done) return;
    h5::append_broken_bonds(impl_->file, group, log.data() + done, log.size() - done);
    done = log.size();
  };
  append("/broken_bonds", s.scene().broken_bonds, impl_->broken_written);
  if (!s.scene().broken_adhesives.empty() || s.scene().adhesives.size() > 0)
    append("/broken_adhesives", s.scene().broken_adhesives, impl_->adhesives_written);
}

void OutputFile::write_curve(const Curve& c, const std::string& group) {
  if (!writes()) return;
  h5::File& f = impl_->file;
  const std::string g = "/" + group;
  f.remove(g);
  f.group(g);
  for (const auto& [name, values] : c.columns) f.write(g + "/" + name, values);
  for (const auto& [name, value] : c.attributes) f.set_attribute(g, name, value);
  f.commit(false);
}

void OutputFile::write_structure(const System& s) {
  if (!writes()) return;
  const NetworkReport r = report_network(s);
  Curve c;
  c.attributes = {{"fibres", static_cast<double>(r.fibres)},
                  {"beads", static_cast<double>(r.beads)},
                  {"length_mean", r.length_mean},
                  {"length_sd", r.length_sd},
                  {"shape_factor", r.shape_factor_mean},
                  {"basis_weight", r.basis_weight},
                  {"thickness", r.thickness},
                  {"density", r.density},
                  {"relative_density", r.relative_density},
                  {"anisotropy", r.anisotropy},
                  {"principal_angle", r.principal_angle},
                  {"contacts_per_fibre", r.contacts_per_fibre},
                  {"bonds_per_fibre", r.bonds_per_fibre}};
  c.columns = {{"orientation", {r.a_xx, r.a_xy, r.a_xy, r.a_yy}}};
  write_curve(c, "structure");
}

void OutputFile::commit() {
  if (writes()) impl_->file.commit();
}

}  // namespace fibredem
