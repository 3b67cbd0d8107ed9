// Private to the insertion: runs work(w) on w = 0 .. n-1, w = 0 on the calling
// thread, so that no exception in a worker can end the process. An exception
// (std::bad_alloc when memory runs out) sets `stop` for the others, every
// thread is joined, and the first one is rethrown on the caller; a thread
// that cannot be started leaves its share to the others (work is handed out
// by the workers themselves, not per thread).
#pragma once

#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace aerondt::octomap_ingest::detail {

template <class Work>
void runWorkers(unsigned n, std::atomic<bool>& stop, Work&& work) {
  std::exception_ptr first;
  std::mutex first_mutex;
  auto guarded = [&](unsigned w) {
    try {
      work(w);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(first_mutex);
      if (!first) first = std::current_exception();
      stop.store(true);
    }
  };
  std::vector<std::thread> pool;
  if (n > 1) pool.reserve(n - 1);  // may throw: no thread runs yet
  for (unsigned w = 1; w < n; ++w) {
    try {
      pool.emplace_back(guarded, w);
    } catch (const std::system_error&) {
      break;  // no more threads: the started ones and this one do the rest
    }
  }
  guarded(0);
  for (auto& t : pool) t.join();
  if (first) std::rethrow_exception(first);
}

}  // namespace aerondt::octomap_ingest::detail
