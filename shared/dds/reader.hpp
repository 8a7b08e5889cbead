// Typed RAII DataReader.
//
// Two ways to use it:
//  - with a callback: every valid sample is handed to it on the participant's
//    listener thread (keep it short; never create or delete entities there);
//  - without: poll with take(), or block with wait_for_data().
// A writer whose QoS this reader does not accept is counted (incompatible_qos()
// and the participant's incompatible_qos_count()) and logged as a warning.
#pragma once

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "shared/dds/participant.hpp"

namespace tandem::dds {

// Optional hooks for the reader's status changes (listener thread).
struct ReaderEvents {
  std::function<void(const eprosima::fastdds::dds::LivelinessChangedStatus&)> on_liveliness_changed;
  // A sample without data: an instance was disposed of or lost its writers.
  std::function<void(const eprosima::fastdds::dds::SampleInfo&)> on_instance_state;
};

template <class Msg>
class Reader {
 public:
  using Callback = std::function<void(const Msg&, const eprosima::fastdds::dds::SampleInfo&)>;

  Reader(Participant& participant, const Topic<Msg>& topic, Callback on_sample = {}, ReaderEvents events = {})
      : participant_(participant),
        topic_name_(topic.name),
        listener_(*this),
        on_sample_(std::move(on_sample)),
        events_(std::move(events)) {
    using eprosima::fastdds::dds::StatusMask;
    StatusMask mask = StatusMask::liveliness_changed();
    mask << StatusMask::requested_incompatible_qos();
    if (on_sample_) mask << StatusMask::data_available();
    reader_ = participant.subscriber()->create_datareader(
        participant.topic(topic), reader_qos(topic.qos, participant.config().qos), &listener_, mask);
    if (reader_ == nullptr) {
      throw DdsError(std::string("cannot create a reader for ") + topic.name);
    }
  }
  ~Reader() {
    reader_->set_listener(nullptr);
    participant_.subscriber()->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Takes the oldest unread sample into `out` (polling mode). Samples that
  // carry no data (instance state changes) are skipped.
  bool take(Msg& out, eprosima::fastdds::dds::SampleInfo* info_out = nullptr) {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        if (info_out) *info_out = info;
        return true;
      }
    }
    return false;
  }

  // Blocks until a sample is waiting or `timeout` passes; true when one is.
  bool wait_for_data(std::chrono::milliseconds timeout) {
    const auto secs = static_cast<double>(timeout.count()) / 1000.0;
    return reader_->wait_for_unread_message(eprosima::fastrtps::Duration_t(secs));
  }

  int matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

  bool wait_for_writers(int count, std::chrono::milliseconds timeout) const {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (matched() < count) {
      if (std::chrono::steady_clock::now() > until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

  // Writers refused so far because this reader does not accept their QoS.
  std::uint64_t incompatible_qos() const { return incompatible_qos_.load(std::memory_order_relaxed); }

  eprosima::fastdds::dds::DataReader* native() { return reader_; }

 private:
  class Listener : public eprosima::fastdds::dds::DataReaderListener {
   public:
    explicit Listener(Reader& owner) : owner_(owner) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      // Fast DDS may call this from the receive thread of each transport
      // (shared memory, UDP): one at a time, since sample_ is shared.
      std::lock_guard<std::mutex> lock(owner_.listener_mutex_);
      eprosima::fastdds::dds::SampleInfo info;
      while (reader->take_next_sample(&owner_.sample_, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) {
          if (owner_.events_.on_instance_state) owner_.events_.on_instance_state(info);
          continue;
        }
        owner_.on_sample_(owner_.sample_, info);
      }
    }
    void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::LivelinessChangedStatus& s) override {
      if (owner_.events_.on_liveliness_changed) owner_.events_.on_liveliness_changed(s);
    }
    void on_requested_incompatible_qos(eprosima::fastdds::dds::DataReader*,
                                       const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& s) override {
      const int count = s.total_count_change > 0 ? s.total_count_change : 1;
      owner_.incompatible_qos_.fetch_add(static_cast<std::uint64_t>(count), std::memory_order_relaxed);
      owner_.participant_.report_incompatible_qos(owner_.topic_name_, false, s.last_policy_id, count);
    }

   private:
    Reader& owner_;
  };

  Participant& participant_;
  std::string topic_name_;
  Listener listener_;
  std::atomic<std::uint64_t> incompatible_qos_{0};
  Callback on_sample_;
  ReaderEvents events_;
  std::mutex listener_mutex_;
  Msg sample_;  // reused by the listener: no allocation per sample once sized
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace tandem::dds
