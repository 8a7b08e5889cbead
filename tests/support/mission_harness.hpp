// A whole mission as separate processes (recorder, usv_node, uav_node,
// sim_node) on a domain of its own, for tests that do things to it while it
// sails: kill a node, start it again, cut the network. At the end every
// process is stopped, the record is read and measured, and the shared-memory
// files that killed processes leave behind are removed.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/dds_test_env.hpp"
#include "tests/support/temp_config.hpp"
#include "tools/mission_log.hpp"
#include "tools/mission_report.hpp"

namespace tandem::testing {

class MissionHarness {
 public:
  // `lockstep`: sim_node and the nodes on simulated time; else real time.
  // Without `record` no recorder runs (the result then has no log or figures).
  MissionHarness(std::string scenario, bool lockstep, bool record = true);
  ~MissionHarness();

  // The configuration copy the nodes read: edit it before start().
  TempConfigDir& config() { return config_; }
  int domain() const { return domain_.id(); }

  // Starts the recorder, usv_node, uav_node and sim_node. `env` entries
  // ("NAME=value") go into every node's environment.
  void start(std::vector<std::string> env = {});
  // The newest process of a node ("usv_node", "uav_node", "sim_node").
  ChildProcess& node(const std::string& name);
  // Everything each process of the node printed, oldest first.
  std::string output(const std::string& name) const;
  // Kills the node's process with `signo` (SIGKILL: as a crash would).
  void kill(const std::string& name, int signo);
  // Starts the node again (a new process, its own log).
  void restart(const std::string& name);

  // Waits for `text` in the node's newest output after `from`; its position or npos.
  std::size_t wait_for(const std::string& name, const std::string& text, std::chrono::milliseconds timeout,
                       std::size_t from = 0);
  // Waits for usv_node's "state: arrived" (or a node's exit, or the timeout).
  bool wait_for_arrival(std::chrono::seconds timeout);

  struct Result {
    bool arrived = false;
    sim::Scenario scenario;
    report::MissionLog log;
    report::MissionFigures figures;
    std::map<std::string, std::string> outputs;  // every process's output, by node
    std::map<std::string, int> exit_codes;       // of each node's last process
  };
  // Stops everything (SIGTERM, as the demo does), then reads the record.
  Result finish();

 private:
  std::vector<std::string> command_of(const std::string& name) const;

  std::string scenario_;
  bool lockstep_;
  bool record_;
  DomainLease domain_;
  TempConfigDir config_;
  std::string record_dir_;
  std::vector<std::string> env_;
  std::map<std::string, std::vector<std::unique_ptr<ChildProcess>>> processes_;
  bool finished_ = false;
  bool killed_ = false;  // a process was killed: its shared-memory files are left to remove
};

// When a log line was written: its "[HH:MM:SS.mmm]" stamp as seconds of the
// day (wall clock, local time), or a negative number when the line has none.
double log_time_of_day_s(const std::string& output, std::size_t position);
// The wall clock now as seconds of the day (local time), as log lines read it.
double time_of_day_now_s();

}  // namespace tandem::testing
