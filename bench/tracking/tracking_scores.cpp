// The tracker's scores on the scenario runs of tests/tracking/tracking_harness.hpp
// (oracle clouds at 2 Hz under the UAV's footprint): mean GOSPA (c = 5 m,
// p = 2) and its parts, position and velocity RMSE, identity switches, time
// from first sight to confirmation, false tracks per minute; each scene
// without and with its 10 s dropout, for the CV and the IMM filter.
//
//   build/bench/tracking/tracking_scores [--scans] [--model cv|imm|both]
#include <cstdio>
#include <cstring>
#include <string>

#include "tests/tracking/tracking_harness.hpp"

namespace th = tandem::tracking::harness;
using tandem::tracking::MotionModel;
using tandem::tracking::TrackerConfig;

int main(int argc, char** argv) {
  bool scans = false;
  std::string models = "both";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--scans") == 0) {
      scans = true;
    } else if (std::strcmp(argv[i], "--model") == 0 && i + 1 < argc) {
      models = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--scans] [--model cv|imm|both]\n", argv[0]);
      return 2;
    }
  }
  std::printf("oracle clouds at 2 Hz, 0.25 m spacing%s; GOSPA c = 5 m, p = 2 (parts in m^2)\n",
              scans ? ", and the USV's range scans at 10 Hz" : "");
  std::printf("%-18s %-5s %-7s %6s %7s %7s %7s %7s %8s %4s %7s %7s %6s %8s\n", "scene", "model", "dropout", "frames",
              "GOSPA", "loc", "missed", "false", "pos_rmse", "IDsw", "conf_mn", "conf_mx", "unconf", "false/mn");
  for (const th::Scene& scene : th::all_scenes()) {
    for (const MotionModel model : {MotionModel::kConstantVelocity, MotionModel::kImm}) {
      if (models == "cv" && model != MotionModel::kConstantVelocity) continue;
      if (models == "imm" && model != MotionModel::kImm) continue;
      for (const bool dropout : {false, true}) {
        TrackerConfig config;
        config.motion.model = model;
        th::RunOptions options;
        options.dropout = dropout;
        options.scans = scans;
        const th::RunSummary r = th::run(scene, options, config);
        const auto& s = r.scores;
        std::printf("%-18s %-5s %-7s %6zu %7.3f %7.3f %7.3f %7.3f %8.3f %4zu %7.2f %7.2f %6zu %8.2f   vel_rmse %.3f\n",
                    scene.name.c_str(), model == MotionModel::kImm ? "imm" : "cv", dropout ? "10 s" : "none", s.frames,
                    s.mean_gospa_m, s.mean_localisation, s.mean_missed, s.mean_false, s.position_rmse_m,
                    s.identity_switches, s.mean_confirmation_delay_s, s.max_confirmation_delay_s,
                    s.truths_never_confirmed, s.false_tracks_per_minute, s.velocity_rmse_mps);
      }
    }
  }
  return 0;
}
