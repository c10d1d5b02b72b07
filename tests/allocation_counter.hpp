#pragma once
// Counting heap allocations: the global operator new replaced by one that counts, and Eigen's own
// storage, which it mallocs past operator new: with EIGEN_RUNTIME_NO_MALLOC Eigen checks each of its
// heap allocations against a flag through eigen_assert, defined here to count the ones the flag
// forbids (and to abort on any other failed assertion). Include it in one translation unit of a test
// binary only (it defines the replacements), before anything that includes Eigen.
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#ifdef EIGEN_WORLD_VERSION
#error "allocation_counter.hpp must be included before Eigen"
#endif
#define EIGEN_RUNTIME_NO_MALLOC
namespace modalkin::test {
inline std::atomic<long> eigen_allocations{0};
inline void eigen_check(bool ok, const char* what) {
  if (ok) return;
  if (std::strstr(what, "heap allocation is forbidden") != nullptr) {
    eigen_allocations.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  std::fprintf(stderr, "Eigen assertion failed: %s\n", what);
  std::abort();
}
}  // namespace modalkin::test
#define eigen_assert(x) ::modalkin::test::eigen_check(static_cast<bool>(x), #x)
#include <Eigen/Core>

namespace {
std::atomic<long> allocations{0};
}  // namespace

// These replacements allocate with malloc, so free is the matching release; GCC 12 at -O1 sees the
// replaced operator new inlined next to a std::free and warns (-Wmismatched-new-delete) regardless.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, std::align_val_t align) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return operator new(size, align); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace modalkin::test {

// How many times f allocated, by operator new or by Eigen.
template <class F>
long count_allocations(F&& f) {
  const long before = allocations.load() + eigen_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  f();
  Eigen::internal::set_is_malloc_allowed(true);
  return allocations.load() + eigen_allocations.load() - before;
}

}  // namespace modalkin::test
