// Replacements of the C allocation functions that count calls while a flag is set, forwarding to
// glibc's own implementations (under AddressSanitizer, its allocation hook instead).
#include <cerrno>
#include <cstddef>

#include "allocation_counter.hpp"

namespace cosmos::test::detail {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace cosmos::test::detail

namespace {
void count() {
  if (cosmos::test::detail::counting.load(std::memory_order_relaxed)) {
    cosmos::test::detail::allocations.fetch_add(1);
  }
}
}  // namespace

// GCC says -fsanitize=address by __SANITIZE_ADDRESS__, clang 14 only through __has_feature (with
// clang the replacements below took malloc from AddressSanitizer, which then aborted at start-up).
#if defined(__SANITIZE_ADDRESS__)
#define COSMOS_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define COSMOS_ADDRESS_SANITIZER 1
#endif
#endif

#if defined(COSMOS_ADDRESS_SANITIZER)
// Under AddressSanitizer the C allocation functions are the sanitizer's own: count through its
// allocation hook instead of replacing them.
// (GCC ships no sanitizer headers: the hook's declaration from the sanitizer interface.)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*onAllocation)(const volatile void*,
                                                                              std::size_t),
                                                         void (*onRelease)(const volatile void*));

namespace {
void onAllocation(const volatile void*, std::size_t) { count(); }
void onRelease(const volatile void*) {}
[[maybe_unused]] const int installed =
    __sanitizer_install_malloc_and_free_hooks(onAllocation, onRelease);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  count();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  count();
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : ENOMEM;
}
}
#endif
