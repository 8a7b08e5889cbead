#include "usv_node/state_file.hpp"

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace tandem::usv {

namespace {

void emit_goal(YAML::Emitter& out, const StampedGoal& g) {
  const GoalRequest& r = g.request;
  out << YAML::Key << "goal" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "stamp_ns" << YAML::Value << g.stamp_ns;
  out << YAML::Key << "source" << YAML::Value << g.source;
  out << YAML::Key << "goal_id" << YAML::Value << r.goal_id;
  out << YAML::Key << "cancel" << YAML::Value << r.cancel;
  out << YAML::Key << "x_m" << YAML::Value << r.goal.pose.x_m;
  out << YAML::Key << "y_m" << YAML::Value << r.goal.pose.y_m;
  out << YAML::Key << "psi_rad" << YAML::Value << r.goal.pose.psi_rad;
  out << YAML::Key << "heading_free" << YAML::Value << r.goal.heading_free;
  out << YAML::Key << "tolerance_m" << YAML::Value << r.goal.tolerance_m;
  out << YAML::Key << "heading_tolerance_rad" << YAML::Value << r.goal.heading_tolerance_rad;
  out << YAML::Key << "cruise_speed_mps" << YAML::Value << r.cruise_speed_mps;
  if (g.area) {
    out << YAML::Key << "area_m" << YAML::Value << YAML::Flow << YAML::BeginSeq << g.area->x_min_m << g.area->x_max_m
        << g.area->y_min_m << g.area->y_max_m << YAML::EndSeq;
  }
  out << YAML::EndMap;
}

StampedGoal goal_of(const YAML::Node& n) {
  StampedGoal g;
  g.stamp_ns = n["stamp_ns"].as<std::uint64_t>();
  g.source = n["source"].as<std::string>();
  GoalRequest& r = g.request;
  r.goal_id = n["goal_id"].as<std::uint32_t>();
  r.cancel = n["cancel"].as<bool>();
  r.goal.pose = {n["x_m"].as<double>(), n["y_m"].as<double>(), n["psi_rad"].as<double>()};
  r.goal.heading_free = n["heading_free"].as<bool>();
  r.goal.tolerance_m = n["tolerance_m"].as<double>();
  r.goal.heading_tolerance_rad = n["heading_tolerance_rad"].as<double>();
  r.cruise_speed_mps = n["cruise_speed_mps"].as<double>();
  if (const YAML::Node a = n["area_m"]) {
    g.area = OperatingArea{a[0].as<double>(), a[1].as<double>(), a[2].as<double>(), a[3].as<double>()};
  }
  return g;
}

}  // namespace

std::optional<PersistedState> StateFile::load() const {
  if (!std::filesystem::exists(path_)) return std::nullopt;
  try {
    const YAML::Node root = YAML::LoadFile(path_);
    PersistedState state;
    state.next_plan_id = root["next_plan_id"].as<std::uint32_t>();
    if (root["goal"]) state.goal = goal_of(root["goal"]);
    return state;
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("state file " + path_ + ": " + e.what());
  }
}

bool StateFile::save(const PersistedState& state) const {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "next_plan_id" << YAML::Value << state.next_plan_id;
  if (state.goal) emit_goal(out, *state.goal);
  out << YAML::EndMap;
  const std::string temporary = path_ + ".tmp";
  const std::filesystem::path folder = std::filesystem::path(path_).parent_path();
  std::error_code ignored;
  if (!folder.empty()) std::filesystem::create_directories(folder, ignored);
  {
    std::ofstream file(temporary, std::ios::trunc);
    file << "# usv_node's state across restarts (rewritten by the node)\n" << out.c_str() << "\n";
    if (!file.good()) {
      if (!warned_.exchange(true)) spdlog::warn("cannot write the state file {} (warned once)", temporary);
      return false;
    }
  }
  if (std::rename(temporary.c_str(), path_.c_str()) != 0) {
    if (!warned_.exchange(true)) spdlog::warn("cannot replace the state file {} (warned once)", path_);
    return false;
  }
  return true;
}

}  // namespace tandem::usv
