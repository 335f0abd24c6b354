// Checkpoint and restart (docs/output.md): a restarted run equals the uninterrupted one bit for
// bit, and a damaged or foreign file is an Error naming the file.
#include "fibredem/io/output.hpp"
#include <gtest/gtest.h>
#include <hdf5/serial/hdf5.h>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

using namespace fibredem;

namespace {

const double a = 10e-6;

// Two fibres of 5 beads (a = 10 µm, spacing 20 µm), periodic in x and y over a floor at z = 0,
// Hertz contact with friction, gravity. Fibre 0 lies along x on the floor, fibre 1 along y across
// it, each overlapping its support by 10 nm; both are pressed down and slide (fibre 1 also spins),
// so the tangential history of the pairs and of the floor carries the motion.
// `flyer` adds a third fibre crossing the box fast above them, so the neighbour list is rebuilt
// (and the beads sorted) every few tens of steps.
System scene(Scheme scheme, bool flyer) {
  System s;
  Material m;
  m.name = "pulp";
  m.youngs_modulus = 30e9;
  m.shear_modulus = 11.5e9;
  m.density = 1500;
  m.friction = 0.5;
  s.edit().add_material(m);
  s.edit().domain.lo = Vec3(0, 0, 0);
  s.edit().domain.hi = Vec3(200e-6, 200e-6, 200e-6);
  s.edit().domain.periodic[0] = s.edit().domain.periodic[1] = true;
  std::vector<Vec3> along_x, along_y, high;
  for (int k = 0; k < 5; ++k) {
    along_x.push_back(Vec3(60e-6 + 2 * a * k, 100e-6, a - 0.01e-6));
    along_y.push_back(Vec3(100e-6, 60e-6 + 2 * a * k, 3 * a - 0.02e-6));
    high.push_back(Vec3(150e-6 + 2 * a * k, 30e-6, 120e-6));
  }
  s.edit().add_fibre(along_x, a, 0);
  s.edit().add_fibre(along_y, a, 0);
  for (int k = 0; k < 10; ++k) {
    s.edit().beads.v[k] = k < 5 ? Vec3(-0.5, 0.2, -0.2) : Vec3(0.3, 2.0, -0.5);
    if (k >= 5) s.edit().beads.w[k] = Vec3(0, 0, 2e4);
  }
  if (flyer) {
    s.edit().add_fibre(high, a, 0);
    for (int k = 10; k < 15; ++k) s.edit().beads.v[k] = Vec3(150, 60, -5);
  }
  PlaneWall floor;
  floor.name = "floor";
  s.edit().walls.push_back(floor);
  s.edit().gravity = Vec3(0, 0, -9.81);
  s.edit_integration().scheme = scheme;
  s.edit_integration().sort_every = 50;
  s.set_up();
  return s;
}

template <class T>
bool same_bits(const std::vector<T>& x, const std::vector<T>& y) {
  return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(T)) == 0;
}

void expect_same_state(const System& x, const System& y) {
  EXPECT_TRUE(same_bits(x.scene().beads.x, y.scene().beads.x)) << "positions";
  EXPECT_TRUE(same_bits(x.scene().beads.v, y.scene().beads.v)) << "velocities";
  EXPECT_TRUE(same_bits(x.scene().beads.q, y.scene().beads.q)) << "orientations";
  EXPECT_TRUE(same_bits(x.scene().beads.w, y.scene().beads.w)) << "angular velocities";
  EXPECT_EQ(x.scene().beads.gid, y.scene().beads.gid);
  EXPECT_EQ(x.scene().step, y.scene().step);
  EXPECT_EQ(x.scene().time, y.scene().time);
}

std::string path_in_temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

bool any_nonzero(const std::vector<Vec3>& v) {
  for (const Vec3& x : v)
    if (x.squaredNorm() > 0) return true;
  return false;
}

// 400 steps uninterrupted vs 200, save, load into a new System, 200 more.
struct Restart {
  System whole, before, after;
};
Restart restart(const System& start, const std::string& path) {
  Restart r{start, start, {}};
  r.whole.run(400);
  r.before.run(200);
  checkpoint::save(path, r.before);
  r.after = checkpoint::load(path);
  r.after.run(200);
  return r;
}

void expect_load_error(const std::string& path, const std::string& item) {
  try {
    checkpoint::load(path);
    ADD_FAILURE() << "loaded " << path;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(item), std::string::npos) << what;
  }
}

}  // namespace

