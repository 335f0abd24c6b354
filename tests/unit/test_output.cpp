// The HDF5 results file and its XDMF index (docs/output.md), read back with the HDF5 C API.
#include "fibredem/io/output.hpp"
#include "fibredem/io/output_layout.hpp"
#include <gtest/gtest.h>
#include <hdf5/serial/hdf5.h>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace fibredem;

namespace {

const double a = 10e-6;

// Two fibres of 5 beads (a = 10 µm, spacing 20 µm), periodic in x and y over a floor at z = 0:
// fibre 0 along x on the floor, fibre 1 along y across it, each overlapping its support by 0.2 µm.
System two_fibres() {
  System s;
  Material m;
  m.name = "pulp";
  m.youngs_modulus = 30e9;
  m.shear_modulus = 11.5e9;
  m.density = 1500;
  s.edit().add_material(m);
  s.edit().domain.lo = Vec3(0, 0, 0);
  s.edit().domain.hi = Vec3(200e-6, 200e-6, 200e-6);
  s.edit().domain.periodic[0] = s.edit().domain.periodic[1] = true;
  std::vector<Vec3> along_x, along_y;
  for (int k = 0; k < 5; ++k) {
    along_x.push_back(Vec3(60e-6 + 2 * a * k, 100e-6, a - 0.2e-6));
    along_y.push_back(Vec3(100e-6, 60e-6 + 2 * a * k, 3 * a - 0.4e-6));
  }
  s.edit().add_fibre(along_x, a, 0);
  s.edit().add_fibre(along_y, a, 0);
  PlaneWall floor;
  floor.name = "floor";
  s.edit().walls.push_back(floor);
  s.edit().gravity = Vec3(0, 0, -9.81);
  s.set_up();
  return s;
}

// The HDF5 C API, as a reader of the file would use it.
struct Reader {
  hid_t file;
  explicit Reader(const std::string& path)
      : file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
  ~Reader() { H5Fclose(file); }
  std::vector<hsize_t> dims(const std::string& path) const {
    const hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
    const hid_t space = H5Dget_space(d);
    std::vector<hsize_t> out(static_cast<size_t>(std::max(0, H5Sget_simple_extent_ndims(space))));
    H5Sget_simple_extent_dims(space, out.data(), nullptr);
    H5Sclose(space);
    H5Dclose(d);
    return out;
  }
  template <class T>
  std::vector<T> read(const std::string& path, hid_t type) const {
    size_t n = 1;
    for (hsize_t k : dims(path)) n *= k;
    std::vector<T> v(n);
    const hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
    if (n > 0) {
      EXPECT_GE(H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0) << path;
    }
    H5Dclose(d);
    return v;
  }
  template <class T>
  T attribute(const std::string& object, const std::string& name, hid_t type) const {
    T v{};
    const hid_t at = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Aread(at, type, &v), 0) << object << " " << name;
    H5Aclose(at);
    return v;
  }
};

std::vector<double> flat(const std::vector<Vec3>& v) {
  std::vector<double> out;
  for (const Vec3& x : v) out.insert(out.end(), x.data(), x.data() + 3);
  return out;
}

std::string path_in_temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

}  // namespace

