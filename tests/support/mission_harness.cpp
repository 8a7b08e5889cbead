#include "tests/support/mission_harness.hpp"

#include <signal.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <regex>
#include <thread>

#include <gtest/gtest.h>

namespace tandem::testing {

using namespace std::chrono_literals;

MissionHarness::MissionHarness(std::string scenario, bool lockstep, bool record)
    : scenario_(std::move(scenario)),
      lockstep_(lockstep),
      record_(record),
      record_dir_(temp_path("record_" + scenario_)) {
  if (lockstep_) {
    config_.edit("sim_node.yaml", "  mode: realtime", "  mode: lockstep");
    config_.edit("usv_node.yaml", "time_source: wall", "time_source: sim");
    config_.edit("uav_node.yaml", "time_source: wall", "time_source: sim");
  }
}

MissionHarness::~MissionHarness() {
  if (!finished_) finish();
  std::filesystem::remove_all(record_dir_);
}

std::vector<std::string> MissionHarness::command_of(const std::string& name) const {
  const std::string d = std::to_string(domain_.id());
  if (name == "recorder") return {built_executable("tools/recorder"), "--out", record_dir_, "--domain", d};
  if (name == "sim_node") {
    return {built_executable("sim/sim_node"),
            "--config",
            config_.path("sim_node.yaml"),
            "--domain",
            d,
            "--scenario",
            config_.path("scenarios/" + scenario_ + ".yaml")};
  }
  return {built_executable(name + "/" + name), "--config", config_.path(name + ".yaml"), "--domain", d};
}

void MissionHarness::start(std::vector<std::string> env) {
  env_ = std::move(env);
  if (record_) restart("recorder");
  for (const char* name : {"usv_node", "uav_node"}) restart(name);
  std::this_thread::sleep_for(1s);  // lockstep starts once the USV's reader is there
  restart("sim_node");
}

ChildProcess& MissionHarness::node(const std::string& name) { return *processes_.at(name).back(); }

std::string MissionHarness::output(const std::string& name) const {
  std::string out;
  const auto it = processes_.find(name);
  if (it == processes_.end()) return out;
  for (const auto& p : it->second) out += p->output();
  return out;
}

void MissionHarness::kill(const std::string& name, int signo) {
  ChildProcess& p = node(name);
  if (signo == SIGKILL) killed_ = true;
  p.signal(signo);
  p.wait(10s);
}

void MissionHarness::restart(const std::string& name) {
  auto& list = processes_[name];
  const std::string log = temp_path(name + "_" + scenario_ + "_" + std::to_string(list.size()) + ".log");
  list.push_back(std::make_unique<ChildProcess>(command_of(name), log, env_));
}

std::size_t MissionHarness::wait_for(const std::string& name, const std::string& text,
                                     std::chrono::milliseconds timeout, std::size_t from) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto at = node(name).output().find(text, from);
    if (at != std::string::npos || std::chrono::steady_clock::now() >= until) return at;
    std::this_thread::sleep_for(20ms);
  }
}

bool MissionHarness::wait_for_arrival(std::chrono::seconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (node("usv_node").output().find("state: arrived") != std::string::npos) return true;
    if (!node("usv_node").running() || !node("sim_node").running()) return false;
    std::this_thread::sleep_for(200ms);
  }
  return false;
}

MissionHarness::Result MissionHarness::finish() {
  finished_ = true;
  Result r;
  r.arrived = !processes_.empty() && node("usv_node").output().find("state: arrived") != std::string::npos;
  // The USV decides on its estimated state; the report on the true one,
  // a little behind: let the hull coast on into the goal's circle.
  if (r.arrived) std::this_thread::sleep_for(1500ms);
  for (auto& [name, list] : processes_) {
    if (list.back()->running()) list.back()->signal(SIGTERM);
  }
  for (auto& [name, list] : processes_) {
    const auto code = list.back()->wait(10s);
    r.exit_codes[name] = code.value_or(-1);
    r.outputs[name] = output(name);
  }
  // Killed processes leave their Fast DDS files behind: remove those of
  // this domain that no process holds any more (and fail on any still held).
  const auto orphans = orphaned_shm_files();
  for (const auto& f : shm_port_files(domain_.id())) {
    if (std::find(orphans.begin(), orphans.end(), f) == orphans.end()) {
      ADD_FAILURE() << f << " is still in use after every process stopped";
      continue;
    }
    std::filesystem::remove("/dev/shm/" + f);
  }
  // And the segments of the participants it killed, or of one that crashed
  // (a failed test already), held by no process.
  bool crashed = false;
  for (const auto& [name, code] : r.exit_codes) crashed = crashed || code != 0;
  if (killed_ || crashed) {
    for (const auto& f : orphaned_shm_files()) std::filesystem::remove("/dev/shm/" + f);
  }
  r.scenario = sim::load_scenario(config_.path("scenarios/" + scenario_ + ".yaml"));
  if (record_) {
    r.log = report::read_mission_log(record_dir_);
    r.figures = report::compute_figures(report::report_inputs(r.log, r.scenario));
  }
  return r;
}

double log_time_of_day_s(const std::string& output, std::size_t position) {
  const auto line_start = output.rfind('\n', position);
  const std::size_t from = line_start == std::string::npos ? 0 : line_start + 1;
  static const std::regex stamp(R"(^\[([0-9]{2}):([0-9]{2}):([0-9]{2})\.([0-9]{3})\])");
  std::smatch m;
  const std::string line = output.substr(from, 16);
  if (!std::regex_search(line, m, stamp)) return -1.0;
  return std::stoi(m[1]) * 3600.0 + std::stoi(m[2]) * 60.0 + std::stoi(m[3]) + std::stoi(m[4]) * 1e-3;
}

double time_of_day_now_s() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm local{};
  localtime_r(&t, &local);
  const double fraction = std::chrono::duration<double>(now.time_since_epoch()).count() - static_cast<double>(t);
  return local.tm_hour * 3600.0 + local.tm_min * 60.0 + local.tm_sec + fraction;
}

}  // namespace tandem::testing