TEST(Checkpoint, RestartWithContactHistoryIsBitExact) {
  const std::string path = path_in_temp("fibrenet_test_restart_contact.h5");
  for (Scheme scheme : {Scheme::SymplecticEuler, Scheme::VelocityVerlet}) {
    SCOPED_TRACE(scheme == Scheme::SymplecticEuler ? "symplectic Euler" : "velocity Verlet");
    const Restart r = restart(scene(scheme, false), path);
    ASSERT_TRUE(any_nonzero(r.before.neighbors().shear)) << "no fibre–fibre friction history";
    ASSERT_TRUE(any_nonzero(r.before.scene().walls[0].shear)) << "no floor friction history";
    expect_same_state(r.whole, r.after);

    // The comparison sees the history: a restart that loses it goes elsewhere.
    System forgetful = checkpoint::load(path);
    NeighborList forgotten = forgetful.neighbors();
    for (Vec3& h : forgotten.shear) h.setZero();
    forgetful.resume(std::move(forgotten));
    forgetful.run(200);
    EXPECT_FALSE(same_bits(r.whole.scene().beads.x, forgetful.scene().beads.x));
  }
}

// The floor a turning mesh plate (a turntable about the box's vertical axis): the restart keeps
// its motion and its contacts' history.
TEST(Checkpoint, RestartWithATurningMeshWallIsBitExact) {
  const std::string path = path_in_temp("fibrenet_test_restart_mesh.h5");
  auto turntable = [] {
    System s = scene(Scheme::SymplecticEuler, false);
    MeshWall plate;
    plate.name = "turntable";
    plate.centre = Vec3(100e-6, 100e-6, 0);
    plate.vertices = {Vec3(-150e-6, -150e-6, 0), Vec3(150e-6, -150e-6, 0), Vec3(150e-6, 150e-6, 0),
                      Vec3(-150e-6, 150e-6, 0)};
    plate.faces = {{0, 1, 2}, {0, 2, 3}};
    plate.angular_velocity = Vec3(0, 0, 500);
    s.edit().walls.clear();
    s.edit().meshes.push_back(plate);
    s.set_up();
    return s;
  };
  const Restart r = restart(turntable(), path);
  ASSERT_GT(r.before.scene().meshes[0].contacts.size(), 0u);
  ASSERT_TRUE(any_nonzero(r.before.scene().meshes[0].contacts.shear)) << "no friction history";
  const System after = checkpoint::load(path);
  const MeshWall &saved = r.before.scene().meshes[0], &loaded = after.scene().meshes[0];
  EXPECT_EQ(loaded.name, "turntable");
  EXPECT_EQ(loaded.faces, saved.faces);
  EXPECT_TRUE(same_bits(loaded.vertices, saved.vertices));
  EXPECT_EQ(loaded.orientation.coeffs(), saved.orientation.coeffs());
  EXPECT_EQ(loaded.contacts.bead, saved.contacts.bead);
  EXPECT_TRUE(same_bits(loaded.contacts.shear, saved.contacts.shear));
  EXPECT_EQ(loaded.torque, saved.torque);
  expect_same_state(r.whole, r.after);
}

// The first fibre glued to the floor by a weak adhesive that the beads' motion damages and breaks:
// the restart keeps each bond's damage and the log of those that failed.
TEST(Checkpoint, RestartWithAdhesiveBondsIsBitExact) {
  const std::string path = path_in_temp("fibrenet_test_restart_adhesion.h5");
  auto glued = [] {
    System s = scene(Scheme::SymplecticEuler, false);
    AdhesiveType glue;
    glue.name = "glue";
    glue.stiffness = 1e12;
    glue.normal_strength = glue.shear_strength = 1e3;
    glue.normal_energy = glue.shear_energy = 5e-5;
    s.edit().adhesive_types.push_back(glue);
    for (int i = 0; i < 5; ++i)
      s.edit().adhesives.add(i, 0, 0, s.scene().beads.x[i], 1e-10 * (1 + i));
    s.set_up();
    return s;
  };
  const Restart r = restart(glued(), path);
  ASSERT_GT(r.before.scene().adhesives.size(), 0u);
  const System loaded = checkpoint::load(path);
  EXPECT_EQ(loaded.scene().adhesives.opening, r.before.scene().adhesives.opening);
  EXPECT_EQ(loaded.scene().adhesive_types[0].name, "glue");
  expect_same_state(r.whole, r.after);
  ASSERT_GT(r.whole.scene().broken_adhesives.size(), 0u) << "no bond failed: the test sees no log";
  EXPECT_EQ(r.after.scene().broken_adhesives.size(), r.whole.scene().broken_adhesives.size());
  EXPECT_EQ(r.after.scene().adhesives.gid, r.whole.scene().adhesives.gid);
}

