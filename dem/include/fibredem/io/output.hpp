// HDF5 results of a run (layout in docs/output.md): the resolved parameters, time series of
// energies by mode and wall forces, the broken-bond log, curves, and links to the snapshots
// (beads, bonds, contacts), each a file of its own in <stem>.snapshots/, with an XDMF file
// beside it (same stem, .xdmf) so ParaView shows fibres as polylines.
// Every write reaches the disk whole (h5::File::commit: written beside, synced, renamed), so the
// file on disk is always complete and readable, whatever stops the run. Every HDF5 or disk
// failure is an Error naming the file and what failed.
#pragma once
#include "fibredem/io/curve.hpp"
#include "fibredem/integrate/system.hpp"
#include <memory>

namespace fibredem {

class OutputFile {
 public:
  // Creates `path` anew (removing its earlier XDMF file and snapshots); `resolved_parameters` is
  // the case as it was understood (TOML).
  OutputFile(const std::string& path, const std::string& resolved_parameters);
  // Continues `path` from the state `s` of a partial checkpoint of its stage: the rows,
  // snapshots and broken-bond entries written after that state are dropped.
  struct Continue {};
  OutputFile(const std::string& path, const System& s, Continue);
  // Writes nothing and computes nothing (an MPI rank > 0: rank 0 writes the run's files).
  struct Discard {};
  explicit OutputFile(Discard);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write_snapshot(const System& s);  // <stem>.snapshots/NNNNNN.h5, linked, and the .xdmf
  // One row (time, energies by mode, wall forces, bonds) and the log entries not yet written;
  // a value that is not finite is an Error and writes nothing.
  void append_timeseries(System& s);
  // Appends the log entries not yet written (none when the log is shorter than what was written:
  // a test that put its specimen back) and commits the file synced (a stage's end).
  void write_broken_bonds(const System& s);
  void write_curve(const Curve& c, const std::string& group = "curve");  // (re)writes /group
  // /structure: basis weight, thickness, density, contacts and bonds per fibre, orientation
  // tensor (network_report.hpp), written by the forming stages.
  void write_structure(const System& s);
  void commit();  // writes the file as it is now (each write above does)
  const std::string& path() const { return path_; }
  bool writes() const { return impl_ != nullptr; }  // false: Discard

 private:
  void append_broken_bonds(const System& s);  // in memory, until the next commit
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

// Complete restartable state: restoring it and running on gives the same bits as running on.
// Force hooks (std::function) are not saved: the caller adds them again after load().
namespace checkpoint {
// What a checkpoint records beside the state: the case that determined it, and for a checkpoint
// taken inside a stage (<stage>.partial.checkpoint.h5) how far that stage had gone.
struct Provenance {
  std::string case_toml;   // the resolved scene and the stages up to the one that wrote it
  std::string stage;       // the stage it was taken in; empty at a stage's end
  double stage_start = 0;  // [s] when that stage started
  int64_t steps_done = 0;  // the stage's steps before it
  std::vector<std::pair<std::string, double>> stage_values;  // the stage's own saved values
  std::vector<std::pair<std::string, std::vector<double>>> stage_arrays;  // and saved arrays
};
// s must be set up. Written in memory and committed whole (h5::File::commit).
void save(const std::string& path, const System& s, const Provenance& provenance = {});
// Restores a system saved by save() and calls resume(); the result is ready to step (set_up()
// would rebuild the neighbour list, and the run would no longer equal the uninterrupted one).
// A missing, truncated or foreign file, a missing or inconsistent item, or a value that cannot be
// (not finite, outside the periodic box, a bond of a bead with itself) is an Error naming the
// file and the item. `provenance`, if given, receives what the file records beside the state.
System load(const std::string& path, Provenance* provenance = nullptr);
}  // namespace checkpoint

}  // namespace fibredem
