#include "usv_node/planning_worker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "shared/tracking/polygon.hpp"

namespace tandem::usv {

namespace {
// Measured by bench/map_memory (docs/planning.md): resident memory per map
// cell of a PlanningWorker with its map, distance field and planner.
constexpr double kMapBytesPerCell = 40.0;
}  // namespace

PlanningWorker::PlanningWorker(const PlanningWorkerConfig& config, const core::OtterModel& model)
    : PlanningWorker(config, model, true) {}

PlanningWorker::PlanningWorker(const PlanningWorkerConfig& config, const core::OtterModel& model, bool start_thread)
    : config_(config),
      model_(model),
      map_(std::make_unique<ObstacleMap>(config.area.x_min_m, config.area.x_max_m, config.area.y_min_m,
                                         config.area.y_max_m, config.map)),
      planner_(nullptr),
      extractor_(config.moving.measurements),
      tracker_(config.moving.tracker) {
  make_planners();
  async_optimiser_ = start_thread && config.optimise && config.initial_first;
  if (start_thread) thread_ = std::thread([this] { loop(); });
  if (async_optimiser_) optimiser_thread_ = std::thread([this] { optimiser_loop(); });
}

std::unique_ptr<PlanningWorker> PlanningWorker::synchronous(const PlanningWorkerConfig& config,
                                                            const core::OtterModel& model) {
  return std::unique_ptr<PlanningWorker>(new PlanningWorker(config, model, false));
}

PlanningWorker::~PlanningWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  job_ready_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (optimiser_thread_.joinable()) optimiser_thread_.join();
}

void PlanningWorker::add_cloud(CloudInput cloud) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    clouds_.push_back(std::move(cloud));
    if (clouds_.size() > config_.max_queued_inputs) {
      clouds_.pop_front();
      ++stats_.dropped_inputs;
    }
  }
  wake_.notify_all();
}

void PlanningWorker::add_scan(ScanInput scan) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    scans_.push_back(std::move(scan));
    if (scans_.size() > config_.max_queued_inputs) {
      scans_.pop_front();
      ++stats_.dropped_inputs;
    }
  }
  wake_.notify_all();
}

void PlanningWorker::update_vessel(const Pose2& pose, double surge_mps) {
  std::lock_guard<std::mutex> lock(mutex_);
  vessel_ = pose;
  surge_mps_ = surge_mps;
}

void PlanningWorker::set_plan_start(const PlanStart& start) {
  std::lock_guard<std::mutex> lock(mutex_);
  plan_start_ = start;
}

void PlanningWorker::clear_plan_start() {
  std::lock_guard<std::mutex> lock(mutex_);
  plan_start_.reset();
}

void PlanningWorker::set_goal(std::uint32_t goal_id, const PlanGoal& goal, double cruise_speed_mps) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    goal_ = std::make_pair(goal_id, goal);
    goal_cruise_mps_ = cruise_speed_mps;
    goal_changed_ = true;
  }
  wake_.notify_all();
}

void PlanningWorker::set_area(const OperatingArea& area) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const OperatingArea& now = new_area_ ? *new_area_ : config_.area;
    if (area.x_min_m == now.x_min_m && area.x_max_m == now.x_max_m && area.y_min_m == now.y_min_m &&
        area.y_max_m == now.y_max_m) {
      return;
    }
    new_area_ = area;
  }
  wake_.notify_all();
}

OperatingArea PlanningWorker::area() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return new_area_ ? *new_area_ : config_.area;
}

// Per cell: the log-odds grid and its changed flags, the distance field and
// its work buffer, the cloud stamps, the geofence and the occupancy mask
// (about 22 bytes), and the planner's obstacle heuristic over the same cells.
double PlanningWorker::map_bytes_for(const OperatingArea& a, const MapConfig& map) {
  const double cells = (a.x_max_m - a.x_min_m + 2 * map.margin_m) * (a.y_max_m - a.y_min_m + 2 * map.margin_m) /
                       (map.resolution_m * map.resolution_m);
  return cells * kMapBytesPerCell;
}

