// Damaged checkpoints (docs/stability.md, "Corrupted HDF5 files"): a checkpoint
// truncated or with one bit flipped, at many offsets, either loads into a
// consistent System or is an Error naming the file; never a crash or another
// exception. (test_checkpoint.cpp checks the messages of a half file, random
// bytes, a foreign file and a missing dataset.)
#include "fibredem/case/case_file.hpp"
#include "fibredem/io/output.hpp"
#include <cmath>
#include <cstdio>
#include <cstring>
#include <hdf5/serial/hdf5.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>

using namespace fibredem;
namespace fs = std::filesystem;

namespace {

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

struct Outcome {
  int loaded = 0, refused = 0;
};

// Loads `path`: a System whose arrays agree with its bead and bond counts, or
// an Error naming the file. Any other exception escapes and fails the test.
void load_or_refuse(const std::string& path, Outcome& o) {
  try {
    const System s = checkpoint::load(path);
    EXPECT_EQ(s.scene().beads.x.size(), s.scene().beads.mass.size());
    EXPECT_EQ(s.scene().bonds.i.size(), s.scene().bonds.length0.size());
    ++o.loaded;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    ++o.refused;
  }
}

// The cantilever case (bonds, kinematic beads, orientations) 20 steps in.
std::string saved_checkpoint(const std::string& path) {
  Case c = read_case(std::string(FIBRENET_SOURCE_DIR) + "/cases/cantilever/case.toml");
  c.set_up();
  c.system.run(20);
  checkpoint::save(path, c.system);
  return bytes_of(path);
}

}  // namespace

TEST(CheckpointCorruption, TruncatedAtManyOffsets) {
  const std::string path = (fs::temp_directory_path() / "fibrenet_test_cut.h5").string();
  const std::string good = saved_checkpoint(path);
  Outcome o;
  const size_t stride = std::max<size_t>(1, good.size() / 150);
  for (size_t n = 0; n < good.size(); n += (n < 512 ? 7 : stride)) {
    SCOPED_TRACE(n);
    write_bytes(path, good.substr(0, n));
    load_or_refuse(path, o);
  }
  std::printf("%zu-byte checkpoint truncated at %d offsets: all refused\n", good.size(), o.refused);
  EXPECT_EQ(o.loaded, 0) << "a truncated checkpoint loaded";
}

TEST(CheckpointCorruption, OneBitFlippedAtManyOffsets) {
  const std::string path = (fs::temp_directory_path() / "fibrenet_test_flip.h5").string();
  const std::string good = saved_checkpoint(path);
  Outcome o;
  // Every 3rd byte of the superblock and root object header, then ~400 offsets
  // spread over the rest (metadata, whose checksums HDF5 checks, and raw data,
  // which may load with a wrong value).
  const size_t stride = std::max<size_t>(1, good.size() / 400);
  int bit = 0;
  for (size_t n = 0; n < good.size(); n += (n < 1024 ? 3 : stride)) {
    SCOPED_TRACE(n);
    std::string bad = good;
    bad[n] = static_cast<char>(bad[n] ^ (1 << (bit++ % 8)));
    write_bytes(path, bad);
    load_or_refuse(path, o);
  }
  std::printf(
      "%zu-byte checkpoint, one bit flipped at %d offsets: %d loaded, "
      "%d refused\n",
      good.size(), o.loaded + o.refused, o.loaded, o.refused);
  EXPECT_GT(o.refused, 0);
  write_bytes(path, good);  // and the undamaged file still loads
  Outcome intact;
  load_or_refuse(path, intact);
  EXPECT_EQ(intact.loaded, 1);
}

// One flipped exponent bit in a position (raw data: no HDF5 checksum) moves a bead some 1e300 m:
// refused on load as a damaged value, never loaded to put inf into the output.
TEST(CheckpointCorruption, FlippedExponentBitInAPositionIsRefused) {
  const std::string path = (fs::temp_directory_path() / "fibrenet_test_exponent.h5").string();
  saved_checkpoint(path);
  {
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t d = H5Dopen2(f, "/beads/x", H5P_DEFAULT);
    ASSERT_GE(d, 0);
    std::vector<double> x(51 * 3);
    ASSERT_GE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, x.data()), 0);
    uint64_t bits;
    std::memcpy(&bits, &x[3 * 25], sizeof bits);
    bits ^= uint64_t{1} << 62;  // the top exponent bit of bead 25's x
    std::memcpy(&x[3 * 25], &bits, sizeof bits);
    ASSERT_GT(std::fabs(x[3 * 25]), 1e300);
    ASSERT_GE(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, x.data()), 0);
    H5Dclose(d);
    H5Fclose(f);
  }
  try {
    checkpoint::load(path);
    FAIL() << "the damaged checkpoint loaded";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("damaged checkpoint"), std::string::npos) << what;
    EXPECT_NE(what.find("bond row"), std::string::npos) << what;
  }
}
