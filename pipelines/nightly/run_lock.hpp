// An exclusive lock on a run folder, held while a run writes it: flock(2) on
// "<run folder>/.granfem.lock". Two array tasks, or two nightlies sharing an
// output folder, never write the same run at once; the second waits, then
// finds the first's results current in the cache. flock is honoured across
// nodes on NFS (Linux emulates it with byte-range locks) and on Lustre/GPFS
// mounted with locking on. The lock goes with the process (also when it is
// killed), so a crashed task never leaves a stale lock.
#pragma once
#include <filesystem>

namespace granfem::nightly {

class RunLock {
 public:
  // Blocks until the lock is held. Creates the folder. Throws granfem::Error
  // naming the lock file when it cannot be opened or locked.
  explicit RunLock(const std::filesystem::path& run_dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

  static std::filesystem::path file(const std::filesystem::path& run_dir) { return run_dir / ".granfem.lock"; }

 private:
  int fd_ = -1;
};

}  // namespace granfem::nightly