void PlanningWorker::set_speed_limit(double max_speed_mps, const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (max_speed_mps == speed_limit_mps_) return;
    speed_limit_mps_ = max_speed_mps;
    speed_limit_reason_ = reason.empty() ? "speed limit" : reason;
  }
  wake_.notify_all();
}

void PlanningWorker::request_replan(const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    replan_reason_ = reason.empty() ? "asked" : reason;
  }
  wake_.notify_all();
}

void PlanningWorker::cancel_goal() {
  std::lock_guard<std::mutex> lock(mutex_);
  goal_.reset();
  goal_changed_ = false;
}

std::optional<PlanUpdate> PlanningWorker::take_plan() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<PlanUpdate> plan = std::move(mailbox_);
  mailbox_.reset();
  return plan;
}

bool PlanningWorker::plan_waiting_by(std::chrono::steady_clock::time_point until) {
  std::unique_lock<std::mutex> lock(mutex_);
  return plan_ready_.wait_until(lock, until, [&] { return mailbox_.has_value() || stop_; }) && mailbox_.has_value();
}

std::optional<PlanUpdate> PlanningWorker::wait_for_plan(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  plan_ready_.wait_for(lock, timeout, [&] { return mailbox_.has_value() || stop_; });
  std::optional<PlanUpdate> plan = std::move(mailbox_);
  mailbox_.reset();
  return plan;
}

WorkerStats PlanningWorker::stats() const {
  WorkerStats out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    out = stats_;
  }
  // The counters lock themselves: read from any thread.
  out.measurements_refused = extractor_.rejections().counts();
  out.tracker_refused = tracker_.rejections().counts();
  return out;
}

TrackSnapshot PlanningWorker::tracks() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return tracks_;
}

namespace {
double seconds_of(std::uint64_t stamp_ns) { return static_cast<double>(stamp_ns) * 1e-9; }
}  // namespace

void PlanningWorker::take_cloud(const CloudInput& cloud) {
  tracking::Cloud in;
  in.t_s = seconds_of(cloud.stamp_ns);
  in.points_m = cloud.points_m;
  in.cluster_ids = cloud.cluster_ids;
  if (in.cluster_ids.size() != in.points_m.size()) in.cluster_ids.assign(in.points_m.size(), 0);  // one cluster
  in.observed_region_m = cloud.observed_region_m;
  const std::vector<tracking::Measurement> measurements = extractor_.from_cloud(in);
  const tracking::UpdateResult result = tracker_.update(measurements, in.t_s, in.observed_region_m);
  const std::vector<std::uint32_t> moving =
      config_.moving.keep_apart ? tracker_.moving_cluster_ids(measurements, result) : std::vector<std::uint32_t>{};
  const bool keep_apart = config_.moving.keep_apart && !result.refused;
  if (keep_apart) remember_track_cells(cloud, measurements, result, in.t_s);
  if (moving.empty()) {
    map_->add_cloud(cloud);
    if (keep_apart) forget_cells_of_new_moving_tracks(cloud);
  } else {
    CloudInput still = cloud;  // the points of what stands still
    still.points_m.clear();
    still.cluster_ids.clear();
    for (std::size_t i = 0; i < cloud.points_m.size(); ++i) {
      const std::uint32_t id = i < in.cluster_ids.size() ? in.cluster_ids[i] : 0;
      if (std::binary_search(moving.begin(), moving.end(), id)) continue;
      still.points_m.push_back(cloud.points_m[i]);
      still.cluster_ids.push_back(id);
    }
    map_->add_cloud(still);
    if (keep_apart) forget_cells_of_new_moving_tracks(still);
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.moving_points += cloud.points_m.size() - still.points_m.size();
  }
  if (!result.refused) publish_tracks(in.t_s);
}

