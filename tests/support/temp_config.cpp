#include "tests/support/temp_config.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tests/support/dds_test_env.hpp"

namespace tandem::testing {

namespace fs = std::filesystem;

TempConfigDir::TempConfigDir() : root_(temp_path("config")), dir_(root_ + "/config") {
  // config/ and, beside it, models/ (the configs name ../models/...).
  fs::create_directories(root_);
  fs::copy(fs::path(TANDEM_SOURCE_DIR) / "config", dir_, fs::copy_options::recursive);
  if (fs::exists(fs::path(TANDEM_SOURCE_DIR) / "models")) {
    fs::copy(fs::path(TANDEM_SOURCE_DIR) / "models", root_ + "/models", fs::copy_options::recursive);
  }
}

TempConfigDir::~TempConfigDir() {
  std::error_code ignored;
  fs::remove_all(root_, ignored);
}

void TempConfigDir::edit(const std::string& relative, const std::string& from, const std::string& to) const {
  std::ifstream in(path(relative));
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("'" + from + "' not in " + relative);
  text.replace(at, from.size(), to);
  std::ofstream(path(relative)) << text;
}

void TempConfigDir::enable_otter_emulator() const {
  edit("sim_node.yaml",
       "otter_emulator:               # the Otter's own TCP interface, for the hardware bridge\n  enabled: false",
       "otter_emulator:\n  enabled: true");
  edit("sim_node.yaml", "port: 2009", "port: 0");
}

void TempConfigDir::enable_px4_emulator() const {
  edit("sim_node.yaml",
       "px4_emulator:                 # the UAV behind PX4's own DDS topics, for px4_bridge\n  enabled: false",
       "px4_emulator:\n  enabled: true");
}

void TempConfigDir::append(const std::string& relative, const std::string& text) const {
  std::ofstream(path(relative), std::ios::app) << text;
}

}  // namespace tandem::testing
