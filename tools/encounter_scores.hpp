// How a mission met the other vessels: for each true moving vessel of the
// record, the encounter (classified by the planner's thresholds,
// Traffic::classify, without its risk-of-collision condition: as the
// scenario lays the encounter out; from the own
// vessel's pose and speed and the vessel's true velocity when it first came
// within classify_range_m of the own vessel under way), the closest point
// of approach, how long before it the
// own vessel acted, and the rules of the road it broke. Measured on the
// record alone (the own vessel's samples and the simulator's true tracks),
// so a run over DDS and an in-process one are scored by the same code.
//
// The thresholds are the ship-scale ones of the collision-avoidance
// literature (Woerner et al., 2018) scaled to a 2 m hull (EncounterThresholds).
// CPA is the distance from the own hull's centre to the vessel's hull
// (its true rectangle, oriented along its course): 0 is contact.
//
// Rules checked, from the own track against the vessel's:
//   head-on (Rule 14)      passed on its starboard side (starboard to
//                          starboard), or altered course to port;
//   give way (Rules 15, 16) crossed ahead of its bow (crossed its track
//                          line ahead of it), or no readily apparent action
//                          (course change below readily_apparent_deg) while
//                          the CPA stayed under the preferred distance;
//   stand on (Rule 17)     altered course to port for it (it is on the own
//                          port side);
//   overtaking (Rule 13)   did not keep clear: CPA under the minimum.
// Score per encounter, in [0, 1]: 1 less 0.5 for each rule broken, less a
// safety penalty of 0 at the preferred CPA and beyond, rising linearly to
// 0.5 at the minimum acceptable CPA and to 1 at the near miss and closer.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "tools/mission_log.hpp"

namespace tandem::report {

struct EncounterThresholds {
  double collision_m = 0.0;  // hulls touching (the report's collision uses the hull's half-width)
  double near_miss_m = 3.0;
  double minimum_cpa_m = 6.0;
  double preferred_cpa_m = 12.0;
  double classify_range_m = 60.0;      // the encounter is classified when the vessel first comes this close ...
  double under_way_mps = 1.0;          // ... to the own vessel sailing at least this fast
  double readily_apparent_deg = 30.0;  // a course change at least this large is readily apparent
  double acted_course_deg = 10.0;      // the own vessel acted when its course first changed this much
  double acted_speed_mps = 0.3;        // ... or its speed this much, from the moment of classification
};

struct EncounterScore {
  std::uint32_t vessel = 0;  // the true track's id
  std::string encounter;     // "head-on", "crossing, give way", ... (usv::to_string(Encounter))
  double cpa_m = std::numeric_limits<double>::infinity();
  double cpa_time_s = std::numeric_limits<double>::quiet_NaN();
  // Seconds before the CPA at which the own vessel first acted (NaN: it did not).
  double acted_before_cpa_s = std::numeric_limits<double>::quiet_NaN();
  double course_change_deg = 0.0;   // the largest, signed (positive: to starboard), before the CPA
  std::vector<std::string> broken;  // the rules broken, in words
  double score = 1.0;
};

// One score per moving true vessel that came within classify_range_m.
std::vector<EncounterScore> score_encounters(const MissionLog& log, const EncounterThresholds& thresholds = {});

}  // namespace tandem::report