TEST(OutputFile, SnapshotsTimeseriesAndBrokenBondsReadBack) {
  const std::string path = path_in_temp("fibrenet_test_output.h5");
  const std::string parameters = "[case]\nname = \"two fibres\"\n";
  System s = two_fibres();
  {
    OutputFile out(path, parameters);
    out.write_snapshot(s);
    s.run(20);
    out.append_timeseries(s);
    s.run(20);
    out.append_timeseries(s);
    out.write_snapshot(s);
    out.write_broken_bonds(s);
    Curve curve;
    curve.add_row({{"strain", 0.0}, {"stress", 1.0}});
    curve.add_row({{"strain", 0.1}, {"stress", 2.0}});
    curve.attributes = {{"area", 4e-8}};
    out.write_curve(curve);
    curve.add_row({{"strain", 0.2}, {"stress", 3.0}});
    out.write_curve(curve);  // replaces the first
  }
  const Reader r(path);
  ASSERT_GE(r.file, 0);

  // /parameters: the resolved case, verbatim.
  {
    const hid_t d = H5Dopen2(r.file, "/parameters", H5P_DEFAULT);
    const hid_t t = H5Dget_type(d);
    std::string text(H5Tget_size(t), '\0');
    ASSERT_GE(H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()), 0);
    EXPECT_EQ(text.c_str(), parameters);
    H5Tclose(t);
    H5Dclose(d);
  }

  // The last snapshot equals the state it was written from.
  const std::string g = "/snapshots/000001";
  const size_t N = s.scene().beads.size(), M = s.scene().bonds.size();
  EXPECT_EQ(r.attribute<double>(g, "time", H5T_NATIVE_DOUBLE), s.scene().time);
  EXPECT_EQ(r.attribute<int64_t>(g, "step", H5T_NATIVE_INT64), s.scene().step);
  EXPECT_EQ(r.dims(g + "/position"), (std::vector<hsize_t>{N, 3}));
  EXPECT_EQ(r.read<double>(g + "/position", H5T_NATIVE_DOUBLE), flat(s.scene().beads.x));
  EXPECT_EQ(r.read<double>(g + "/velocity", H5T_NATIVE_DOUBLE), flat(s.scene().beads.v));
  EXPECT_EQ(r.read<double>(g + "/angular_velocity", H5T_NATIVE_DOUBLE), flat(s.scene().beads.w));
  EXPECT_EQ(r.dims(g + "/orientation"), (std::vector<hsize_t>{N, 4}));
  const auto q = r.read<double>(g + "/orientation", H5T_NATIVE_DOUBLE);
  for (size_t k = 0; k < N; ++k) {
    const Quat& e = s.scene().beads.q[k];
    EXPECT_EQ(std::vector<double>(q.begin() + 4 * k, q.begin() + 4 * k + 4),
              (std::vector<double>{e.w(), e.x(), e.y(), e.z()}));
  }
  EXPECT_EQ(r.read<double>(g + "/radius", H5T_NATIVE_DOUBLE), s.scene().beads.radius);
  EXPECT_EQ(r.read<int32_t>(g + "/fibre", H5T_NATIVE_INT32), s.scene().beads.fibre);
  EXPECT_EQ(r.read<int64_t>(g + "/global_id", H5T_NATIVE_INT64), s.scene().beads.gid);
  EXPECT_EQ(r.dims(g + "/bonds/pairs"), (std::vector<hsize_t>{M, 2}));
  const auto ends = r.read<int32_t>(g + "/bonds/pairs", H5T_NATIVE_INT32);
  for (size_t k = 0; k < M; ++k) {
    EXPECT_EQ(ends[2 * k], s.scene().bonds.i[k]);
    EXPECT_EQ(ends[2 * k + 1], s.scene().bonds.j[k]);
  }
  EXPECT_EQ(r.read<int64_t>(g + "/bonds/gid", H5T_NATIVE_INT64), s.scene().bonds.gid);
  EXPECT_EQ(r.read<int32_t>(g + "/bonds/type", H5T_NATIVE_INT32), s.scene().bonds.type);

  // The crossing fibres touch: each listed pair overlaps by the listed amount.
  const auto pairs = r.read<int32_t>(g + "/contacts/pairs", H5T_NATIVE_INT32);
  const auto overlap = r.read<double>(g + "/contacts/overlap", H5T_NATIVE_DOUBLE);
  ASSERT_GE(overlap.size(), 1u);
  ASSERT_EQ(pairs.size(), 2 * overlap.size());
  for (size_t k = 0; k < overlap.size(); ++k) {
    const int i = pairs[2 * k], j = pairs[2 * k + 1];
    EXPECT_GT(overlap[k], 0);
    EXPECT_DOUBLE_EQ(overlap[k], 2 * a - (s.scene().beads.x[i] - s.scene().beads.x[j]).norm());
  }

  // Two rows of time series; the last equals the state now.
  const Energies E = s.energies();
  EXPECT_EQ(r.dims("/timeseries/kinetic"), (std::vector<hsize_t>{2}));
  EXPECT_EQ(r.read<double>("/timeseries/kinetic", H5T_NATIVE_DOUBLE)[1], E.kinetic);
  EXPECT_EQ(r.read<double>("/timeseries/total", H5T_NATIVE_DOUBLE)[1], E.total());
  EXPECT_EQ(r.read<double>("/timeseries/time", H5T_NATIVE_DOUBLE)[1], s.scene().time);
  EXPECT_EQ(r.read<int64_t>("/timeseries/step", H5T_NATIVE_INT64), (std::vector<int64_t>{20, 40}));
  EXPECT_EQ(r.read<int64_t>("/timeseries/bonds", H5T_NATIVE_INT64)[1], static_cast<int64_t>(M));
  for (const char* name : {"rotational", "bond_normal", "bond_shear", "bond_bending", "bond_twist",
                           "contact_normal", "contact_tangential", "wall", "potential", "broken"})
    EXPECT_EQ(r.dims(std::string("/timeseries/") + name), (std::vector<hsize_t>{2})) << name;
  EXPECT_EQ(r.dims("/timeseries/walls/floor/force"), (std::vector<hsize_t>{2, 3}));
  const auto force = r.read<double>("/timeseries/walls/floor/force", H5T_NATIVE_DOUBLE);
  EXPECT_EQ(std::vector<double>(force.begin() + 3, force.end()), flat({s.scene().walls[0].force}));
  EXPECT_EQ(r.dims("/timeseries/walls/floor/position"), (std::vector<hsize_t>{2, 3}));

  // No bond broke: the log is an empty table.
  EXPECT_EQ(r.dims("/broken_bonds/bond_gid"), (std::vector<hsize_t>{0}));
  EXPECT_EQ(r.dims("/broken_bonds/ratio"), (std::vector<hsize_t>{0, 4}));

  EXPECT_EQ(r.read<double>("/curve/stress", H5T_NATIVE_DOUBLE), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(r.attribute<double>("/curve", "area", H5T_NATIVE_DOUBLE), 4e-8);
}

