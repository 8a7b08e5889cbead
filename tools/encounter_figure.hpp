// A figure of encounters: one north-up panel per mission, with the own
// vessel's track, each moving vessel's true track over the same time (a dot
// where it ends), the static obstacles, and each scored encounter's closest
// point of approach: the two positions at that moment joined, labelled with
// the vessel, its encounter and the CPA.
#pragma once

#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "tools/encounter_scores.hpp"
#include "tools/mission_log.hpp"

namespace tandem::report {

struct EncounterPanel {
  std::string title;  // e.g. "imazu/10: arrived"
  const sim::Scenario* scenario = nullptr;
  const MissionLog* log = nullptr;
  std::vector<EncounterScore> scores;
};

// Panels in rows of `columns`, each about 560 px square. Throws
// std::runtime_error if the PNG cannot be written, std::invalid_argument
// without panels or with a panel missing its scenario or log.
void write_encounter_figure(const std::vector<EncounterPanel>& panels, const std::string& png_path, int columns = 2);

}  // namespace tandem::report
