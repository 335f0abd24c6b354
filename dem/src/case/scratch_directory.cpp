#include "case/scratch_directory.hpp"
#include "fibredem/types.hpp"
#include <cstdlib>
#include <fmt/format.h>

namespace fibredem {

ScratchDirectory::ScratchDirectory(const std::string& name) {
  if (name.empty()) return;
  std::string pattern = (std::filesystem::temp_directory_path() / (name + "-XXXXXX")).string();
  if (!mkdtemp(pattern.data()))
    throw Error(fmt::format("cannot create a scratch directory {}", pattern));
  path_ = pattern;
  null_ = std::fopen("/dev/null", "w");
  if (!null_) throw Error("cannot open /dev/null");
}

ScratchDirectory::~ScratchDirectory() {
  if (null_) std::fclose(null_);
  std::error_code ignored;
  if (!path_.empty()) std::filesystem::remove_all(path_, ignored);
}

}  // namespace fibredem