void PlanningWorker::remember_track_cells(const CloudInput& cloud,
                                          const std::vector<tracking::Measurement>& measurements,
                                          const tracking::UpdateResult& result, double t_s) {
  const core::GridGeometry& g = map_->grid().geometry();
  std::map<std::uint32_t, std::uint64_t> track_of_cluster;  // clusters taken by tracks not (yet) moving
  for (std::size_t j = 0; j < measurements.size() && j < result.measurements.size(); ++j) {
    const auto& e = result.measurements[j];
    if (e.track_id == 0 || measurements[j].source != tracking::Source::kUavCamera) continue;
    if (e.outcome != tracking::UpdateResult::Outcome::kAssigned &&
        e.outcome != tracking::UpdateResult::Outcome::kStartedTrack) {
      continue;
    }
    if (std::binary_search(moving_ids_.begin(), moving_ids_.end(), e.track_id)) continue;
    track_of_cluster[measurements[j].cluster_id] = e.track_id;
  }
  std::map<std::uint64_t, TrackCells> now;
  for (std::size_t i = 0; i < cloud.points_m.size(); ++i) {
    const std::uint32_t id = i < cloud.cluster_ids.size() ? cloud.cluster_ids[i] : 0;
    const auto it = track_of_cluster.find(id);
    if (it == track_of_cluster.end()) continue;
    const int ix = g.cell_x(cloud.points_m[i].x()), iy = g.cell_y(cloud.points_m[i].y());
    if (g.contains(ix, iy)) now[it->second].cells.emplace_back(ix, iy);
  }
  for (auto& [track, cells] : now) {
    cells.t_s = t_s;
    track_cells_[track].push_back(std::move(cells));
  }
  // Forget what is too old, and the tracks that are gone.
  for (auto it = track_cells_.begin(); it != track_cells_.end();) {
    auto& history = it->second;
    while (!history.empty() && history.front().t_s < t_s - config_.moving.forget_history_s) history.pop_front();
    const bool alive = std::any_of(tracker_.tracks().begin(), tracker_.tracks().end(),
                                   [&](const tracking::Track& k) { return k.id == it->first; });
    it = history.empty() || !alive ? track_cells_.erase(it) : std::next(it);
  }
}

void PlanningWorker::forget_cells_of_new_moving_tracks(const CloudInput& still) {
  std::vector<std::uint64_t> moving;
  for (const tracking::Track& k : tracker_.tracks()) {
    if (k.confirmed && k.moving) moving.push_back(k.id);
  }
  std::sort(moving.begin(), moving.end());
  const core::GridGeometry& g = map_->grid().geometry();
  std::vector<std::pair<int, int>> kept;  // cells a static cluster of this cloud hits
  for (const auto& p : still.points_m) kept.emplace_back(g.cell_x(p.x()), g.cell_y(p.y()));
  std::sort(kept.begin(), kept.end());
  std::uint64_t freed = 0;
  for (const std::uint64_t id : moving) {
    if (std::binary_search(moving_ids_.begin(), moving_ids_.end(), id)) continue;  // moving before
    const auto it = track_cells_.find(id);
    if (it == track_cells_.end()) continue;
    for (const TrackCells& c : it->second) {
      for (const auto& [ix, iy] : c.cells) {
        if (std::binary_search(kept.begin(), kept.end(), std::make_pair(ix, iy))) continue;
        if (map_->grid().occupied(ix, iy)) ++freed;
        map_->mutable_grid().set_occupied(ix, iy, false);
      }
    }
    track_cells_.erase(it);
  }
  moving_ids_ = std::move(moving);
  if (freed > 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.moving_cells_freed += freed;
  }
}

tracking::Scan tracking_scan_of(const ScanInput& scan) {
  tracking::Scan in;
  in.t_s = seconds_of(scan.stamp_ns);
  in.origin_m = scan.origin_m;
  in.heading_rad = scan.heading_rad;
  in.angle_min_rad = scan.angle_min_rad;
  in.angle_increment_rad = scan.angle_increment_rad;
  in.range_max_m = scan.range_max_m;
  in.ranges_m = scan.ranges_m;
  return in;
}

