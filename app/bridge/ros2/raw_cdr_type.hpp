#pragma once
// A Cyclone DDS type whose samples are already-serialized CDR: the bytes robotd's recorder encoded
// (encapsulation header 00 01 00 00, XCDR1 little endian, as ROS 2 writes them) go onto the wire as
// they are, under the ROS 2 type name (`nav_msgs::msg::dds_::Odometry_`). This is what ROS 2's own
// rmw_cyclonedds does: its sertype carries serialized messages, not C structs. Cyclone 0.10's public
// API has no way to build its default sertype from an idlc descriptor outside dds_create_topic, nor
// to get that sertype back from a topic, so a serdata made from raw bytes needs a sertype of its own.
// Keyless (ROS 2 messages have no DDS keys); no XTypes type information, so a peer matches on topic
// and type name as it does with ROS 2 (Humble) nodes.
#include <dds/dds.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace robot::bridge::ros2 {

// What dds_write/dds_take see for this type (robotd uses dds_writecdr / dds_takecdr instead).
struct RawCdrSample {
  const std::uint8_t* data = nullptr;
  std::uint32_t size = 0;  // with the 4-byte encapsulation header
};

// A new sertype named type_name; dds_create_topic_sertype takes ownership of it.
struct ddsi_sertype* make_raw_cdr_sertype(const std::string& type_name);

// A serdata holding a copy of the serialized message (header included); null on a size over 4 GB.
// Its one reference goes to dds_writecdr.
struct ddsi_serdata* make_raw_cdr_serdata(const struct ddsi_sertype* type, const std::uint8_t* data, std::size_t size);

// The serialized bytes of a received serdata of this type (header included).
const std::uint8_t* raw_cdr_bytes(const struct ddsi_serdata* d, std::size_t& size);

}  // namespace robot::bridge::ros2
