#include "rcb.hpp"
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <fmt/format.h>
#include <mpi.h>
#include <zoltan.h>

namespace fibredem::parallel {

namespace {

struct Points {
  const std::vector<Vec3>* x;
  const std::vector<double>* weights;
  int rank, ranks;
};

int count(void* data, int* ierr) {
  *ierr = ZOLTAN_OK;
  return static_cast<int>(static_cast<Points*>(data)->x->size());
}

void ids(void* data, int, int, ZOLTAN_ID_PTR global, ZOLTAN_ID_PTR local, int, float* weight,
         int* ierr) {
  const Points& p = *static_cast<Points*>(data);
  for (size_t k = 0; k < p.x->size(); ++k) {
    global[k] = static_cast<ZOLTAN_ID_TYPE>(k * p.ranks + p.rank);
    local[k] = static_cast<ZOLTAN_ID_TYPE>(k);
    if (p.weights) weight[k] = static_cast<float>((*p.weights)[k]);
  }
  *ierr = ZOLTAN_OK;
}

int dimensions(void*, int* ierr) {
  *ierr = ZOLTAN_OK;
  return 2;
}

void coordinates(void* data, int, int, int n, ZOLTAN_ID_PTR, ZOLTAN_ID_PTR local, int, double* xy,
                 int* ierr) {
  const Points& p = *static_cast<Points*>(data);
  for (int k = 0; k < n; ++k) {
    xy[2 * k] = (*p.x)[local[k]].x();
    xy[2 * k + 1] = (*p.x)[local[k]].y();
  }
  *ierr = ZOLTAN_OK;
}

void check(int code, const char* call) {
  if (code != ZOLTAN_OK && code != ZOLTAN_WARN)
    throw Error(fmt::format("Zoltan: {} failed (code {})", call, code));
}

}  // namespace

Regions rcb(const Communicator& comm, const std::vector<Vec3>& points, const Regions& frame,
            const std::vector<double>* weights) {
  static const bool initialised = [] {
    float version = 0;
    check(Zoltan_Initialize(0, nullptr, &version), "Zoltan_Initialize");
    return true;
  }();
  (void)initialised;
  Zoltan_Struct* zz = Zoltan_Create(MPI_Comm_f2c(comm.handle()));
  if (!zz) throw Error("Zoltan: Zoltan_Create failed");
  Points data{&points, weights, comm.rank(), comm.size()};
  const char* params[][2] = {{"LB_METHOD", "RCB"},     {"KEEP_CUTS", "1"},
                             {"RETURN_LISTS", "NONE"}, {"NUM_GID_ENTRIES", "1"},
                             {"NUM_LID_ENTRIES", "1"}, {"OBJ_WEIGHT_DIM", weights ? "1" : "0"},
                             {"DEBUG_LEVEL", "0"},     {"RCB_OUTPUT_LEVEL", "0"}};
  for (const auto& [key, value] : params) check(Zoltan_Set_Param(zz, key, value), key);
  Zoltan_Set_Num_Obj_Fn(zz, count, &data);
  Zoltan_Set_Obj_List_Fn(zz, ids, &data);
  Zoltan_Set_Num_Geom_Fn(zz, dimensions, &data);
  Zoltan_Set_Geom_Multi_Fn(zz, coordinates, &data);
  int changes = 0, gids = 0, lids = 0, imports = 0, exports = 0;
  ZOLTAN_ID_PTR import_g = nullptr, import_l = nullptr, export_g = nullptr, export_l = nullptr;
  int *import_p = nullptr, *import_part = nullptr, *export_p = nullptr, *export_part = nullptr;
  check(Zoltan_LB_Partition(zz, &changes, &gids, &lids, &imports, &import_g, &import_l, &import_p,
                            &import_part, &exports, &export_g, &export_l, &export_p, &export_part),
        "Zoltan_LB_Partition");
  Zoltan_LB_Free_Part(&import_g, &import_l, &import_p, &import_part);
  Zoltan_LB_Free_Part(&export_g, &export_l, &export_p, &export_part);
  Regions out = frame;
  out.box.assign(comm.size(), {0, 0, 0, 0});
  for (int r = 0; r < comm.size(); ++r) {
    int ndim = 0;
    double lo[3], hi[3];
    check(Zoltan_RCB_Box(zz, r, &ndim, &lo[0], &lo[1], &lo[2], &hi[0], &hi[1], &hi[2]),
          "Zoltan_RCB_Box");
    for (int k = 0; k < 2; ++k) {
      // Zoltan's outer sides are ±DBL_MAX: the box's own sides where it is periodic.
      const bool outer_lo = lo[k]<frame.lo[k], outer_hi = hi[k]> frame.hi[k];
      out.box[r][2 * k] = outer_lo ? (frame.periodic[k] ? frame.lo[k] : -kInfinity) : lo[k];
      out.box[r][2 * k + 1] = outer_hi ? (frame.periodic[k] ? frame.hi[k] : kInfinity) : hi[k];
    }
  }
  Zoltan_Destroy(&zz);
  out.index();
  return out;
}

}  // namespace fibredem::parallel
