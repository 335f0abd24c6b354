// `fibrenet run CASE_DIR` for an OpenFOAM case (a directory with constant/couplingProperties):
// meshes it (blockMesh, once), decomposes it for a parallel run, and runs fibreFoam, each with its
// log in CASE_DIR/log.<application> (docs/coupling.md, "Running").
#pragma once
#include <string>

namespace fibredem {

bool is_openfoam_case(const std::string& path);
// Throws Error naming the step that failed, its exit status and the end of its log.
void run_openfoam_case(const std::string& dir, int processes);

}  // namespace fibredem