void PlanningWorker::take_scan(ScanInput scan) {
  tracking::UpdateResult result;
  result.refused = true;  // not taken unless the scans are tracked
  double t_s = 0.0;
  if (config_.moving.track_scans) {
    const tracking::Scan in = tracking_scan_of(scan);
    t_s = in.t_s;
    result = tracker_.update(extractor_.from_scan(in), in.t_s, tracking::scan_observed_region(in));
  }
  // A return on a moving vessel is no static hit: that beam says nothing.
  const MovingObstacleConfig& mo = config_.moving;
  const auto footprints = mo.keep_apart ? moving_footprints(mo.predict ? mo.scan_lead_s : mo.keep_out_lead_s)
                                        : std::vector<std::vector<Eigen::Vector2d>>{};
  if (!footprints.empty()) {
    for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
      const float r = scan.ranges_m[i];
      if (!std::isfinite(r)) continue;
      const double a = scan.heading_rad + scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
      const Eigen::Vector2d end = scan.origin_m + static_cast<double>(r) * Eigen::Vector2d(std::cos(a), std::sin(a));
      for (const auto& f : footprints) {
        if (tracking::inside_polygon(f, end) ||
            tracking::distance_to_boundary(f, end) <= config_.moving.scan_margin_m) {
          scan.ranges_m[i] = std::numeric_limits<float>::quiet_NaN();
          break;
        }
      }
    }
  }
  map_->add_scan(scan);
  if (!result.refused) publish_tracks(t_s);
}

// Each moving confirmed track's box (at least min_extent_m each way), swept
// ahead along its velocity by lead_s, but never over the vessel
// itself: where the vessel lies in the sweep's lane ahead, the sweep ends a
// hull radius and a margin short of it, so that a plan can start there and
// leave the lane (the box itself always stays).
std::vector<std::vector<Eigen::Vector2d>> PlanningWorker::moving_footprints(double lead_s) const {
  std::vector<std::vector<Eigen::Vector2d>> out;
  const MovingObstacleConfig& c = config_.moving;
  const double clear_m = config_.planner.footprint.inflation_radius_m() + c.vessel_clear_m;
  for (const tracking::Track& t : tracker_.tracks()) {
    if (!t.confirmed || !t.moving) continue;
    const double length = std::max(t.length_m, c.min_extent_m);
    const double width = std::max(t.width_m, c.min_extent_m);
    const double speed = t.speed_mps();
    const Eigen::Vector2d along = speed > 0.0 ? Eigen::Vector2d(t.velocity_mps / speed)
                                              : Eigen::Vector2d(std::cos(t.heading_rad), std::sin(t.heading_rad));
    const Eigen::Vector2d across(-along.y(), along.x());
    double ahead = 0.5 * length + speed * lead_s;
    const double behind = 0.5 * length;
    const Eigen::Vector2d p = t.position_m;
    if (vessel_at_step_) {
      const Eigen::Vector2d v = Eigen::Vector2d(vessel_at_step_->x_m, vessel_at_step_->y_m) - p;
      const double s = v.dot(along);
      if (s > 0.0 && std::abs(v.dot(across)) < 0.5 * width + clear_m) {
        ahead = std::max(0.5 * length, std::min(ahead, s - clear_m));
      }
    }
    out.push_back({p + ahead * along + 0.5 * width * across, p + ahead * along - 0.5 * width * across,
                   p - behind * along - 0.5 * width * across, p - behind * along + 0.5 * width * across});
  }
  return out;
}