// Energies for the time series are evaluated without touching the state: a run that writes
// every few steps goes exactly where a run that writes nothing goes.
TEST(OutputFile, WritingDoesNotPerturbTheRun) {
  System quiet = two_fibres(), written = two_fibres();
  OutputFile out(path_in_temp("fibrenet_test_unperturbed.h5"), "");
  for (int block = 0; block < 10; ++block) {
    quiet.run(20);
    written.run(20);
    out.append_timeseries(written);
    out.write_snapshot(written);
  }
  EXPECT_EQ(flat(quiet.scene().beads.x), flat(written.scene().beads.x));
  EXPECT_EQ(flat(quiet.scene().beads.v), flat(written.scene().beads.v));
  EXPECT_EQ(flat(quiet.scene().beads.w), flat(written.scene().beads.w));
}

TEST(OutputFile, XdmfNamesTheSnapshotDatasets) {
  const std::string path = path_in_temp("fibrenet_test_xdmf.h5");
  System s = two_fibres();
  OutputFile out(path, "");
  out.write_snapshot(s);
  s.run(5);
  out.write_snapshot(s);
  const std::string xdmf = path_in_temp("fibrenet_test_xdmf.xdmf");
  ASSERT_TRUE(std::filesystem::exists(xdmf));
  std::ifstream in(xdmf);
  std::stringstream text;
  text << in.rdbuf();
  const std::string x = text.str();
  for (const std::string& item :
       {std::string("CollectionType=\"Temporal\""), std::string("TopologyType=\"Polyline\""),
        std::string("NumberOfElements=\"8\""), std::string("GeometryType=\"XYZ\""),
        std::string("fibrenet_test_xdmf.snapshots/000000.h5:/position"),
        std::string("fibrenet_test_xdmf.snapshots/000001.h5:/bonds/pairs"),
        std::string("fibrenet_test_xdmf.snapshots/000001.h5:/radius"),
        std::string("fibrenet_test_xdmf.snapshots/000001.h5:/fibre"),
        std::string("fibrenet_test_xdmf.snapshots/000001.h5:/velocity")})
    EXPECT_NE(x.find(item), std::string::npos) << item;
  size_t grids = 0;
  for (size_t at = x.find("<Time "); at != std::string::npos; at = x.find("<Time ", at + 1))
    ++grids;
  EXPECT_EQ(grids, 2u);
}

