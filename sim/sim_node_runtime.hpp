// Pieces of sim_node's loop that are not the wiring: the mission clock on
// simulated time and the camera publisher that renders off the simulation
// thread.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "shared/core/clock.hpp"
#include "shared/dds/writer.hpp"
#include "sim/sim_messages.hpp"
#include "sim/simulation.hpp"

namespace tandem::sim {

// The mission clock: wall time at start plus simulated time, so stamps read
// like wall time in real time and stay ordered in lockstep. sim_node sets
// the epoch again when its loop starts, so that in real time a stamp is the
// wall time of the moment it stands for (the other nodes compare stamps with
// their own wall clocks).
class SimulationClock final : public core::Clock {
 public:
  explicit SimulationClock(std::int64_t epoch_ns) : epoch_ns_(epoch_ns) {}
  std::int64_t now_ns() const override { return epoch_ns_.load() + sim_ns_.load(); }
  void set_sim_time(double t_s) { sim_ns_.store(core::seconds_to_ns(t_s)); }
  void set_epoch(std::int64_t epoch_ns) { epoch_ns_.store(epoch_ns); }

 private:
  std::atomic<std::int64_t> epoch_ns_;
  std::atomic<std::int64_t> sim_ns_{0};
};

// Renders camera frames off the simulation thread in real time (one frame in
// flight; a frame due while one renders is skipped and counted).
class CameraWorker {
 public:
  CameraWorker(const Simulation& simulation, dds::Writer<msg::CameraFrame>& writer, std::string vehicle_id)
      : sim_(simulation), writer_(writer), vehicle_id_(std::move(vehicle_id)), thread_([this] { loop(); }) {}
  ~CameraWorker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  // Returns false (and counts a skip) when the previous frame is still rendering.
  bool submit(WorldSnapshot snapshot, const Eigen::Isometry3d& pose, double t_s, std::uint64_t stamp_ns,
              std::uint64_t index) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (job_) {
      ++skipped_;
      return false;
    }
    job_ = Job{std::move(snapshot), pose, t_s, stamp_ns, index};
    wake_.notify_all();
    return true;
  }
  std::uint64_t published() const { return published_; }
  std::uint64_t skipped() const { return skipped_; }

 private:
  struct Job {
    WorldSnapshot snapshot;
    Eigen::Isometry3d pose;
    double t_s;
    std::uint64_t stamp_ns;
    std::uint64_t index;
  };
  void loop() {
    msg::CameraFrame frame;
    for (;;) {
      std::optional<Job> job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || job_.has_value(); });
        if (stop_) return;
        job = job_;
      }
      const RenderedFrame image =
          sim_.renderer().render(sim_.scenario().world, job->snapshot, job->pose, job->t_s, job->index);
      fill_camera_frame(image, sim_.camera_config(), job->pose, true, frame);
      frame.header().stamp_ns(job->stamp_ns);
      frame.header().frame_id("camera");
      frame.header().vehicle_id(vehicle_id_);
      writer_.write(frame);
      ++published_;
      std::lock_guard<std::mutex> lock(mutex_);
      job_.reset();
    }
  }
  const Simulation& sim_;
  dds::Writer<msg::CameraFrame>& writer_;
  std::string vehicle_id_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Job> job_;
  bool stop_ = false;
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> skipped_{0};
  std::thread thread_;  // last: starts after everything it uses exists
};

}  // namespace tandem::sim
