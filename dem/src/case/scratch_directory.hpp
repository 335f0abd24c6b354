// A private directory in the system's temporary directory, removed with everything in it when the
// object goes; for the files a process writes that nobody reads (a rank > 0 of an MPI run), with a
// stream that discards its log lines. Named empty: nothing is made.
#pragma once
#include <cstdio>
#include <filesystem>
#include <string>

namespace fibredem {

class ScratchDirectory {
 public:
  explicit ScratchDirectory(const std::string& name);
  ~ScratchDirectory();
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::FILE* null_stream() const { return null_; }

 private:
  std::filesystem::path path_;
  std::FILE* null_ = nullptr;
};

}  // namespace fibredem
