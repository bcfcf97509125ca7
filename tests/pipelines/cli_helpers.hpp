// Helpers of the CLI tests: run build/granfem as a subprocess, write configs
// into a fresh temporary folder, read report.json.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace granfem_test {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string err;  // stderr and stdout together
};

inline std::string granfem_exe() { return std::string(GRANFEM_BINARY_DIR) + "/granfem"; }

// Runs `granfem ARGS` (ARGS already shell-quoted where needed).
inline Result granfem(const std::string& args, const fs::path& log) {
  const std::string cmd = granfem_exe() + " " + args + " > " + log.string() + " 2>&1";
  const int st = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

struct TempDir {
  fs::path path;
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path = fs::temp_directory_path() /
           ("granfem_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    if (!::testing::Test::HasFailure()) fs::remove_all(path);  // kept for inspection on failure
  }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = path / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }
};

inline nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The tiny test scene with `overlay` merged in (JSON text of an object).
inline std::string tiny_with(const std::string& overlay) {
  std::ifstream in(std::string(GRANFEM_TEST_DATA_DIR) + "/pipelines/tiny.json");
  nlohmann::json base = nlohmann::json::parse(in);
  base.merge_patch(nlohmann::json::parse(overlay));
  return base.dump(2);
}

// Runs granfem with args as a child process and sends it sig as soon as a
// checkpoint (*.ckpt) whose name sorts after `after` is in folder watch
// (within 60 s). [out] sent: whether it was. Returns the child's wait status.
inline int signal_at_checkpoint(const std::vector<std::string>& args, const std::filesystem::path& watch,
                                const std::string& after, int sig, bool& sent) {
  namespace fs = std::filesystem;
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string exe = granfem_exe();
    std::vector<char*> argv{const_cast<char*>(exe.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  sent = false;
  while (!sent && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    std::error_code ec;
    if (fs::is_directory(watch, ec))
      for (const auto& e : fs::directory_iterator(watch, ec))
        sent |= e.path().extension() == ".ckpt" && e.path().filename().string() > after;
  }
  if (sent) ::kill(pid, sig);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

}  // namespace granfem_test
