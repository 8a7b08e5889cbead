#include "tools/mission_log.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace tandem::report {

namespace {

std::ofstream open_out(const std::string& dir, const char* name, const char* header) {
  std::ofstream out(std::filesystem::path(dir) / name);
  if (!out) throw std::runtime_error("cannot write " + (std::filesystem::path(dir) / name).string());
  out.precision(12);
  out << header << '\n';
  return out;
}

// Calls `row` with the comma-separated fields of every line after the header.
void read_csv(const std::string& dir, const char* name, std::size_t fields,
              const std::function<void(const std::vector<std::string>&)>& row) {
  const std::string path = (std::filesystem::path(dir) / name).string();
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string line;
  std::getline(in, line);
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (cells.size() != fields) {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": expected " + std::to_string(fields) + " fields");
    }
    try {
      row(cells);
    } catch (const std::invalid_argument&) {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": not a number");
    }
  }
}

double d(const std::string& s) { return std::stod(s); }

constexpr const char* kTrackHeader = "t_s,id,confirmed,moving,x_m,y_m,vx_mps,vy_mps,length_m,width_m,existence";

void write_tracks(const std::string& dir, const char* name, const std::vector<TrackSample>& tracks) {
  auto out = open_out(dir, name, kTrackHeader);
  for (const auto& t : tracks) {
    out << t.t_s << ',' << t.id << ',' << (t.confirmed ? 1 : 0) << ',' << (t.moving ? 1 : 0) << ',' << t.x_m << ','
        << t.y_m << ',' << t.vx_mps << ',' << t.vy_mps << ',' << t.length_m << ',' << t.width_m << ',' << t.existence
        << '\n';
  }
}

void read_tracks(const std::string& dir, const char* name, std::vector<TrackSample>& tracks) {
  if (!std::filesystem::exists(std::filesystem::path(dir) / name)) return;
  read_csv(dir, name, 11, [&](const auto& c) {
    tracks.push_back({d(c[0]), static_cast<std::uint32_t>(std::stoul(c[1])), c[2] == "1", c[3] == "1", d(c[4]), d(c[5]),
                      d(c[6]), d(c[7]), d(c[8]), d(c[9]), d(c[10])});
  });
}

}  // namespace

void MissionLogBuilder::mapped(double t_s, double x_m, double y_m) {
  const std::pair<long, long> cell(std::lround(x_m / kMappedCell_m), std::lround(y_m / kMappedCell_m));
  if (mapped_cells_.insert(cell).second) log_.mapped.push_back({t_s, x_m, y_m});
}

void MissionLogBuilder::state(double t_s, const std::string& node, const std::string& state) {
  auto& last = last_state_[node];
  if (last == state) return;
  last = state;
  log_.states.push_back({t_s, node, state});
}

void MissionLogBuilder::world_time_offset(double offset_s) {
  if (have_offset_) return;
  log_.world_time_offset_s = offset_s;
  have_offset_ = true;
}

void write_mission_log(const MissionLog& log, const std::string& dir) {
  std::filesystem::create_directories(dir);
  {
    auto out = open_out(dir, "meta.csv", "world_time_offset_s");
    out << log.world_time_offset_s << '\n';
  }
  {
    auto out = open_out(dir, "vessel.csv", "t_s,x_m,y_m,psi_rad,u_mps,v_mps,r_radps,energy_j");
    for (const auto& v : log.vessel) {
      out << v.t_s << ',' << v.x_m << ',' << v.y_m << ',' << v.psi_rad << ',' << v.u_mps << ',' << v.v_mps << ','
          << v.r_radps << ',' << v.energy_j << '\n';
    }
  }
  {
    auto out = open_out(dir, "commands.csv", "t_s,tau_u_n,tau_r_nm,compute_time_s,plan_id");
    for (const auto& c : log.commands) {
      out << c.t_s << ',' << c.tau_u_n << ',' << c.tau_r_nm << ',' << c.compute_time_s << ',' << c.plan_id << '\n';
    }
  }
  {
    auto out = open_out(dir, "uav.csv", "t_s,x_m,y_m,z_m");
    for (const auto& u : log.uav) out << u.t_s << ',' << u.x_m << ',' << u.y_m << ',' << u.z_m << '\n';
  }
  {
    auto out = open_out(dir, "plans.csv",
                        "plan_id,optimised,start_s,t_s,x_m,y_m,psi_rad,u_mps,v_mps,r_radps,tau_u_n,tau_r_nm,"
                        "trigger,map_stamp_s");
    for (const auto& p : log.plans) {
      std::string trigger = p.trigger;
      for (char& ch : trigger) {
        if (ch == ',' || ch == '\n') ch = ';';
      }
      for (const auto& q : p.points) {
        out << p.plan_id << ',' << (p.optimised ? 1 : 0) << ',' << p.start_s << ',' << q.t_s << ',' << q.x_m << ','
            << q.y_m << ',' << q.psi_rad << ',' << q.u_mps << ',' << q.v_mps << ',' << q.r_radps << ',' << q.tau_u_n
            << ',' << q.tau_r_nm << ',' << trigger << ',' << p.map_stamp_s << '\n';
      }
    }
  }
  {
    auto out = open_out(dir, "mapped.csv", "t_s,x_m,y_m");
    for (const auto& m : log.mapped) out << m.t_s << ',' << m.x_m << ',' << m.y_m << '\n';
  }
  {
    auto out = open_out(dir, "states.csv", "t_s,node,state");
    for (const auto& s : log.states) out << s.t_s << ',' << s.node << ',' << s.state << '\n';
  }
  write_tracks(dir, "tracks.csv", log.tracks);
  write_tracks(dir, "tracks_true.csv", log.true_tracks);
}

MissionLog read_mission_log(const std::string& dir) {
  MissionLog log;
  read_csv(dir, "meta.csv", 1, [&](const auto& c) { log.world_time_offset_s = d(c[0]); });
  read_csv(dir, "vessel.csv", 8, [&](const auto& c) {
    log.vessel.push_back({d(c[0]), d(c[1]), d(c[2]), d(c[3]), d(c[4]), d(c[5]), d(c[6]), d(c[7])});
  });
  read_csv(dir, "commands.csv", 5, [&](const auto& c) {
    log.commands.push_back({d(c[0]), d(c[1]), d(c[2]), d(c[3]), static_cast<std::uint32_t>(std::stoul(c[4]))});
  });
  read_csv(dir, "uav.csv", 4, [&](const auto& c) { log.uav.push_back({d(c[0]), d(c[1]), d(c[2]), d(c[3])}); });
  read_csv(dir, "plans.csv", 14, [&](const auto& c) {
    const auto id = static_cast<std::uint32_t>(std::stoul(c[0]));
    const bool opt = c[1] == "1";
    if (log.plans.empty() || log.plans.back().plan_id != id || log.plans.back().optimised != opt) {
      log.plans.push_back({id, opt, d(c[2]), {}, c[12], d(c[13])});
    }
    log.plans.back().points.push_back(
        {d(c[3]), d(c[4]), d(c[5]), d(c[6]), d(c[7]), d(c[8]), d(c[9]), d(c[10]), d(c[11])});
  });
  read_csv(dir, "mapped.csv", 3, [&](const auto& c) { log.mapped.push_back({d(c[0]), d(c[1]), d(c[2])}); });
  read_csv(dir, "states.csv", 3, [&](const auto& c) { log.states.push_back({d(c[0]), c[1], c[2]}); });
  read_tracks(dir, "tracks.csv", log.tracks);
  read_tracks(dir, "tracks_true.csv", log.true_tracks);
  return log;
}

}  // namespace tandem::report
