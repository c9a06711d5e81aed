#pragma once
// A pass-through topic type: registered under any remote type name, its "deserialize"
// copies the serialized payload (encapsulation header included) as it travelled, and its
// "serialize" writes stored bytes back unchanged. Used to record, play and time topics
// without knowing their types.

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace cell::introspection {

/// One serialized sample: the CDR payload including its 4-byte encapsulation header.
struct RawSample {
  std::vector<uint8_t> bytes;
};

class RawPubSubType : public eprosima::fastdds::dds::TopicDataType {
 public:
  /// @param type_name the remote type's name (e.g. "cell::msg::Wrench")
  /// @param max_size initial payload size [bytes]; larger samples are reallocated
  explicit RawPubSubType(const std::string& type_name, uint32_t max_size = 4096);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5 = false) override;
};

}  // namespace cell::introspection
