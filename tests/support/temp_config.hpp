// A private copy of the repository's config/ folder (and models/ beside it)
// for one test, so a test can change a setting while every relative path
// (vessel, scenarios, the perception model) still resolves. Removed again in the destructor.
#pragma once

#include <string>

namespace tandem::testing {

class TempConfigDir {
 public:
  TempConfigDir();
  ~TempConfigDir();
  TempConfigDir(const TempConfigDir&) = delete;
  TempConfigDir& operator=(const TempConfigDir&) = delete;

  // Absolute path of `relative` (e.g. "usv_node.yaml") inside the copy.
  std::string path(const std::string& relative) const { return dir_ + "/" + relative; }
  // Replaces the first `from` in the file by `to`; throws when `from` is absent.
  void edit(const std::string& relative, const std::string& from, const std::string& to) const;
  // Appends text to the file.
  void append(const std::string& relative, const std::string& text) const;
  // sim_node serves the Otter's own interface (on an ephemeral port) instead
  // of its vessel topics, or plays PX4 behind PX4's DDS topics.
  void enable_otter_emulator() const;
  void enable_px4_emulator() const;

 private:
  std::string root_;  // holds config/ and models/
  std::string dir_;   // root_/config
};

}  // namespace tandem::testing
