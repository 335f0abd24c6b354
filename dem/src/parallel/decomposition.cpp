#include "fibredem/parallel/decomposition.hpp"
#include <fmt/format.h>

namespace fibredem {

std::string Decomposition::conflict(int ranks) const {
  if (bricks_x > 0 && bricks_y > 0 && bricks_x * bricks_y != ranks)
    return fmt::format(
        "parallel.bricks_x × parallel.bricks_y = {} × {} bricks is not the {} ranks of this run",
        bricks_x, bricks_y, ranks);
  for (const auto& [key, n] : {std::pair{"bricks_x", bricks_x}, std::pair{"bricks_y", bricks_y}})
    if (n > 0 && ranks % n != 0)
      return fmt::format("parallel.{} = {} does not divide the {} ranks of this run", key, n,
                         ranks);
  return "";
}

}  // namespace fibredem
