#include "cell/introspection/raw_type.hpp"

#include <cstring>

namespace cell::introspection {

using eprosima::fastrtps::rtps::SerializedPayload_t;

RawPubSubType::RawPubSubType(const std::string& type_name, uint32_t max_size) {
  setName(type_name.c_str());
  m_typeSize = max_size;
  m_isGetKeyDefined = false;
  // the type's description is the remote's business; never announce one of our own
  auto_fill_type_object(false);
  auto_fill_type_information(false);
}

bool RawPubSubType::serialize(void* data, SerializedPayload_t* payload) {
  const auto* s = static_cast<RawSample*>(data);
  if (s->bytes.size() < 4 || s->bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, s->bytes.data(), s->bytes.size());
  payload->length = static_cast<uint32_t>(s->bytes.size());
  // byte 1 of the encapsulation: 0x01 little endian, 0x00 big endian (CDR / PL_CDR)
  payload->encapsulation = (s->bytes[1] & 1) ? CDR_LE : CDR_BE;
  return true;
}

bool RawPubSubType::deserialize(SerializedPayload_t* payload, void* data) {
  auto* s = static_cast<RawSample*>(data);
  s->bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> RawPubSubType::getSerializedSizeProvider(void* data) {
  return [data]() { return static_cast<uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
}

void* RawPubSubType::createData() { return new RawSample(); }
void RawPubSubType::deleteData(void* data) { delete static_cast<RawSample*>(data); }

bool RawPubSubType::getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) { return false; }

}  // namespace cell::introspection
