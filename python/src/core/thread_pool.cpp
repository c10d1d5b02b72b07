#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

#include "arm/arm_object.hpp"

namespace modalkin::python {

Workers* thread_pool(int threads) {
  if (threads < 0 || threads > 1024) {
    throw std::invalid_argument("modalkin: threads = " + std::to_string(threads) +
                                ": expected 0 (one per hardware thread), 1 (this thread) or more, up to 1024");
  }
  unsigned count = threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : static_cast<unsigned>(threads);
  if (count == 1) return nullptr;
  static std::mutex guard;
  static auto* pools = new std::map<unsigned, std::unique_ptr<Workers>>();  // never destroyed: threads
  std::lock_guard<std::mutex> lock(guard);  // are left to the process's end, not to static destruction
  std::unique_ptr<Workers>& pool = (*pools)[count];
  if (!pool) pool = std::make_unique<Workers>(count);
  return pool.get();
}

}  // namespace modalkin::python