void PlanningWorker::publish_tracks(double t_s) {
  std::uint64_t confirmed = 0, moving = 0;
  for (const tracking::Track& t : tracker_.tracks()) {
    confirmed += t.confirmed ? 1 : 0;
    moving += t.confirmed && t.moving ? 1 : 0;
  }
  std::string rejections = tracker_.rejections().summary();
  const std::string extractor = extractor_.rejections().summary();
  if (rejections == "none") {
    rejections = extractor;
  } else if (extractor != "none") {
    rejections += ", " + extractor;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ++tracks_.version;
  tracks_.t_s = t_s;
  tracks_.tracks = tracker_.tracks();
  tracks_.rejections = std::move(rejections);
  stats_.tracks = tracks_.tracks.size();
  stats_.confirmed_tracks = confirmed;
  stats_.moving_tracks = moving;
}

namespace {

// The index of the sample closest to `p` (0 without one).
std::size_t closest_sample(const std::vector<Pose2>& samples, const std::optional<Pose2>& p) {
  std::size_t from = 0;
  if (!p) return from;
  double best = 1e18;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double d = std::hypot(samples[i].x_m - p->x_m, samples[i].y_m - p->y_m);
    if (d < best) {
      best = d;
      from = i;
    }
  }
  return from;
}

}  // namespace

double PlanningWorker::remaining_path_distance_m() const {
  double closest = std::numeric_limits<double>::infinity();
  if (!current_ || !current_->result.ok()) return closest;
  const auto samples = current_->result.path.sample(config_.path_check_spacing_m);
  for (std::size_t i = closest_sample(samples, vessel_); i < samples.size(); ++i) {
    closest = std::min(closest, map_->distance_field().distance(samples[i].x_m, samples[i].y_m));
  }
  return closest;
}

std::vector<PredictedVessel> PlanningWorker::predicted_vessels(double t_s) const {
  std::vector<PredictedVessel> out;
  const MovingObstacleConfig& c = config_.moving;
  // At the plan's start (its covariance grown to then), or at the newest frame's time.
  const std::vector<tracking::Track> tracks =
      t_s > tracker_.last_update_s() ? tracker_.predicted(t_s) : tracker_.tracks();
  for (const tracking::Track& t : tracks) {
    if (!t.confirmed || !t.moving) continue;
    PredictedVessel v;
    v.id = t.id;
    v.position_m = t.position_m;
    v.velocity_mps = t.velocity_mps;
    v.radius_m = 0.5 * std::hypot(std::max(t.length_m, c.min_extent_m), std::max(t.width_m, c.min_extent_m));
    // The standard deviation along the worst axis: the root of a 2 x 2
    // covariance's largest eigenvalue.
    const auto worst_sigma = [](const Eigen::Matrix2d& C) {
      return std::sqrt(std::max(0.0, 0.5 * (C.trace() + std::hypot(C(0, 0) - C(1, 1), 2.0 * C(0, 1)))));
    };
    v.position_sigma_m = worst_sigma(t.covariance.topLeftCorner<2, 2>());
    v.velocity_sigma_mps = worst_sigma(t.covariance.bottomRightCorner<2, 2>());
    out.push_back(v);
  }
  return out;
}

Traffic PlanningWorker::traffic_of(const PlanUpdate& plan) const { return traffic_of(plan.result, plan.vessels); }

Traffic PlanningWorker::traffic_of(const PlanResult& result, std::vector<PredictedVessel> vessels) const {
  const Traffic planned(config_.planner.traffic, config_.planner.footprint.inflation_radius_m());
  Traffic traffic = result.traffic_margin_spent ? planned.without_margin() : planned.relaxed();
  traffic.set(std::move(vessels));
  return traffic;
}

