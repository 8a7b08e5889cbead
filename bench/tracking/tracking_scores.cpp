// The tracker's scores on the scenario runs of tests/tracking/tracking_harness.hpp
// (oracle clouds at 2 Hz under the UAV's footprint): mean GOSPA (c = 5 m,
// p = 2) and its parts, position and velocity RMSE over GOSPA's pairs,
// identity switches, time from first sight to confirmation, false tracks
// per minute, and the time from a vessel's first sight to its track's moving
// flag (with the objects that never moved but got a moving track); each
// scene without and with its 10 s dropout, for the IMM and the CV filter.
// Then, per object, the time to confirmation and to the moving flag.
//
//   build/bench/tracking/tracking_scores [--shift M] [--scans] [--model imm|cv|both]
//     --shift M   every cloud shifted by a random offset of M metres per axis
//                 (the UAV attitude's projection error; 0: the exact oracle)
//     --scans     also the USV's range scans at 10 Hz
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "tests/tracking/tracking_harness.hpp"

namespace th = tandem::tracking::harness;
using tandem::tracking::MotionModel;
using tandem::tracking::TrackerConfig;

int main(int argc, char** argv) {
  bool scans = false;
  double shift = 0.0;
  std::string models = "both";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--scans") == 0) {
      scans = true;
    } else if (std::strcmp(argv[i], "--shift") == 0 && i + 1 < argc) {
      shift = std::atof(argv[++i]);
    } else if (std::strcmp(argv[i], "--model") == 0 && i + 1 < argc) {
      models = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--shift M] [--scans] [--model imm|cv|both]\n", argv[0]);
      return 2;
    }
  }
  std::printf("oracle clouds at 2 Hz, 0.25 m spacing, shifted %.2f m per axis%s; GOSPA c = 5 m, p = 2\n", shift,
              scans ? "; and the USV's range scans at 10 Hz" : "");
  std::printf(
      "(GOSPA in m, its parts in m^2; RMSE in m and m/s; confirmation and moving flag in s after the first sight;"
      " stat_mv: objects never under way given a moving track)\n");
  std::printf("%-17s %-5s %-7s %6s %6s %6s %6s %6s %7s %7s %4s %7s %7s %6s %8s %6s %6s %7s\n", "scene", "model",
              "dropout", "frames", "GOSPA", "loc", "missed", "false", "pos_rms", "vel_rms", "IDsw", "conf_mn",
              "conf_mx", "unconf", "false/mn", "mov_mn", "mov_mx", "stat_mv");
  std::vector<std::pair<std::string, th::RunSummary>> details;
  for (const th::Scene& scene : th::all_scenes()) {
    for (const MotionModel model : {MotionModel::kImm, MotionModel::kConstantVelocity}) {
      if (models == "cv" && model != MotionModel::kConstantVelocity) continue;
      if (models == "imm" && model != MotionModel::kImm) continue;
      for (const bool dropout : {false, true}) {
        TrackerConfig config;
        config.motion.model = model;
        th::RunOptions options;
        options.dropout = dropout;
        options.scans = scans;
        options.shift_stddev_m = shift;
        const th::RunSummary r = th::run(scene, options, config);
        const auto& s = r.scores;
        char drop[32];
        std::snprintf(drop, sizeof drop, "%s", dropout ? "10 s" : "none");
        std::printf(
            "%-17s %-5s %-7s %6zu %6.3f %6.3f %6.3f %6.3f %7.3f %7.3f %4zu %7.2f %7.2f %6zu %8.2f %6.2f %6.2f %7zu\n",
            scene.name.c_str(), model == MotionModel::kImm ? "imm" : "cv", drop, s.frames, s.mean_gospa_m,
            s.mean_localisation, s.mean_missed, s.mean_false, s.position_rmse_m, s.velocity_rmse_mps,
            s.identity_switches, s.mean_confirmation_delay_s, s.max_confirmation_delay_s, s.truths_never_confirmed,
            s.false_tracks_per_minute, s.mean_moving_delay_s, s.max_moving_delay_s, s.static_truths_flagged_moving);
        if (s.moving_truths_never_flagged > 0) {
          std::printf("  (%zu objects under way never got a moving track)\n", s.moving_truths_never_flagged);
        }
        if (model == MotionModel::kImm && !dropout) details.emplace_back(scene.name, r);
      }
    }
  }
  std::printf("\nper object (imm, no dropout): first sight, time to a confirmed track, to a moving one\n");
  std::printf("%-17s %-14s %9s %9s %9s\n", "scene", "object", "first_s", "confirm_s", "moving_s");
  const std::vector<th::Scene> scenes = th::all_scenes();
  for (const auto& [name, r] : details) {
    const th::Scene* scene = nullptr;
    for (const auto& s : scenes) {
      if (s.name == name) scene = &s;
    }
    for (const auto& c : r.scores.confirmations) {
      char moving[32] = "static";
      if (c.ever_moving) std::snprintf(moving, sizeof moving, "%.2f", c.flagged_moving_s - c.first_seen_s);
      std::printf("%-17s %-14s %9.1f %9.2f %9s\n", name.c_str(), scene->world.obstacles.at(c.truth_id).name.c_str(),
                  c.first_seen_s, c.delay_s(), moving);
    }
  }
  return 0;
}
