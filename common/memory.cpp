#include "memory.hpp"

#include <unistd.h>

namespace sph {

double memory_budget_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page_size <= 0) return 4.0 * (1 << 30);  // unknown: assume a small machine
  return 0.5 * static_cast<double>(pages) * static_cast<double>(page_size);
}

}  // namespace sph