bool PlanningWorker::remaining_path_crossed_by_traffic() const {
  if (!current_ || !current_->result.ok()) return false;
  // Predicted from the newest frame, for the hull's pose now.
  const Traffic traffic = traffic_of(current_->result, predicted_vessels(-std::numeric_limits<double>::infinity()));
  if (traffic.empty()) return false;
  const auto samples = current_->result.path.sample(config_.path_check_spacing_m);
  const std::size_t from = closest_sample(samples, vessel_);
  const double speed = std::max(surge_mps_, 0.5 * config_.planner.planning_speed_mps);
  // A plan that escapes from inside a keep-out starts below zero: only a
  // margin smaller than where it starts is a vessel on the path.
  double floor_m = 0.0;
  for (std::size_t i = from; i < samples.size(); ++i) {
    const double t = static_cast<double>(i - from) * config_.path_check_spacing_m / speed;
    if (t > traffic.config().horizon_s) break;
    const double m = traffic.margin_m(Eigen::Vector2d(samples[i].x_m, samples[i].y_m), t);
    if (i == from) floor_m = std::min(0.0, m);
    if (m < floor_m - 1e-6) return true;
  }
  return false;
}

bool PlanningWorker::remaining_path_blocked() const {
  if (!current_ || !current_->result.ok()) return false;
  // Only what lies ahead of the vessel matters: from the closest sample on.
  const auto samples = current_->result.path.sample(config_.path_check_spacing_m);
  const std::size_t from = closest_sample(samples, vessel_);
  const core::DistanceField& field = map_->distance_field();
  const double radius_m = config_.planner.footprint.inflation_radius_m();
  for (std::size_t i = from; i < samples.size(); ++i) {
    if (field.distance(samples[i].x_m, samples[i].y_m) < radius_m) return true;
  }
  return false;
}

void PlanningWorker::apply_new_area() {
  std::optional<OperatingArea> area;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    area.swap(new_area_);
    if (area) config_.area = *area;
  }
  if (!area) return;
  planner_.reset();
  map_ = std::make_unique<ObstacleMap>(area->x_min_m, area->x_max_m, area->y_min_m, area->y_max_m, config_.map);
  make_planners();
  current_.reset();
  last_failed_ = false;
}

void PlanningWorker::make_planners() {
  planner_ = std::make_unique<PathPlanner>(map_->distance_field(), model_, config_.planner);
}

