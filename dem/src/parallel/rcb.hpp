// Zoltan's recursive coordinate bisection (RCB) of points in x and y over the ranks of a
// communicator: each rank offers its points, every rank gets every rank's box (Zoltan_RCB_Box).
#pragma once
#include "fibredem/parallel/communicator.hpp"
#include "regions.hpp"

namespace fibredem::parallel {

// The boxes that cut `points` (each rank's, together) into equal shares, one per rank, in the
// frame of `frame` (its box and periodic sides: there the boxes end at the box, elsewhere they
// reach to infinity). With `weights` (one per point) the shares are of their sums.
Regions rcb(const Communicator& comm, const std::vector<Vec3>& points, const Regions& frame,
            const std::vector<double>* weights = nullptr);

}  // namespace fibredem::parallel
