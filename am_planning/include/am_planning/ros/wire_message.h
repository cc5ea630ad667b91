// The generic part of a hand-written, wire-compatible ROS 1 message (a stand-in for a
// message package that is not installed): the message traits and serializer gencpp would
// emit for a variable-size message with a header. ROS side only.
//
// The message struct lists its fields in wire order in a static member template
//   template <typename Stream, typename Self> static void wireFields(Stream& s, Self& m);
// (s.next(m.field) for each) and, at global namespace, the header declares
//   AM_WIRE_MESSAGE(ns::Type, "pkg/Type", kTypeMD5, 0x<first 16 hex>ULL, 0x<last 16 hex>ULL, kTypeDefinition)
// with the genmsg MD5 (as a string and split in two halves) and the full definition text.
#pragma once

#include <ros/message_traits.h>
#include <ros/serialization.h>

#include <cstdint>

/// The std_msgs/Header part of a definition text, exactly as gencpp appends it to the
/// definition of a message with a header (string literals: concatenate with the rest).
#define AM_WIRE_STD_MSGS_HEADER_DEFINITION \
  "================================================================================\n" \
  "MSG: std_msgs/Header\n" \
  "# Standard metadata for higher-level stamped data types.\n" \
  "# This is generally used to communicate timestamped data \n" \
  "# in a particular coordinate frame.\n" \
  "# \n" \
  "# sequence ID: consecutively increasing ID \n" \
  "uint32 seq\n" \
  "#Two-integer timestamp that is expressed as:\n" \
  "# * stamp.sec: seconds (stamp_secs) since epoch (in Python the variable is called 'secs')\n" \
  "# * stamp.nsec: nanoseconds since stamp_secs (in Python the variable is called 'nsecs')\n" \
  "# time-handling sugar is provided by the client library\n" \
  "time stamp\n" \
  "#Frame this data is associated with\n" \
  "string frame_id\n" \
  "\n"

#define AM_WIRE_MESSAGE(TYPE, DATATYPE, MD5, MD5_FIRST, MD5_LAST, DEFINITION)    \
  namespace ros {                                                                \
  namespace message_traits {                                                     \
  template <>                                                                    \
  struct IsFixedSize<TYPE> : FalseType {};                                       \
  template <>                                                                    \
  struct IsMessage<TYPE> : TrueType {};                                          \
  template <>                                                                    \
  struct HasHeader<TYPE> : TrueType {};                                          \
  template <>                                                                    \
  struct MD5Sum<TYPE> {                                                          \
    static const char* value() { return MD5; }                                   \
    static const char* value(const TYPE&) { return value(); }                    \
    static const uint64_t static_value1 = MD5_FIRST;                             \
    static const uint64_t static_value2 = MD5_LAST;                              \
  };                                                                             \
  template <>                                                                    \
  struct DataType<TYPE> {                                                        \
    static const char* value() { return DATATYPE; }                              \
    static const char* value(const TYPE&) { return value(); }                    \
  };                                                                             \
  template <>                                                                    \
  struct Definition<TYPE> {                                                      \
    static const char* value() { return DEFINITION; }                            \
    static const char* value(const TYPE&) { return value(); }                    \
  };                                                                             \
  }                                                                              \
  namespace serialization {                                                      \
  template <>                                                                    \
  struct Serializer<TYPE> {                                                      \
    template <typename Stream, typename T>                                       \
    inline static void allInOne(Stream& stream, T m) {                           \
      TYPE::wireFields(stream, m);                                               \
    }                                                                            \
    ROS_DECLARE_ALLINONE_SERIALIZER                                              \
  };                                                                             \
  }                                                                              \
  }
