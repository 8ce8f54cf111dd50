#pragma once
/**
 * @file lockstep_topic_shape_shifter.h
 * @brief How a ShapeShifter subscriber (the lockstep recorder) takes a message handed over
 *        directly (lockstep_topic.h): serialized, with the publisher's type, md5 and definition,
 *        exactly what roscpp's intra-process path would give it.
 */
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <topic_tools/shape_shifter.h>

#include "lockstep_topic.h"

namespace aerial_phri {

/// Whether a message definition starts with a std_msgs/Header (its first field).
inline bool startsWithHeader(const std::string& definition) {
  std::istringstream lines(definition);
  std::string line;
  while (std::getline(lines, line)) {
    const size_t b = line.find_first_not_of(" \t");
    if (b == std::string::npos || line[b] == '#') continue;
    return line.compare(b, 14, "Header header") == 0 || line.compare(b, 24, "std_msgs/Header header") == 0;
  }
  return false;
}

/// The header stamp of a serialised message that starts with a std_msgs/Header (seq, stamp, ...).
inline ros::Time headerStamp(const topic_tools::ShapeShifter& m) {
  std::vector<uint8_t> buffer(m.size());
  ros::serialization::OStream out(buffer.data(), static_cast<uint32_t>(buffer.size()));
  m.write(out);
  ros::serialization::IStream in(buffer.data(), static_cast<uint32_t>(buffer.size()));
  uint32_t seq = 0;
  ros::Time stamp;
  in.next(seq);
  in.next(stamp);
  return stamp;
}

template <>
struct LockstepConvert<topic_tools::ShapeShifter> {
  // A new object per message: roscpp's copy is recognised by its stamp, its queue depth is free.
  static constexpr bool kSameObject = false;
  static boost::shared_ptr<topic_tools::ShapeShifter const> from(const LockstepMessage& m) {
    if (!m.serialize || !m.serialized_length) return {};
    const uint32_t n = m.serialized_length(m.msg.get());
    std::vector<uint8_t> buffer(n);
    m.serialize(m.msg.get(), buffer.data(), n);
    // roscpp writes its publication's sequence into a serialized message's header (the message
    // object keeps its own, usually 0): do the same, so a bag holds the same bytes either way.
    if (m.header_first && n >= sizeof(m.seq)) std::memcpy(buffer.data(), &m.seq, sizeof(m.seq));
    auto s = boost::make_shared<topic_tools::ShapeShifter>();
    s->morph(m.md5sum, m.datatype, m.definition, "0");
    ros::serialization::IStream in(buffer.data(), n);
    s->read(in);
    return s;
  }
  static bool convertedStamp(const topic_tools::ShapeShifter& m, ros::Time* stamp) {
    if (m.size() < 12 || !startsWithHeader(m.getMessageDefinition())) return false;
    *stamp = headerStamp(m);
    return true;
  }
};

}  // namespace aerial_phri