void PlanningWorker::step() {
  apply_new_area();
  std::deque<CloudInput> clouds;
  std::deque<ScanInput> scans;
  std::optional<Pose2> vessel;
  double surge = 0.0;
  std::optional<PlanStart> plan_start;
  std::optional<std::pair<std::uint32_t, PlanGoal>> goal;
  bool goal_changed = false;
  std::string replan_reason, speed_reason;
  double speed_limit = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    clouds.swap(clouds_);
    scans.swap(scans_);
    vessel = vessel_;
    surge = surge_mps_;
    plan_start = plan_start_;
    goal = goal_;
    // A new goal is consumed only once there is a vessel state to plan from.
    goal_changed = goal_changed_ && vessel_.has_value();
    if (goal_changed) goal_changed_ = false;
    if (vessel_.has_value()) replan_reason.swap(replan_reason_);
    if (vessel_.has_value()) speed_reason.swap(speed_limit_reason_);
    // The slower of the goal's speed and the limit (the UAV lost).
    speed_limit = std::min(speed_limit_mps_, goal_cruise_mps_);
  }
  vessel_at_step_ = vessel;
  if (config_.moving.enabled) {
    // Into the tracker in time order (it refuses a frame older than the last).
    std::size_t ci = 0, si = 0;
    while (ci < clouds.size() || si < scans.size()) {
      const bool cloud_first = si == scans.size() || (ci < clouds.size() && clouds[ci].stamp_ns <= scans[si].stamp_ns);
      if (cloud_first) {
        take_cloud(clouds[ci++]);
      } else {
        take_scan(std::move(scans[si++]));
      }
    }
    if (config_.moving.keep_apart && (!clouds.empty() || !scans.empty())) {
      // Predicted, the vessels are the planner's traffic, not the map's.
      map_->set_moving_obstacles(config_.moving.predict ? std::vector<std::vector<Eigen::Vector2d>>{}
                                                        : moving_footprints(config_.moving.keep_out_lead_s));
    }
  } else {
    for (const auto& c : clouds) map_->add_cloud(c);
    for (const auto& s : scans) map_->add_scan(s);
  }
  for (const auto& c : clouds) newest_cloud_ns_ = std::max(newest_cloud_ns_, c.stamp_ns);
  const bool map_changed = map_->update_distance_field();
  if (map_changed) {
    planner_->map_changed();
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.clouds += clouds.size();
    stats_.scans += scans.size();
  }
  if (!goal || !vessel) {
    if (!goal) current_.reset();
    return;
  }

  if (goal_changed) {
    goal_has_plan_ = false;
    retry_after_map_changes_ = 1;
    last_failure_status_.reset();
  }
  std::uint64_t tracks_version = 0;  // the plan in force is checked against each new frame's predictions once
  {
    std::lock_guard<std::mutex> lock(mutex_);
    tracks_version = tracks_.version;
  }
  // A vessel on the plan in force is checked for at each new frame of
  // tracks, after a failed attempt too: the failure's back-off below is for
  // the map, and a plan kept after a failure may still be sailing into a
  // vessel that the next attempt, from closer, gets round.
  const auto vessel_on_path = [&] {
    return tracks_version != traffic_checked_version_ && config_.moving.enabled && config_.moving.predict &&
           remaining_path_crossed_by_traffic();
  };
  std::string trigger;
  if (goal_changed) {
    trigger = "new goal";
  } else if (map_changed && last_failed_) {
    // After a failed attempt the map changes with every cloud; the same
    // failure again makes the worker wait for more changes (1, 2, 4 ... up
    // to max_retry_map_changes) before it tries again: a failure settles.
    if (++map_changes_since_failure_ >= retry_after_map_changes_) {
      trigger = "map changed";
    } else if (vessel_on_path()) {
      trigger = "vessel on path";
    }
  } else if (map_changed && remaining_path_blocked()) {
    trigger = "obstacle on path";
  } else if (vessel_on_path()) {
    trigger = "vessel on path";
  } else if (!replan_reason.empty()) {
    trigger = replan_reason;
    plan_start.reset();  // from where the hull is
  } else if (!speed_reason.empty() && !last_failed_) {
    trigger = speed_reason;
  }
  traffic_checked_version_ = tracks_version;
  if (trigger.empty()) return;
  // Until a plan for this goal is found, each attempt is for the new goal
  // (whatever woke the worker: a map change after a failed first attempt, say).
  if (!goal_has_plan_) trigger = "new goal";

  // The vessels where they will be when the plan starts.
  const std::vector<PredictedVessel> vessels =
      config_.moving.enabled && config_.moving.predict
          ? predicted_vessels(plan_start ? plan_start->time_s : -std::numeric_limits<double>::infinity())
          : std::vector<PredictedVessel>{};
  PlanRequest request;
  request.start = plan_start ? plan_start->pose : *vessel;
  request.start_speed_mps = std::max(0.0, plan_start ? plan_start->surge_mps : surge);
  request.goal = goal->second;
  request.max_speed_mps = speed_limit;
  request.vessels = vessels;
  PlanUpdate update;
  if (plan_start) update.start_time_s = plan_start->time_s;
  planning_ = true;
  update.goal_id = goal->first;
  update.trigger = trigger;
  update.result = planner_->plan(request);
  update.vessels = vessels;
  // Only a plan found gets an id (0: an attempt that failed), so the ids
  // published and commanded have no gaps.
  if (update.result.ok()) {
    update.plan_id = next_plan_id_++;
    goal_has_plan_ = true;
  }
  update.map_stamp_ns = newest_cloud_ns_;
  update.clearance_min_m = map_->distance_field().max_distance_m();
  for (const auto& p : update.result.path.sample(config_.path_check_spacing_m)) {
    update.clearance_min_m = std::min(update.clearance_min_m, map_->distance_field().distance(p.x_m, p.y_m));
  }
  last_failed_ = !update.result.ok();
  if (last_failed_) {
    const bool same_failure = update.result.status == last_failure_status_;
    retry_after_map_changes_ = same_failure ? std::min(2 * retry_after_map_changes_, config_.max_retry_map_changes) : 1;
    last_failure_status_ = update.result.status;
  } else {
    retry_after_map_changes_ = 1;
    last_failure_status_.reset();
  }
  map_changes_since_failure_ = 0;
  const bool to_optimise = !last_failed_ && config_.optimise && update.result.trajectory.size() >= 2;
  if (to_optimise && !async_optimiser_) {
    optimise(update, map_->distance_field());
    count_optimisation(*update.optimised);
  }
  // A failed replan keeps the plan before it (for the blocked check too)
  // while that plan's rest still clears the hull.
  const bool same_goal = current_ && current_->result.ok() && current_->goal_id == update.goal_id;
  if (last_failed_ && same_goal && remaining_path_distance_m() >= config_.planner.footprint.half_width_m) {
    update.previous_still_clear = true;
  } else {
    current_ = update;
  }
  // The initial trajectory goes out at once; the optimiser gets the plan
  // (replacing one it has not started) with a copy of this map.
  std::shared_ptr<const core::DistanceField> field_copy;
  if (to_optimise && async_optimiser_) field_copy = std::make_shared<const core::DistanceField>(map_->distance_field());
  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.plans;
  if (last_failed_) ++stats_.failed_plans;
  stats_.last_plan_time_s = update.result.total_time_s;
  latest_plan_id_ = update.plan_id;
  if (field_copy) {
    update.optimisation_pending = true;
    job_ = OptimiserJob{update, std::move(field_copy)};
    optimising_ = true;
    job_ready_.notify_all();
  }
  mailbox_ = std::move(update);
  planning_ = false;
  plan_ready_.notify_all();
}

