// A throwaway DDS Security PKI for one test program, made by
// scripts/make_test_pki.sh in a temporary folder and removed at exit.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "tests/support/dds_test_env.hpp"

namespace tandem::testing {

class TestPki {
 public:
  TestPki() : dir_(temp_path("pki")) {
    const std::string command =
        "bash " + std::string(TANDEM_SOURCE_DIR) + "/scripts/make_test_pki.sh " + dir_ + " > /dev/null";
    if (std::system(command.c_str()) != 0) throw std::runtime_error("make_test_pki.sh failed: " + command);
  }
  ~TestPki() { std::filesystem::remove_all(dir_); }
  TestPki(const TestPki&) = delete;
  TestPki& operator=(const TestPki&) = delete;

  const std::string& dir() const { return dir_; }
  std::string rogue_dir() const { return dir_ + "/rogue"; }
  // The "dds:" section's lines that secure a node with this PKI.
  std::string yaml() const { return "  profile: loopback\n  security:\n    dir: " + dir_; }

 private:
  std::string dir_;
};

}  // namespace tandem::testing
