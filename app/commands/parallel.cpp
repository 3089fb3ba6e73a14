#include "app/commands/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace cosmos {

void parallelFor(int count, int workers, const std::function<void(int job)>& job,
                 const std::function<void(int done, int total)>& progress) {
  std::atomic<int> next{0};
  std::mutex mutex;
  int done = 0;
  std::exception_ptr failure;
  auto work = [&] {
    for (int k = next++; k < count; k = next++) {
      try {
        job(k);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        next = count;
        return;
      }
      if (progress) {
        const std::lock_guard<std::mutex> lock(mutex);
        progress(++done, count);
      }
    }
  };
  const int threads = std::max(1, std::min(workers, count));
  {
    std::vector<std::jthread> pool;
    for (int w = 1; w < threads; ++w) pool.emplace_back(work);
    work();
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace cosmos
