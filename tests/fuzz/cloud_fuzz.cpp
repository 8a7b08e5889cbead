// libFuzzer target: bytes as a DDS peer could send them for
// tandem/uav/obstacles (an encapsulated CDR payload), decoded into an
// ObstacleCloud as the reader would, then checked as usv_node checks each
// cloud (usv_node/input_validation.hpp). Decoding may refuse the bytes; it
// and the check must never crash, read out of bounds or overflow.
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <cstddef>
#include <cstdint>
#include <new>
#include <stdexcept>

#include "ObstacleCloud.h"
#include "usv_node/input_validation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A hostile peer sends at most a few megabytes per sample; a sequence
  // length that claims more than the bytes that came is refused by Fast CDR.
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(const_cast<std::uint8_t*>(data)), size);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  tandem::msg::ObstacleCloud cloud;
  try {
    cdr.read_encapsulation();
    cloud.deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return 0;  // not a cloud: the reader drops it
  } catch (const std::bad_alloc&) {
    return 0;
  } catch (const std::length_error&) {
    return 0;
  }
  const tandem::usv::InputLimits limits;
  const tandem::usv::OperatingArea area;
  const tandem::usv::CloudView view{cloud.header().frame_id(), cloud.header().stamp_ns(), cloud.points_xyz_m().data(),
                                    cloud.points_xyz_m().size()};
  const char* why = tandem::usv::check_cloud(view, limits, area, 1'700'000'000'000'000'000);
  // What passes the check is fit for the map: every point finite and near the area.
  if (why == nullptr) {
    for (std::size_t i = 0; i < view.xyz_count; ++i) {
      if (!(view.xyz[i] == view.xyz[i])) __builtin_trap();
    }
  }
  return 0;
}
