// Scratch files of the batch tests: one directory per test process under the system's temp
// directory, removed after the last test of the binary.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ersa::batch::testing {

inline std::filesystem::path scratch_root() {
  return std::filesystem::temp_directory_path() / ("ersa_batch_test_" + std::to_string(getpid()));
}

// An empty directory `name` in this process's scratch root.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const std::filesystem::path d = scratch_root() / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// Removes the scratch root after the last test (registered once by batch_support.cpp).
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(scratch_root(), ec);
  }
};

}  // namespace ersa::batch::testing
