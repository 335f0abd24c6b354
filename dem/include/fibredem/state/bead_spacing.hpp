// The one test that consecutive beads of a fibre touch, as a case file, a furnish and
// System::add_fibre apply it.
#pragma once

namespace fibredem {

// A spacing may exceed 2a by this share: round-off of positions written in decimal or resampled
// along a polyline, far below any spacing that would open a gap worth a contact.
inline constexpr double kBeadSpacingTolerance = 1e-9;

// True when beads of radius a this far apart (centre to centre) touch: 0 < spacing ≤ 2a.
inline bool within_bead_spacing(double spacing, double radius) {
  return spacing > 0 && spacing <= 2 * radius * (1 + kBeadSpacingTolerance);
}

}  // namespace fibredem
