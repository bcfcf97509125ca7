// The run folder's lock (pipelines/nightly/run_lock): a second holder waits
// until the first lets go, so two tasks never write one run at once.
#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "pipelines/nightly/run_lock.hpp"

namespace fs = std::filesystem;
using granfem::nightly::RunLock;

TEST(RunLock, ASecondHolderWaitsUntilTheFirstReleases) {
  const fs::path dir = fs::temp_directory_path() / ("granfem_run_lock_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::atomic<bool> released{false}, held{false};
  bool second_saw_release = false;
  std::thread first([&] {
    const RunLock lock(dir);
    held = true;
    // Held long enough that a lock that does not exclude would let the second
    // in meanwhile (it starts at once and needs microseconds).
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    released = true;
  });
  while (!held) std::this_thread::yield();
  std::thread second([&] {
    const RunLock lock(dir);  // separate open file description: flock excludes it
    second_saw_release = released;
  });
  first.join();
  second.join();
  EXPECT_TRUE(second_saw_release);
  EXPECT_TRUE(fs::exists(RunLock::file(dir)));
  fs::remove_all(dir);
}
