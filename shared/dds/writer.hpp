// Typed RAII DataWriter: Writer<msg::VesselState> w(participant, topics::kVesselState).
// A reader asking for QoS this writer does not offer is counted
// (incompatible_qos() and the participant's incompatible_qos_count()) and
// logged as a warning.
#pragma once

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>

#include "shared/dds/participant.hpp"

namespace tandem::dds {

// Tandem's messages carry a Header; PX4's (px4_topics.hpp) do not.
template <class Msg, class = void>
struct HasHeader : std::false_type {};
template <class Msg>
struct HasHeader<Msg, std::void_t<decltype(std::declval<Msg&>().header())>> : std::true_type {};

template <class Msg>
class Writer {
 public:
  Writer(Participant& participant, const Topic<Msg>& topic)
      : participant_(participant), topic_name_(topic.name), listener_(*this) {
    writer_ = participant.publisher()->create_datawriter(
        participant.topic(topic), writer_qos(topic.qos, participant.config().qos), &listener_,
        eprosima::fastdds::dds::StatusMask::offered_incompatible_qos());
    if (writer_ == nullptr) {
      throw DdsError(std::string("cannot create a writer for ") + topic.name);
    }
  }
  ~Writer() {
    writer_->set_listener(nullptr);
    participant_.publisher()->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Publishes `sample`, numbering it: header().sequence_number() is set here
  // and counts the samples actually accepted (no gaps from refused ones); a
  // message without a Header goes out as it is. Returns false when the
  // middleware refused the sample.
  bool write(Msg& sample) {
    if constexpr (HasHeader<Msg>::value) sample.header().sequence_number(sequence_);
    const bool accepted = writer_->write(&sample);
    if (accepted) ++sequence_;
    return accepted;
  }

  // Readers currently matched with this writer.
  int matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

  // Waits until at least `count` readers are matched; false on timeout.
  bool wait_for_readers(int count, std::chrono::milliseconds timeout) const {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (matched() < count) {
      if (std::chrono::steady_clock::now() > until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

  std::uint32_t written() const { return sequence_; }
  // Readers refused so far because they ask for QoS this writer does not offer.
  std::uint64_t incompatible_qos() const { return incompatible_qos_.load(std::memory_order_relaxed); }
  eprosima::fastdds::dds::DataWriter* native() { return writer_; }

 private:
  // Runs on the participant's listener thread.
  class Listener : public eprosima::fastdds::dds::DataWriterListener {
   public:
    explicit Listener(Writer& owner) : owner_(owner) {}
    void on_offered_incompatible_qos(eprosima::fastdds::dds::DataWriter*,
                                     const eprosima::fastdds::dds::OfferedIncompatibleQosStatus& s) override {
      const int count = s.total_count_change > 0 ? s.total_count_change : 1;
      owner_.incompatible_qos_.fetch_add(static_cast<std::uint64_t>(count), std::memory_order_relaxed);
      owner_.participant_.report_incompatible_qos(owner_.topic_name_, true, s.last_policy_id, count);
    }

   private:
    Writer& owner_;
  };

  Participant& participant_;
  std::string topic_name_;
  Listener listener_;
  std::atomic<std::uint64_t> incompatible_qos_{0};
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::uint32_t sequence_ = 0;
};

}  // namespace tandem::dds