TEST(Checkpoint, RestartAcrossRebuildsAndSortsIsBitExact) {
  const std::string path = path_in_temp("fibrenet_test_restart_sort.h5");
  for (Scheme scheme : {Scheme::SymplecticEuler, Scheme::VelocityVerlet}) {
    SCOPED_TRACE(scheme == Scheme::SymplecticEuler ? "symplectic Euler" : "velocity Verlet");
    const Restart r = restart(scene(scheme, true), path);
    ASSERT_GT(r.after.neighbors().builds, r.before.neighbors().builds)
        << "no rebuild after restart";
    ASSERT_GT(r.after.scene().book.last_sort_step, 200) << "no spatial sort after restart";
    ASSERT_FALSE(std::is_sorted(r.after.scene().beads.gid.begin(), r.after.scene().beads.gid.end()))
        << "the sort left the beads in order";
    expect_same_state(r.whole, r.after);
  }
}

TEST(Checkpoint, RestoresEveryField) {
  System s = scene(Scheme::VelocityVerlet, false);
  BondType glue;
  glue.name = "glue";
  glue.kn = 1e3;
  glue.fibre_bond = false;
  glue.Fr0 = 1e-3;
  s.edit().add_bond(2, 7, s.edit().add_bond_type(glue));  // a fibre–fibre bond at the crossing
  s.set_up();
  s.run(30);
  s.drive().broken_bonds.push_back({99, 3, 4, 0, 1e-9, Vec3(1, 2, 3), {0.1, 0.2, 0.3, 0.4}});
  const std::string path = path_in_temp("fibrenet_test_fields.h5");
  checkpoint::save(path, s);
  const System r = checkpoint::load(path);

  EXPECT_EQ(r.kernel_description(), s.kernel_description());
  EXPECT_TRUE(same_bits(r.scene().beads.f, s.scene().beads.f));
  EXPECT_TRUE(same_bits(r.scene().beads.t, s.scene().beads.t));
  EXPECT_EQ(r.scene().beads.inv_mass, s.scene().beads.inv_mass);
  EXPECT_EQ(r.scene().beads.chain, s.scene().beads.chain);
  EXPECT_TRUE(same_bits(r.scene().bonds.d_i, s.scene().bonds.d_i));
  EXPECT_TRUE(same_bits(r.scene().bonds.q0, s.scene().bonds.q0));
  ASSERT_EQ(r.scene().bond_types.size(), 2u);
  EXPECT_EQ(r.scene().bond_types[1].name, "glue");
  EXPECT_FALSE(r.scene().bond_types[1].fibre_bond);
  EXPECT_EQ(r.scene().bond_types[1].Fs0, kInfinity);
  EXPECT_EQ(r.scene().bond_types[1].strength_scale, 1);
  ASSERT_EQ(r.scene().materials.size(), 1u);
  EXPECT_EQ(r.scene().materials[0].name, "pulp");
  EXPECT_EQ(r.scene().materials[0].friction, 0.5);
  ASSERT_EQ(r.scene().walls.size(), 1u);
  EXPECT_EQ(r.scene().walls[0].name, "floor");
  EXPECT_TRUE(same_bits(r.scene().walls[0].shear, s.scene().walls[0].shear));
  EXPECT_EQ(r.scene().walls[0].force, s.scene().walls[0].force);
  EXPECT_EQ(r.scene().domain.hi, s.scene().domain.hi);
  EXPECT_TRUE(r.scene().domain.periodic[1] && !r.scene().domain.periodic[2]);
  EXPECT_EQ(r.contact().normal, NormalLaw::Hertz);
  EXPECT_EQ(r.contact().skin, s.contact().skin);
  EXPECT_EQ(r.integration().scheme, Scheme::VelocityVerlet);
  EXPECT_EQ(r.integration().dt, s.integration().dt);
  EXPECT_EQ(r.integration().sort_every, 50);
  EXPECT_EQ(r.scene().gravity, s.scene().gravity);
  EXPECT_EQ(r.neighbors().i, s.neighbors().i);
  EXPECT_TRUE(same_bits(r.neighbors().shear, s.neighbors().shear));
  EXPECT_TRUE(same_bits(r.neighbors().x_ref, s.neighbors().x_ref));
  EXPECT_EQ(r.neighbors().builds, s.neighbors().builds);
  EXPECT_EQ(r.scene().book.bonded_pairs, s.scene().book.bonded_pairs);
  EXPECT_EQ(r.scene().book.max_drift2, s.scene().book.max_drift2);
  EXPECT_EQ(r.scene().book.next_bond_gid, s.scene().book.next_bond_gid);
  EXPECT_EQ(r.scene().book.next_chain, s.scene().book.next_chain);
  ASSERT_EQ(r.scene().broken_bonds.size(), 1u);
  EXPECT_EQ(r.scene().broken_bonds[0].bond_gid, 99);
  EXPECT_EQ(r.scene().broken_bonds[0].midpoint, Vec3(1, 2, 3));
  EXPECT_EQ(r.scene().broken_bonds[0].ratio[3], 0.4);
}

