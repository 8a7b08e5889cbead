// Typed RAII DataWriter: Writer<msg::VesselState> w(participant, topics::kVesselState).
#pragma once

#include <fastdds/dds/publisher/DataWriter.hpp>

#include <chrono>
#include <cstdint>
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
  Writer(Participant& participant, const Topic<Msg>& topic) : participant_(participant) {
    writer_ = participant.publisher()->create_datawriter(participant.topic(topic),
                                                         writer_qos(topic.qos, participant.config().qos));
    if (writer_ == nullptr) {
      throw DdsError(std::string("cannot create a writer for ") + topic.name);
    }
  }
  ~Writer() { participant_.publisher()->delete_datawriter(writer_); }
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
  eprosima::fastdds::dds::DataWriter* native() { return writer_; }

 private:
  Participant& participant_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::uint32_t sequence_ = 0;
};

}  // namespace tandem::dds
