// The processes of a distributed run: an MPI communicator, or this process alone (no MPI). The
// only place the DEM library calls MPI (dem/src/parallel/communicator.cpp).
#pragma once
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace fibredem::parallel {

class Communicator {
 public:
  Communicator() = default;  // this process alone
  // MPI_COMM_WORLD when MPI is initialised (init_mpi), else this process alone.
  static Communicator world();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }
  int handle() const { return handle_; }  // MPI_Comm_c2f of the communicator (for Zoltan)

  // In place over the ranks: the largest / the sum of each value.
  void max(double* values, int n) const;
  void sum(double* values, int n) const;
  // Every rank's bytes, concatenated in rank order (what each sent: *counts, if given).
  std::vector<char> all_gather(const std::vector<char>& mine,
                               std::vector<size_t>* counts = nullptr) const;
  // sends[r] goes to rank r; returns what each rank sent to this one.
  std::vector<std::vector<char>> all_to_all(const std::vector<std::vector<char>>& sends) const;
  // Point to point: send[k] to rank to[k], recv[k] (sized by the caller) from rank from[k].
  void exchange(const std::vector<int>& to, const std::vector<std::vector<double>>& send,
                const std::vector<int>& from, std::vector<std::vector<double>>& recv) const;
  // The message of the lowest rank that has one (empty on every rank if none has).
  std::string first_message(const std::string& mine) const;
  // Ends every rank of the run with this exit status (MPI_Abort; alone: exit).
  [[noreturn]] void abort(int code) const;

 private:
  int handle_ = 0;  // MPI_Comm_c2f of the communicator
  int rank_ = 0, size_ = 1;
};

// Initialises MPI when this process was started by an MPI launcher (mpirun sets
// OMPI_COMM_WORLD_SIZE or PMI_SIZE), so a plain start needs no MPI; MPI ends at exit.
void init_mpi(int& argc, char**& argv);

// Byte packing of trivially copyable values (the messages between ranks).
template <class T>
void pack(std::vector<char>& bytes, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  const size_t at = bytes.size();
  bytes.resize(at + sizeof(T));
  std::memcpy(bytes.data() + at, &value, sizeof(T));
}
template <class T>
T unpack(const char*& at) {
  static_assert(std::is_trivially_copyable_v<T>);
  T value;
  std::memcpy(&value, at, sizeof(T));
  at += sizeof(T);
  return value;
}

}  // namespace fibredem::parallel
