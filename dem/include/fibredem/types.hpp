// Basic types of libfibredem: SI units everywhere, Eigen for small vectors and quaternions.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace fibredem {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using Mat3 = Eigen::Matrix3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Every error a user can cause (case file, geometry, time step, HDF5) is reported as an Error whose
// message names the file, the key and the reason.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One value a case-file key may name (a scheme, a bonding criterion, a wall pattern, ...): its
// name as written, its meaning for docs/parameters.md, and the value it stands for. A family of
// them is one list, which both the key's declaration and the reading of it take
// (parameters.hpp: choice_key, Section::choice).
template <class V>
struct Option {
  std::string name, meaning;
  V value;
};

}  // namespace fibredem
