#include "fibredem/state/wall.hpp"
#include <cmath>

namespace fibredem {

double WallPattern::protrusion(double dx, double dy, double& hx, double& hy) const {
  hx = hy = 0;
  if (kind == Kind::None) return 0;
  // Offset to the nearest bump centre / ridge line (the pattern repeats with the pitch).
  const double ox = dx - pitch * std::nearbyint(dx / pitch);
  const double oy = kind == Kind::Bumps ? dy - pitch * std::nearbyint(dy / pitch) : 0;
  const double q = (ox * ox + oy * oy) / (radius * radius);
  if (q >= 1) return 0;
  // h = H (1 − q)², ∂h/∂x = −4 H (1 − q) ox / R².
  const double g = -4 * height * (1 - q) / (radius * radius);
  hx = g * ox;
  hy = g * oy;
  return height * (1 - q) * (1 - q);
}

}  // namespace fibredem
