#pragma once
/**
 * @file multirotor_sim_any_stamped.h
 * @brief A subscription type that accepts any message type starting with a std_msgs/Header and
 *        reads only its stamp: the simulator needs nothing else from a participant that answers
 *        on e.g. `wrench/estimate`. Same mechanism as topic_tools::ShapeShifter (md5 "*"): roscpp
 *        serialises for it, also within one nodelet manager, and deserialisation reads 12 bytes.
 */
#include <ros/message_traits.h>
#include <ros/serialization.h>
#include <ros/time.h>

#include "lockstep/lockstep_topic.h"

namespace aerial_phri {

struct AnyStamped {
  ros::Time stamp;
};

/// A message handed over directly (lockstep_topic.h): only its stamp, no serialization.
template <>
struct LockstepConvert<AnyStamped> {
  // A new object per message: roscpp's copy is recognised by its stamp, its queue depth is free.
  static constexpr bool kSameObject = false;
  static boost::shared_ptr<AnyStamped const> from(const LockstepMessage& m) {
    auto a = boost::make_shared<AnyStamped>();
    a->stamp = m.stamp;
    return a;
  }
  static bool convertedStamp(const AnyStamped& m, ros::Time* stamp) {
    *stamp = m.stamp;
    return true;
  }
};

}  // namespace aerial_phri

namespace ros {
namespace message_traits {
template <> struct IsMessage<aerial_phri::AnyStamped> : TrueType {};
template <> struct MD5Sum<aerial_phri::AnyStamped> {
  static const char* value() { return "*"; }
  static const char* value(const aerial_phri::AnyStamped&) { return value(); }
};
template <> struct DataType<aerial_phri::AnyStamped> {
  static const char* value() { return "*"; }
  static const char* value(const aerial_phri::AnyStamped&) { return value(); }
};
template <> struct Definition<aerial_phri::AnyStamped> {
  static const char* value() { return ""; }
  static const char* value(const aerial_phri::AnyStamped&) { return value(); }
};
}  // namespace message_traits

namespace serialization {
template <> struct Serializer<aerial_phri::AnyStamped> {
  template <typename Stream> inline static void read(Stream& stream, aerial_phri::AnyStamped& m) {
    uint32_t seq = 0;
    stream.next(seq);  // std_msgs/Header: seq, stamp, frame_id
    stream.next(m.stamp);
  }
  template <typename Stream> inline static void write(Stream&, const aerial_phri::AnyStamped&) {}
  inline static uint32_t serializedLength(const aerial_phri::AnyStamped&) { return 0; }
};
}  // namespace serialization
}  // namespace ros
