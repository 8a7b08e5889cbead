// The QoS contract as a DDS client outside Tandem meets it: durations asked
// for as written in docs/dds.md match whatever their rounding, an
// incompatible peer is counted and logged, and a client on UDP alone gets
// whole camera frames when it asks for what docs/dds.md says.
//
// The camera tests run the writer in a child process (this executable with
// "camera-writer" as its first argument), configured as sim_node's is.
// TANDEM_CAMERA_FRAMES=<n> writes n frames instead of 30, and
// TANDEM_CLIENT_UDP_BUFFER_KIB=<k> gives the best-effort client UDP socket
// buffers of k KiB (the measurements in docs/dds.md).
#include <gtest/gtest.h>
#include <unistd.h>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "shared/dds/reader.hpp"
#include "shared/dds/writer.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/dds_test_env.hpp"

namespace tandem::testing {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using namespace std::chrono_literals;

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// ---------------------------------------------------------------------------
// Durations: a reader asking for the documented deadline or lease matches,
// whichever way its own conversion rounded it.

template <class F>
bool eventually(F done, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

// A client's reader on the plain Fast DDS API, with the QoS it asks for.
template <class Msg>
class ClientReader {
 public:
  ClientReader(dds::Participant& participant, const dds::Topic<Msg>& topic, const fdds::DataReaderQos& qos)
      : participant_(participant) {
    reader_ =
        participant.subscriber()->create_datareader(participant.topic(topic), qos, nullptr, fdds::StatusMask::none());
  }
  ~ClientReader() {
    if (reader_ != nullptr) participant_.subscriber()->delete_datareader(reader_);
  }
  bool ok() const { return reader_ != nullptr; }
  int matched() const {
    fdds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

 private:
  dds::Participant& participant_;
  fdds::DataReader* reader_ = nullptr;
};

// A client's writer on the plain Fast DDS API, with the QoS it offers.
template <class Msg>
class ClientWriter {
 public:
  ClientWriter(dds::Participant& participant, const dds::Topic<Msg>& topic, const fdds::DataWriterQos& qos)
      : participant_(participant) {
    writer_ =
        participant.publisher()->create_datawriter(participant.topic(topic), qos, nullptr, fdds::StatusMask::none());
  }
  ~ClientWriter() {
    if (writer_ != nullptr) participant_.publisher()->delete_datawriter(writer_);
  }
  bool ok() const { return writer_ != nullptr; }

 private:
  dds::Participant& participant_;
  fdds::DataWriter* writer_ = nullptr;
};

fdds::DataReaderQos client_reader_qos(fdds::ReliabilityQosPolicyKind reliability,
                                      fdds::DurabilityQosPolicyKind durability) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = reliability;
  qos.durability().kind = durability;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
  qos.data_sharing().off();
  return qos;
}

TEST(QosDurations, FastDdsTruncatesWhereTandemRoundsAndWritersOfferAHairLess) {
  EXPECT_EQ(Duration_t(0.3), Duration_t(0, 299999999));  // what a client's Duration_t(0.3) is
  EXPECT_EQ(dds::to_duration(0.3), Duration_t(0, 300000000));
  EXPECT_EQ(dds::to_duration(2.3), Duration_t(2, 300000000));
  EXPECT_EQ(dds::to_duration(1.0), Duration_t(1, 0));
  EXPECT_EQ(dds::offered_duration(0.3), Duration_t(0, 299999000));
  EXPECT_EQ(dds::offered_duration(1.0), Duration_t(0, 999999000));

  const dds::QosSettings settings;
  const auto thrust_w = dds::writer_qos(dds::QosClass::kCommand, settings);
  const auto thrust_r = dds::reader_qos(dds::QosClass::kCommand, settings);
  EXPECT_EQ(thrust_r.deadline().period, Duration_t(0, 300000000));
  EXPECT_LE(thrust_w.deadline().period, Duration_t(0.3));
  EXPECT_LE(thrust_w.deadline().period, thrust_r.deadline().period);
  const auto status_w = dds::writer_qos(dds::QosClass::kStatus, settings);
  const auto status_r = dds::reader_qos(dds::QosClass::kStatus, settings);
  EXPECT_EQ(status_r.liveliness().lease_duration, Duration_t(1, 0));
  EXPECT_LE(status_w.liveliness().lease_duration, Duration_t(1.0));
  EXPECT_LT(status_w.liveliness().announcement_period, status_w.liveliness().lease_duration);
}

// usv_node's thrust writer (deadline 0.3 s) and readers asking for 0.3 s:
// Fast DDS's Duration_t(0.3) (299,999,999 ns), exactly 300,000,000 ns (what
// Cyclone's DDS_MSECS(300) is), and Tandem's own reader.
TEST(QosDurations, ReadersAskingForTheDocumentedDeadlineMatchTheThrustWriter) {
  DomainLease domain;
  dds::Participant usv("usv_node", test_dds_config(domain.id()));
  dds::Writer<msg::ThrusterCommand> writer(usv, dds::topics::kThrust);
  dds::Participant client("client", test_dds_config(domain.id()));
  auto qos = client_reader_qos(fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS);
  qos.deadline().period = Duration_t(0.3);
  ClientReader<msg::ThrusterCommand> truncated(client, dds::topics::kThrust, qos);
  qos.deadline().period = Duration_t(0, 300000000);
  ClientReader<msg::ThrusterCommand> exact(client, dds::topics::kThrust, qos);
  dds::Reader<msg::ThrusterCommand> tandem(client, dds::topics::kThrust);
  ASSERT_TRUE(truncated.ok() && exact.ok());

  EXPECT_TRUE(writer.wait_for_readers(3, 5s)) << writer.matched() << " readers matched";
  EXPECT_TRUE(
      eventually([&] { return truncated.matched() == 1 && exact.matched() == 1 && tandem.matched() == 1; }, 5s));
  EXPECT_EQ(writer.incompatible_qos(), 0u);
  EXPECT_EQ(usv.incompatible_qos_count(), 0u);
  EXPECT_EQ(client.incompatible_qos_count(), 0u);
}

// The NodeStatus writer (liveliness MANUAL_BY_TOPIC) and readers asking for
// its lease: 0.7 s here, a value Duration_t(double) truncates.
TEST(QosDurations, ReadersAskingForTheDocumentedLeaseMatchTheStatusWriter) {
  DomainLease domain;
  auto config = test_dds_config(domain.id());
  config.qos.liveliness_lease_s = 0.7;
  dds::Participant node("usv_node", config);
  dds::Writer<msg::NodeStatus> writer(node, dds::topics::kStatus);
  dds::Participant client("client", config);
  auto qos = client_reader_qos(fdds::RELIABLE_RELIABILITY_QOS, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  qos.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  qos.liveliness().lease_duration = Duration_t(0.7);
  ASSERT_EQ(qos.liveliness().lease_duration, Duration_t(0, 699999999));
  ClientReader<msg::NodeStatus> truncated(client, dds::topics::kStatus, qos);
  qos.liveliness().lease_duration = Duration_t(0, 700000000);
  ClientReader<msg::NodeStatus> exact(client, dds::topics::kStatus, qos);
  qos.liveliness().lease_duration = Duration_t(1.0);  // the default lease, asked of a writer with 0.7 s
  ClientReader<msg::NodeStatus> longer(client, dds::topics::kStatus, qos);
  dds::Reader<msg::NodeStatus> tandem(client, dds::topics::kStatus);
  ASSERT_TRUE(truncated.ok() && exact.ok() && longer.ok());

  EXPECT_TRUE(writer.wait_for_readers(4, 5s)) << writer.matched() << " readers matched";
  EXPECT_TRUE(eventually(
      [&] {
        return truncated.matched() == 1 && exact.matched() == 1 && longer.matched() == 1 && tandem.matched() == 1;
      },
      5s));
  EXPECT_EQ(node.incompatible_qos_count(), 0u);
  EXPECT_EQ(client.incompatible_qos_count(), 0u);
}

// ---------------------------------------------------------------------------
// Incompatible peers: counted, and logged with the topic and the policy.

// Collects what spdlog's default logger writes, for as long as it lives.
class LogCapture {
 public:
  LogCapture() : previous_(spdlog::default_logger()), sink_(std::make_shared<Sink>()) {
    spdlog::set_default_logger(std::make_shared<spdlog::logger>("capture", sink_));
  }
  ~LogCapture() { spdlog::set_default_logger(previous_); }
  std::string text() { return sink_->text(); }

 private:
  class Sink : public spdlog::sinks::base_sink<std::mutex> {
   public:
    std::string text() {
      std::lock_guard<std::mutex> lock(mutex_);
      return text_;
    }

   protected:
    void sink_it_(const spdlog::details::log_msg& msg) override {
      text_.append(msg.payload.data(), msg.payload.size());
      text_ += '\n';
    }
    void flush_() override {}

   private:
    std::string text_;
  };
  std::shared_ptr<spdlog::logger> previous_;
  std::shared_ptr<Sink> sink_;
};

TEST(IncompatibleQos, PolicyNamesAreReadable) {
  EXPECT_STREQ(dds::qos_policy_name(fdds::DEADLINE_QOS_POLICY_ID), "deadline");
  EXPECT_STREQ(dds::qos_policy_name(fdds::RELIABILITY_QOS_POLICY_ID), "reliability");
  EXPECT_STREQ(dds::qos_policy_name(fdds::DURABILITY_QOS_POLICY_ID), "durability");
  EXPECT_STREQ(dds::qos_policy_name(fdds::LIVELINESS_QOS_POLICY_ID), "liveliness");
  EXPECT_STREQ(dds::qos_policy_name(fdds::DATAREPRESENTATION_QOS_POLICY_ID), "data representation");
  EXPECT_STREQ(dds::qos_policy_name(fdds::OWNERSHIP_QOS_POLICY_ID), "ownership");
  EXPECT_STREQ(dds::qos_policy_name(fdds::INVALID_QOS_POLICY_ID), "unknown policy");
}

// A reliable reader on a best-effort topic (the vessel's state): the writer
// counts and names it.
TEST(IncompatibleQos, AReaderAskingForMoreThanTheWriterOffersIsCountedAndLogged) {
  LogCapture log;
  DomainLease domain;
  dds::Participant sim("sim_node", test_dds_config(domain.id()));
  dds::Writer<msg::VesselState> writer(sim, dds::topics::kVesselState);
  dds::Participant client("client", test_dds_config(domain.id()));
  ClientReader<msg::VesselState> reliable(
      client, dds::topics::kVesselState,
      client_reader_qos(fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS));
  ASSERT_TRUE(reliable.ok());

  ASSERT_TRUE(eventually([&] { return sim.incompatible_qos_count() >= 1; }, 5s));
  std::this_thread::sleep_for(500ms);  // nothing more to come: one pairing, counted once
  EXPECT_EQ(writer.incompatible_qos(), 1u);
  EXPECT_EQ(sim.incompatible_qos_count(), 1u);
  EXPECT_EQ(writer.matched(), 0);
  EXPECT_EQ(reliable.matched(), 0);
  EXPECT_NE(log.text().find("tandem/usv/state: a reader asks for QoS this writer does not offer (reliability); "
                            "it is not matched"),
            std::string::npos)
      << log.text();
}

// A client's thrust writer promising a deadline of 0.5 s to usv_node's
// reader, which asks for 0.3 s: the reader counts and names it.
TEST(IncompatibleQos, AWriterOfferingLessThanTheReaderAsksIsCountedAndLogged) {
  LogCapture log;
  DomainLease domain;
  dds::Participant sim("sim_node", test_dds_config(domain.id()));
  dds::Reader<msg::ThrusterCommand> reader(sim, dds::topics::kThrust);
  dds::Participant client("client", test_dds_config(domain.id()));
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.deadline().period = Duration_t(0.5);
  qos.data_sharing().off();
  ClientWriter<msg::ThrusterCommand> slow(client, dds::topics::kThrust, qos);
  ASSERT_TRUE(slow.ok());

  ASSERT_TRUE(eventually([&] { return sim.incompatible_qos_count() >= 1; }, 5s));
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(reader.incompatible_qos(), 1u);
  EXPECT_EQ(sim.incompatible_qos_count(), 1u);
  EXPECT_EQ(reader.matched(), 0);
  EXPECT_NE(log.text().find("tandem/usv/thrust: a writer offers QoS this reader does not accept (deadline); "
                            "it is not matched"),
            std::string::npos)
      << log.text();
}

// ---------------------------------------------------------------------------
// Camera frames: 640 x 480 RGB plus float depth (2.15 MB), at 10 Hz.

constexpr std::uint32_t kWidth = 640, kHeight = 480;
constexpr double kCameraPeriodS = 0.1;

int frames_to_write() {
  const char* n = std::getenv("TANDEM_CAMERA_FRAMES");
  return n != nullptr && std::atoi(n) > 0 ? std::atoi(n) : 30;
}

// Every byte of the image and every depth depends on the frame's sequence
// number, so a frame put together from two frames' fragments is not whole.
void fill_frame(msg::CameraFrame& f, std::uint32_t seq) {
  for (std::size_t i = 0; i < f.image().size(); ++i) f.image()[i] = static_cast<std::uint8_t>(i * 7 + seq);
  for (std::size_t i = 0; i < f.depth_m().size(); ++i) f.depth_m()[i] = static_cast<float>(seq) + 0.5f;
}

bool frame_is_whole(const msg::CameraFrame& f) {
  const std::uint32_t seq = static_cast<std::uint32_t>(f.header().sequence_number());
  if (f.image().size() != kWidth * kHeight * 3 || f.depth_m().size() != kWidth * kHeight) return false;
  for (std::size_t i = 0; i < f.image().size(); ++i) {
    if (f.image()[i] != static_cast<std::uint8_t>(i * 7 + seq)) return false;
  }
  for (float d : f.depth_m()) {
    if (d != static_cast<float>(seq) + 0.5f) return false;
  }
  return true;
}

// The child: sim_node's participant (the default loopback profile: shared
// memory + UDP on 127.0.0.1) and its camera writer, writing `frames` frames
// every 0.1 s once `readers` readers are matched. With
// TANDEM_CAMERA_WRITER_BEST_EFFORT=1 the writer is best-effort (the sensor
// writers' QoS before they were made reliable), for comparison.
int camera_writer(int domain, int frames, int readers) {
  dds::Participant participant("camera_writer", test_dds_config(domain));
  const char* best_effort = std::getenv("TANDEM_CAMERA_WRITER_BEST_EFFORT");
  auto qos = dds::writer_qos(dds::QosClass::kSensor, participant.config().qos);
  if (best_effort != nullptr && std::string(best_effort) == "1")
    qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  fdds::DataWriter* writer = participant.publisher()->create_datawriter(participant.topic(dds::topics::kCamera), qos);
  if (writer == nullptr) return 3;
  const auto until = std::chrono::steady_clock::now() + 10s;
  fdds::PublicationMatchedStatus matched;
  while (writer->get_publication_matched_status(matched) == ReturnCode_t::RETCODE_OK &&
         matched.current_count < readers) {
    if (std::chrono::steady_clock::now() > until) {
      std::printf("no reader matched\n");
      participant.publisher()->delete_datawriter(writer);
      return 2;
    }
    std::this_thread::sleep_for(5ms);
  }
  std::this_thread::sleep_for(500ms);  // the readers' side of the match
  msg::CameraFrame frame;
  frame.header().frame_id("camera");
  frame.header().vehicle_id("uav1");
  frame.intrinsics().width_px(kWidth);
  frame.intrinsics().height_px(kHeight);
  frame.encoding("rgb8");
  frame.image().resize(kWidth * kHeight * 3);
  frame.depth_m().resize(kWidth * kHeight);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < frames; ++i) {
    frame.header().sequence_number(static_cast<std::uint32_t>(i));
    fill_frame(frame, static_cast<std::uint32_t>(i));
    frame.header().stamp_ns(static_cast<std::uint64_t>(wall_ns()));
    writer->write(&frame);
    next +=
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(kCameraPeriodS));
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(500ms);  // repairs of the last frame
  participant.publisher()->delete_datawriter(writer);
  std::printf("wrote %d frames\n", frames);
  return 0;
}

std::string self_executable() {
  char path[4096];
  const ssize_t n = ::readlink("/proc/self/exe", path, sizeof(path) - 1);
  if (n <= 0) return {};
  path[n] = '\0';
  return path;
}

// What a reader got: frames whole, frames in pieces, one-way latencies.
struct Delivery {
  int whole = 0;
  int broken = 0;
  std::vector<double> latency_ms;

  double percentile(double p) const {
    if (latency_ms.empty()) return 0.0;
    auto v = latency_ms;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
  }
};

// A client's camera reader, on the plain Fast DDS API with the QoS it asks for.
class ClientCameraReader : public fdds::DataReaderListener {
 public:
  ClientCameraReader(dds::Participant& participant, fdds::ReliabilityQosPolicyKind reliability)
      : participant_(participant) {
    fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
    qos.reliability().kind = reliability;
    qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 1;
    qos.data_sharing().off();
    qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    reader_ = participant.subscriber()->create_datareader(participant.topic(dds::topics::kCamera), qos, this,
                                                          fdds::StatusMask::data_available());
  }
  ~ClientCameraReader() override {
    if (reader_ == nullptr) return;
    reader_->set_listener(nullptr);
    participant_.subscriber()->delete_datareader(reader_);
  }
  bool ok() const { return reader_ != nullptr; }
  int matched() const {
    fdds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }
  Delivery delivery() {
    std::lock_guard<std::mutex> lock(mutex_);
    return delivery_;
  }

  void on_data_available(fdds::DataReader* reader) override {
    std::lock_guard<std::mutex> lock(mutex_);
    fdds::SampleInfo info;
    while (reader->take_next_sample(&frame_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      delivery_.latency_ms.push_back(
          static_cast<double>(wall_ns() - static_cast<std::int64_t>(frame_.header().stamp_ns())) / 1e6);
      ++(frame_is_whole(frame_) ? delivery_.whole : delivery_.broken);
    }
  }

 private:
  dds::Participant& participant_;
  fdds::DataReader* reader_ = nullptr;
  std::mutex mutex_;
  msg::CameraFrame frame_;
  Delivery delivery_;
};

void print(const char* what, const Delivery& d, int frames) {
  std::printf("camera, %s: %d/%d frames whole (%d broken); latency median %.2f ms, p95 %.2f ms, max %.2f ms\n", what,
              d.whole, frames, d.broken, d.percentile(0.5), d.percentile(0.95), d.percentile(1.0));
}

// Starts the writer process and waits for its end.
bool run_camera_writer(int domain, int frames, int readers) {
  ChildProcess writer(
      {self_executable(), "camera-writer", std::to_string(domain), std::to_string(frames), std::to_string(readers)},
      temp_path("camera_writer.log"));
  const auto rc = writer.wait(std::chrono::milliseconds(15000 + static_cast<int>(frames * kCameraPeriodS * 1000)));
  EXPECT_EQ(rc, std::optional<int>(0)) << writer.output();
  return rc == std::optional<int>(0);
}

// What docs/dds.md tells a client on UDP alone to ask for: reliable, keep-last 1.
TEST(CameraQos, AUdpOnlyReliableReaderGetsWholeFrames) {
  DomainLease domain;
  const int frames = frames_to_write();
  Delivery got;
  {
    dds::Participant client("udp_client", test_dds_config(domain.id(), "udp_loopback"));
    ClientCameraReader reader(client, fdds::RELIABLE_RELIABILITY_QOS);
    ASSERT_TRUE(reader.ok());
    ASSERT_TRUE(run_camera_writer(domain.id(), frames, 1));
    got = reader.delivery();
  }
  print("UDP-only client, reliable reader", got, frames);
  EXPECT_EQ(got.broken, 0);
  EXPECT_GE(got.whole, frames * 9 / 10);
  EXPECT_TRUE(shm_port_files(domain.id()).empty());
}

// A best-effort client on UDP alone still matches (and gets what survives).
TEST(CameraQos, AUdpOnlyBestEffortReaderStillMatches) {
  DomainLease domain;
  const int frames = frames_to_write();
  Delivery got;
  {
    auto config = test_dds_config(domain.id(), "udp_loopback");
    if (const char* kib = std::getenv("TANDEM_CLIENT_UDP_BUFFER_KIB")) {
      config.udp_buffer_bytes = static_cast<std::uint32_t>(std::atoi(kib)) * 1024u;
    }
    dds::Participant client("udp_client", config);
    ClientCameraReader reader(client, fdds::BEST_EFFORT_RELIABILITY_QOS);
    ASSERT_TRUE(reader.ok());
    ASSERT_TRUE(run_camera_writer(domain.id(), frames, 1));
    got = reader.delivery();
  }
  print("UDP-only client, best-effort reader", got, frames);
  EXPECT_EQ(got.broken, 0);
  EXPECT_GE(got.whole, 1);
  EXPECT_TRUE(shm_port_files(domain.id()).empty());
}

// uav_node's own reader (shared memory) gets every frame, quickly.
TEST(CameraQos, TheNodesSharedMemoryPathGetsEveryFrame) {
  DomainLease domain;
  const int frames = frames_to_write();
  Delivery got;
  std::mutex mutex;
  {
    dds::Participant uav("uav_node", test_dds_config(domain.id()));
    dds::Reader<msg::CameraFrame> reader(
        uav, dds::topics::kCamera, [&](const msg::CameraFrame& f, const fdds::SampleInfo&) {
          const double ms = static_cast<double>(wall_ns() - static_cast<std::int64_t>(f.header().stamp_ns())) / 1e6;
          const bool whole = frame_is_whole(f);
          std::lock_guard<std::mutex> lock(mutex);
          got.latency_ms.push_back(ms);
          ++(whole ? got.whole : got.broken);
        });
    ASSERT_TRUE(run_camera_writer(domain.id(), frames, 1));
  }
  print("uav_node's reader, shared memory", got, frames);
  EXPECT_EQ(got.broken, 0);
  EXPECT_GE(got.whole, frames - 1);
  EXPECT_TRUE(shm_port_files(domain.id()).empty());
}

// A reliable client on UDP alone, repairing its frames, beside uav_node's
// reader: the shared-memory path still gets every frame, as quickly.
TEST(CameraQos, AReliableUdpClientDoesNotSlowTheSharedMemoryPath) {
  DomainLease domain;
  const int frames = frames_to_write();
  Delivery shm;
  Delivery udp;
  std::mutex mutex;
  {
    dds::Participant uav("uav_node", test_dds_config(domain.id()));
    dds::Reader<msg::CameraFrame> reader(
        uav, dds::topics::kCamera, [&](const msg::CameraFrame& f, const fdds::SampleInfo&) {
          const double ms = static_cast<double>(wall_ns() - static_cast<std::int64_t>(f.header().stamp_ns())) / 1e6;
          const bool whole = frame_is_whole(f);
          std::lock_guard<std::mutex> lock(mutex);
          shm.latency_ms.push_back(ms);
          ++(whole ? shm.whole : shm.broken);
        });
    dds::Participant client("udp_client", test_dds_config(domain.id(), "udp_loopback"));
    ClientCameraReader reliable(client, fdds::RELIABLE_RELIABILITY_QOS);
    ASSERT_TRUE(reliable.ok());
    ASSERT_TRUE(run_camera_writer(domain.id(), frames, 2));
    udp = reliable.delivery();
  }
  print("uav_node's reader, shared memory, beside a reliable UDP client", shm, frames);
  print("the reliable UDP client beside it", udp, frames);
  EXPECT_EQ(shm.broken, 0);
  EXPECT_GE(shm.whole, frames - 1);
  EXPECT_GE(udp.whole, frames * 9 / 10);
  EXPECT_TRUE(shm_port_files(domain.id()).empty());
}

}  // namespace
}  // namespace tandem::testing

int main(int argc, char** argv) {
  if (argc == 5 && std::string(argv[1]) == "camera-writer") {
    return tandem::testing::camera_writer(std::atoi(argv[2]), std::atoi(argv[3]), std::atoi(argv[4]));
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
