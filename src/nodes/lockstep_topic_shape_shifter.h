#pragma once
/**
 * @file lockstep_topic_shape_shifter.h
 * @brief How a ShapeShifter subscriber (the lockstep recorder) takes a message handed over
 *        directly (lockstep_topic.h): serialized, with the publisher's type, md5 and definition,
 *        exactly what roscpp's intra-process path would give it.
 */
#include <cstring>
#include <vector>

#include <topic_tools/shape_shifter.h>

#include "lockstep_topic.h"

namespace aerial_phri {

template <>
struct LockstepConvert<topic_tools::ShapeShifter> {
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
};

}  // namespace aerial_phri