// A field added to a checkpointed struct must be added to visit() in dem/src/io/checkpoint.cpp;
// this catches the addition (sizes on LP64 with libstdc++, as the fields are saved today). System's
// communicator and decomposition, its rank's load and a rank's part fields (ghost_beads_,
// defer_bond_failures_, whole_scene_, rcb_) belong to the run, not to the state: a checkpoint goes
// on at any rank count.
TEST(Checkpoint, SavesEveryFieldOfTheStructs) {
  const std::pair<const char*, std::pair<size_t, size_t>> sizes[] = {
      {"System", {sizeof(System), 1648}},
      {"Domain", {sizeof(Domain), 56}},
      {"Beads", {sizeof(Beads), 384}},
      {"Bonds", {sizeof(Bonds), 168}},
      {"BondType", {sizeof(BondType), 120}},
      {"Material", {sizeof(Material), 136}},
      {"PlaneWall", {sizeof(PlaneWall), 192}},
      {"MeshWall", {sizeof(MeshWall), 352}},
      {"AdhesiveType", {sizeof(AdhesiveType), 80}},
      {"AdhesiveBonds", {sizeof(AdhesiveBonds), 176}},
      {"ContactSettings", {sizeof(ContactSettings), 24}},
      {"IntegrationSettings", {sizeof(IntegrationSettings), 80}},
      {"NeighborList", {sizeof(NeighborList), 112}},
      {"Scene::Bookkeeping", {sizeof(Scene::Bookkeeping), 64}},
      {"BrokenBond", {sizeof(BrokenBond), 96}}};
  for (const auto& [name, size] : sizes)
    EXPECT_EQ(size.first, size.second)
        << name << " changed: save its new fields in checkpoint.cpp, then update this size";
}

// Beads are wrapped into the periodic box at list builds only: between builds one may be up to
// half the skin past its edge, and such a checkpoint loads; a bead a box length out is refused.
TEST(Checkpoint, BeadJustPastThePeriodicEdgeLoadsOneFarOutIsRefused) {
  const std::string path = path_in_temp("fibrenet_test_past_edge.h5");
  System s = scene(Scheme::SymplecticEuler, false);
  const double hi = s.scene().domain.hi.x(), skin = s.neighbors().skin;
  ASSERT_GT(skin, 0);
  s.drive().beads.x[4].x() = hi + 0.4 * skin;
  checkpoint::save(path, s);
  EXPECT_EQ(checkpoint::load(path).scene().beads.x[4].x(), hi + 0.4 * skin);
  s.drive().beads.x[4].x() = 2 * hi;
  checkpoint::save(path, s);
  expect_load_error(path, "lies outside the periodic box");
}

TEST(Checkpoint, TruncatedFileIsAnError) {
  const std::string path = path_in_temp("fibrenet_test_truncated.h5");
  checkpoint::save(path, scene(Scheme::SymplecticEuler, false));
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  expect_load_error(path, "");
}

TEST(Checkpoint, RandomBytesAreAnError) {
  const std::string path = path_in_temp("fibrenet_test_random.h5");
  std::mt19937 rng(1);
  std::ofstream out(path, std::ios::binary);
  for (int k = 0; k < 4096; ++k) out.put(static_cast<char>(rng()));
  out.close();
  expect_load_error(path, "not an HDF5 file");
}

TEST(Checkpoint, ForeignHdf5FileIsAnError) {
  const std::string path = path_in_temp("fibrenet_test_foreign.h5");
  OutputFile(path, "").commit();  // an HDF5 file without the checkpoint groups
  expect_load_error(path, "not a FibreNet checkpoint");
}

TEST(Checkpoint, MissingDatasetIsAnErrorNamingIt) {
  const std::string path = path_in_temp("fibrenet_test_missing.h5");
  checkpoint::save(path, scene(Scheme::SymplecticEuler, false));
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(H5Ldelete(f, "/beads/x", H5P_DEFAULT), 0);
  ASSERT_GE(H5Adelete_by_name(f, "/integration", "dt", H5P_DEFAULT), 0);
  H5Fclose(f);
  expect_load_error(path, "/beads/x");
}

TEST(Checkpoint, MissingFileIsAnError) {
  expect_load_error(path_in_temp("fibrenet_test_no_such_checkpoint.h5"), "");
}
