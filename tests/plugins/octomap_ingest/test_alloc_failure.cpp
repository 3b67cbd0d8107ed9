// Memory running out on a worker thread of the insertion (issue 14: with 2
// threads the process ended in "terminate called without an active
// exception", fast_insertion.cpp and tree_writer.hpp): the failure reaches the
// caller as std::bad_alloc, and load() reports it as a status. Allocation
// failure is injected by this binary's replacement of operator new, armed
// only inside a test and only for threads other than the test's own.
// GCC sees the free() of the replaced operator delete inlined into standard
// containers and warns on offsets it cannot prove; a false positive here.
#pragma GCC diagnostic ignored "-Wfree-nonheap-object"

#include "fast_insertion.hpp"
#include "octomap_ingest.hpp"
#include "parallel.hpp"
#include "synthetic_scan.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <thread>

namespace {

std::atomic<bool> g_fail_off_thread{false};
std::atomic<long> g_off_thread_budget{0};  // allocations allowed off thread before failing
thread_local bool t_test_thread = false;

void* allocate(std::size_t n) {
  if (g_fail_off_thread.load(std::memory_order_relaxed) && !t_test_thread &&
      g_off_thread_budget.fetch_sub(1, std::memory_order_relaxed) <= 0) {
    throw std::bad_alloc();
  }
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}

/// Arms the failure for the scope: worker threads fail after `budget` allocations.
class FailOffThread {
 public:
  explicit FailOffThread(long budget) {
    t_test_thread = true;
    g_off_thread_budget = budget;
    g_fail_off_thread = true;
  }
  ~FailOffThread() { g_fail_off_thread = false; }
  FailOffThread(const FailOffThread&) = delete;
  FailOffThread& operator=(const FailOffThread&) = delete;
};

}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace aerondt::octomap_ingest {
namespace {

TEST(AllocFailure, WorkerExceptionIsRethrownOnTheCallerAfterEveryJoin) {
  std::atomic<bool> stop{false};
  std::atomic<int> finished{0};
  EXPECT_THROW(detail::runWorkers(4, stop,
                                  [&](unsigned w) {
                                    if (w == 2) throw std::bad_alloc();
                                    while (w != 0 && !stop.load()) std::this_thread::yield();
                                    ++finished;
                                  }),
               std::bad_alloc);
  EXPECT_TRUE(stop.load());
  EXPECT_EQ(finished.load(), 3);  // the others ran to their end and were joined
}

TEST(AllocFailure, InsertionReportsWorkerOutOfMemory) {
  // 200k points from one origin: two ray-casting workers; the second one's
  // first allocations (its BlockMap pages) fail.
  const PointCloud scan = test::syntheticRoomScan(200000, 1, 3);
  for (const long budget : {0L, 50L, 2000L}) {
    for (const auto mode : {RayMode::Exact, RayMode::Discrete}) {
      octomap::OcTree tree(0.05);
      InsertionOptions o;
      o.threads = 2;
      o.mode = mode;
      const FailOffThread armed(budget);
      EXPECT_THROW((void)insertCloud(tree, scan, o), std::bad_alloc) << budget;
    }
  }
}

TEST(AllocFailure, LoadReturnsAStatusInsteadOfTerminating) {
  const PointCloud scan = test::syntheticRoomScan(200000, 1, 3);
  IngestConfig c;
  c.resolution_m = 0.05;
  c.threads = 2;
  OctomapIngest src(c);
  // The load itself, with the cloud given as a file, is what `aerondt map` runs.
  const std::string f = ::testing::TempDir() + "/alloc_failure_scan.pcd";
  {
    std::FILE* out = std::fopen(f.c_str(), "wb");
    ASSERT_NE(out, nullptr);
    std::fprintf(out,
                 "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH %zu\n"
                 "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %zu\nDATA binary\n",
                 scan.size(), scan.size());
    for (const auto& p : scan.points) std::fwrite(p.data(), sizeof(float), 3, out);
    std::fclose(out);
  }
  MapLoadResult r;
  {
    const FailOffThread armed(10);
    r = src.load(f, Deadline::in(60), {});
  }
  std::remove(f.c_str());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status.reason().find("out of memory"), std::string::npos) << r.status;
  EXPECT_EQ(r.map, nullptr);
}

}  // namespace
}  // namespace aerondt::octomap_ingest
