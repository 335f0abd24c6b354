// The figures of a stress–strain curve of the tensile stage (thesis §6, Figures 9, 12): the
// modulus from the initial slope, the strength and the strain at failure with its elastic and
// inelastic parts. The tensile stage writes them to its /curve; postprocess/ reads them there.
#pragma once
#include <string>
#include <vector>

namespace fibredem {

struct TensileFit {
  double modulus = 0;            // E [Pa]: slope of the least-squares line σ_0 + E ε
  double intercept = 0;          // σ_0 [Pa]: the line's stress at zero strain
  double fit_strain = 0;         // the strain of the last point of the fit window
  double strength = 0;           // σ_c [Pa]: the peak stress
  double strain_at_failure = 0;  // ε_c: the strain at the peak stress
  double elastic_strain = 0;     // (σ_c − σ_0) / E: a residual stress σ_0 is no strain
  double inelastic_strain = 0;   // ε_c − (σ_c − σ_0) / E (bond breakage)
  // Empty when the curve measures the figures above; else why it does not (the peak at the first
  // point, fewer than 3 points up to the peak, no positive stress or slope), and they are 0.
  std::string unmeasured;
};

// The fit window is the points from the start up to a quarter of ε_c, at least 3, none past the
// peak. `strain` and `stress` are the curve's columns (equal lengths, strain increasing).
TensileFit fit_tensile(const std::vector<double>& strain, const std::vector<double>& stress);

}  // namespace fibredem