void PlanningWorker::optimise(PlanUpdate& update, const core::DistanceField& field) const {
  const TrajectoryPoint& p = update.result.trajectory.front();
  core::HullState x0;
  x0 << p.x_m, p.y_m, p.psi_rad, p.u_mps, p.v_mps, p.r_radps;
  TrajectoryOptimiser optimiser(model_, config_.optimiser);
  const Traffic traffic = traffic_of(update);
  if (!traffic.empty()) optimiser.set_traffic(&traffic);
  update.optimised =
      optimiser.optimise(update.result.trajectory, x0, &field, config_.planner.footprint.inflation_radius_m());
  update.optimisation_pending = false;
}

void PlanningWorker::count_optimisation(const OptimiserResult& result) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.optimisations;
  if (!result.ok()) ++stats_.failed_optimisations;
  stats_.last_optimisation_time_s = result.solve_time_s;
}

void PlanningWorker::optimiser_loop() {
  for (;;) {
    OptimiserJob job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      job_ready_.wait(lock, [&] { return stop_ || job_.has_value(); });
      if (stop_) return;
      job = std::move(*job_);
      job_.reset();
    }
    optimise(job.update, *job.field);
    count_optimisation(*job.update.optimised);
    std::lock_guard<std::mutex> lock(mutex_);
    // A newer plan was handed out meanwhile: this one is not tracked any more.
    if (job.update.plan_id == latest_plan_id_) {
      // Its initial update may still be in the mailbox: this one carries both.
      mailbox_ = std::move(job.update);
      plan_ready_.notify_all();
    }
    if (!job_) optimising_ = false;
  }
}

void PlanningWorker::loop() {
  // Mapping work comes in bursts; a short wait keeps latency low without spinning.
  constexpr auto kIdleWait = std::chrono::milliseconds(50);
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait_for(lock, kIdleWait, [&] {
        return stop_ || !clouds_.empty() || !scans_.empty() || goal_changed_ || !replan_reason_.empty() ||
               !speed_limit_reason_.empty();
      });
      if (stop_) return;
    }
    step();
  }
}

}  // namespace tandem::usv