// Beads without bonds are vertex cells over the snapshot's /vertices (0, 1, …, N − 1): ParaView's
// Xdmf3 reader shows no cells without that connectivity.
TEST(OutputFile, XdmfOfBeadsWithoutBondsNamesTheirVertices) {
  const std::string path = path_in_temp("fibrenet_test_vertices.h5");
  System s;
  Material m;
  m.density = 2500;
  m.youngs_modulus = 63e9;
  s.edit().add_material(m);
  s.edit().domain.hi = Vec3(1e-3, 1e-3, 1e-3);
  for (int k = 0; k < 3; ++k) s.edit().add_fibre({Vec3(2e-4 + 3e-4 * k, 5e-4, 5e-4)}, 1e-4, 0);
  s.set_up();
  {
    OutputFile out(path, "");
    out.write_snapshot(s);
  }
  const Reader r(path_in_temp("fibrenet_test_vertices.snapshots/000000.h5"));
  EXPECT_EQ(r.read<int32_t>("/vertices", H5T_NATIVE_INT32), (std::vector<int32_t>{0, 1, 2}));
  std::ifstream in(path_in_temp("fibrenet_test_vertices.xdmf"));
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(
      text.str().find(
          "<Topology TopologyType=\"Polyvertex\" NodesPerElement=\"1\" "
          "NumberOfElements=\"3\">\n     <DataItem Dimensions=\"3\" NumberType=\"Int\" "
          "Precision=\"4\" Format=\"HDF\">fibrenet_test_vertices.snapshots/000000.h5:/vertices"),
      std::string::npos)
      << text.str();
}

TEST(OutputFile, UnwritablePathIsAnErrorNamingIt) {
  const std::string path = path_in_temp("no_such_folder/fibrenet.h5");
  try {
    OutputFile out(path, "");
    FAIL() << "created " << path;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

// A state whose energy is not finite (a bead thrown far off while its bond holds) is an Error
// naming the value, and the file keeps the rows it had.
TEST(OutputFile, NonFiniteRowIsRefusedAndNotWritten) {
  const std::string path = path_in_temp("fibrenet_test_nonfinite.h5");
  System s = two_fibres();
  OutputFile out(path, "");
  out.append_timeseries(s);
  s.drive().beads.x[1].x() = 1e300;  // finite, but the bond energy k δ²/2 overflows
  try {
    out.append_timeseries(s);
    FAIL() << "a non-finite row was written";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the state is not physical"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("inf"), std::string::npos) << e.what();
  }
  const Reader r(path);
  EXPECT_EQ(r.dims("/timeseries/total"), (std::vector<hsize_t>{1}));
  EXPECT_EQ(r.dims("/timeseries/step"), (std::vector<hsize_t>{1}));
}

// The writers follow the declared layout (output_layout.hpp): a column, attribute or group it
// does not declare is an Error naming it, and the file keeps what it had.
TEST(OutputFile, UndeclaredObjectIsRefused) {
  const std::string path = path_in_temp("fibrenet_test_undeclared.h5");
  OutputFile out(path, "");
  Curve declared;
  declared.add_row({{"strain", 0.0}, {"stress", 1.0}});
  out.write_curve(declared);
  const std::pair<Curve, std::string> undeclared[] = {
      {Curve{{{"strain", {0.0}}, {"stess", {1.0}}}, {}}, "'/curve/stess'"},
      {Curve{{{"strain", {0.0}}}, {{"modulos", 1.0}}}, "attribute 'modulos' of '/curve'"}};
  for (const auto& [c, what] : undeclared) {
    try {
      out.write_curve(c);
      FAIL() << what << " was written";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(what + " is not in the output layout"), std::string::npos)
          << e.what();
    }
  }
  try {
    out.write_curve(declared, "curves");
    FAIL() << "/curves was written";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'/curves' is not in the output layout"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(layout::declared(layout::File::Results, "/timeseries/walls/platen/force"));
  EXPECT_TRUE(layout::declared(layout::File::Checkpoint, "/walls/3", "pattern_pitch"));
  EXPECT_FALSE(layout::declared(layout::File::Snapshot, "/timeseries/time"));
}
