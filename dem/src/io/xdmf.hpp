// XDMF 3 index of the snapshots of an output file, so ParaView shows fibres as polylines.
#pragma once
#include <string>
#include <vector>

namespace fibredem::xdmf {

struct Snapshot {
  std::string name;  // e.g. 000003
  std::string file;  // its HDF5 file, relative to the XDMF file (datasets at the root)
  double time;
  size_t beads, bonds;
};

// (Re)writes `xdmf_path` as a temporal collection, one grid per snapshot: Polyline topology over
// the bonds, Geometry XYZ from position, node attributes radius, fibre and velocity. A snapshot
// without bonds is shown as points (Polyvertex over its /vertices).
void write(const std::string& xdmf_path, const std::vector<Snapshot>& snapshots);

}  // namespace fibredem::xdmf
