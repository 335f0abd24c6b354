// Quantities with units in case files (dem/include/fibredem/keys/units.hpp).
#include "fibredem/types.hpp"
#include "fibredem/keys/units.hpp"
#include <gtest/gtest.h>

using namespace fibredem;

namespace {

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

void expect_quantity(const char* text, double value, const Dimension& d) {
  const Quantity q = parse_quantity(text);
  if (std::isinf(value))
    EXPECT_EQ(q.value, value) << text;
  else
    EXPECT_NEAR(q.value, value, 1e-12 * std::fabs(value)) << text;
  EXPECT_TRUE(q.dimension == d) << text << " is " << describe(q.dimension);
}

std::string error_of(const char* text) {
  try {
    parse_quantity(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Units, ValuesOfTheCaseFileExamples) {
  expect_quantity("30 GPa", 30e9, dim::pressure);
  expect_quantity("2 mm", 2e-3, dim::length);
  expect_quantity("10 um", 10e-6, dim::length);
  expect_quantity("10 µm", 10e-6, dim::length);
  expect_quantity("1.5e-3 s", 1.5e-3, dim::time);
  expect_quantity("2500 kg/m^3", 2500, dim::density);
  expect_quantity("20 g/m^2", 0.02, dim::areal_density);
  expect_quantity("9.81 m/s^2", 9.81, dim::acceleration);
  expect_quantity("-9.81 m/s^2", -9.81, dim::acceleration);
  expect_quantity("2000 m/min", 2000.0 / 60, dim::velocity);
  expect_quantity("1e-6 N m", 1e-6, dim::moment);
  expect_quantity("90 deg", kPi / 2, dim::angle);
}

TEST(Units, GeneralExpressions) {
  expect_quantity("1 kN*m", 1e3, dim::moment);
  expect_quantity("3 kg m s^-2", 3, dim::force);
  expect_quantity("10 1/s", 10, dim::rate);
  expect_quantity("10 s^-1", 10, dim::rate);
  expect_quantity("5 cm", 0.05, dim::length);
  expect_quantity("2 ms", 2e-3, dim::time);
  expect_quantity("4 nN", 4e-9, dim::force);
  expect_quantity("1 MPa", 1e6, dim::pressure);
  expect_quantity("7 N/m", 7, dim::stiffness);
  expect_quantity("2mm", 2e-3, dim::length);
  expect_quantity("50 %", 0.5, dim::none);
  expect_quantity("0.25", 0.25, dim::none);
  expect_quantity("inf N", kInfinity, dim::force);
  EXPECT_EQ(parse_quantity("1 mPa s").dimension, (Dimension{{1, -1, -1, 0}}));
}

TEST(Units, BadNumbersAndUnitsAreNamed) {
  EXPECT_TRUE(contains(error_of("3..2 mm"), "bad number \"3..2\""));
  EXPECT_TRUE(contains(error_of("mm"), "does not start with a number"));
  EXPECT_TRUE(contains(error_of("3 furlongs"), "unknown unit \"furlongs\" in \"3 furlongs\""));
  EXPECT_TRUE(contains(error_of("3 kmin"), "unknown unit \"kmin\""));  // min takes no prefix
  EXPECT_TRUE(contains(error_of("2 m/s/s"), "more than one '/'"));
  EXPECT_TRUE(contains(error_of("2 m^x"), "bad exponent"));
}

TEST(Units, DimensionsAreDescribed) {
  EXPECT_EQ(describe(dim::length), "a length (m)");
  EXPECT_EQ(describe(dim::pressure, false), "a pressure");
  EXPECT_EQ(describe(dim::none), "dimensionless");
  EXPECT_EQ(si_unit(dim::density), "kg/m^3");
  EXPECT_EQ(si_unit(Dimension{{1, -1, -1, 0}}), "Pa s");
  EXPECT_EQ(si_unit(Dimension{{1, 0, -3, 0}}), "kg s^-3");
  EXPECT_EQ(describe(Dimension{{1, 0, -3, 0}}), "a quantity in kg s^-3");
  EXPECT_EQ(format_quantity(30e9, dim::pressure), "30 GPa");
  EXPECT_EQ(format_quantity(2.5e-6, dim::time), "2.5 µs");
  EXPECT_EQ(format_quantity(1500, dim::density), "1500 kg/m^3");
  // What format_quantity writes parses back to the same value.
  const Quantity q = parse_quantity(format_quantity(1.2345e-7, dim::moment));
  EXPECT_NEAR(q.value, 1.2345e-7, 1e-15);
  EXPECT_TRUE(q.dimension == dim::moment);
}
