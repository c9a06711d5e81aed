#include "cell/introspection/graph.hpp"
#include "cell/dds/security.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastrtps/types/DynamicType.h>
#include <fastrtps/types/TypeObjectFactory.h>

#include <sstream>
#include <thread>

namespace cell::introspection {

namespace rtps = eprosima::fastrtps::rtps;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

namespace {

template <class T>
std::string str(const T& v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

bool is_hashed(const ftypes::TypeIdentifier& id) {
  return id._d() == ftypes::EK_COMPLETE || id._d() == ftypes::EK_MINIMAL;
}

template <class T>
std::vector<uint8_t> cdr_of(const T& v) {
  std::vector<uint8_t> buf(T::getCdrSerializedSize(v) + 64);
  eprosima::fastcdr::FastBuffer fb(reinterpret_cast<char*>(buf.data()), buf.size());
  eprosima::fastcdr::Cdr ser(fb, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  v.serialize(ser);
  buf.resize(ser.getSerializedDataLength());
  return buf;
}

template <class T>
bool from_cdr_of(const std::vector<uint8_t>& bytes, T& v) {
  if (bytes.empty()) return false;
  std::vector<uint8_t> copy(bytes);
  eprosima::fastcdr::FastBuffer fb(reinterpret_cast<char*>(copy.data()), copy.size());
  eprosima::fastcdr::Cdr deser(fb, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    v.deserialize(deser);
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

}  // namespace

std::vector<uint8_t> to_cdr(const ftypes::TypeIdentifier& v) { return cdr_of(v); }
std::vector<uint8_t> to_cdr(const ftypes::TypeObject& v) { return cdr_of(v); }
std::vector<uint8_t> to_cdr(const ftypes::TypeInformation& v) { return cdr_of(v); }
bool from_cdr(const std::vector<uint8_t>& b, ftypes::TypeIdentifier& v) { return from_cdr_of(b, v); }
bool from_cdr(const std::vector<uint8_t>& b, ftypes::TypeObject& v) { return from_cdr_of(b, v); }
bool from_cdr(const std::vector<uint8_t>& b, ftypes::TypeInformation& v) { return from_cdr_of(b, v); }

Graph::Graph(int domain, const std::string& name, const std::string& profiles_path) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(profiles_path) != ReturnCode::RETCODE_OK)
    throw IntrospectionError("cannot load the DDS profiles file '" + profiles_path + "'");
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile("cell_participant", qos) != ReturnCode::RETCODE_OK)
    throw IntrospectionError("the DDS profiles file '" + profiles_path +
                             "' has no participant profile 'cell_participant'");
  qos.name(name);
  // DDS-Security as every participant of the cell has it (CELL_SECURITY_DIR, CELL_IDENTITY)
  identity_ = cell::dds::configure_security(qos, profiles_path, name);
  // TypeLookup: the client completes remote types; the server lets others read the types
  // we publish (play). Fast DDS 2.9 has no XML for these, so they are set here.
  qos.wire_protocol().builtin.typelookup_config.use_client = true;
  qos.wire_protocol().builtin.typelookup_config.use_server = true;
  participant_ =
      factory->create_participant(static_cast<fdds::DomainId_t>(domain), qos, this, fdds::StatusMask::none());
  if (!participant_) throw IntrospectionError("cannot create a DDS participant on domain " + std::to_string(domain));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw IntrospectionError("cannot create a DDS publisher/subscriber");
  }
}

Graph::~Graph() {
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

void Graph::on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string prefix = str(info.info.m_guid.guidPrefix);
  switch (info.status) {
    case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT:
    case rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT:
      participants_[prefix] = info.info.m_participantName.to_string();
      break;
    case rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT:
    case rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT: {
      participants_.erase(prefix);
      for (auto it = endpoints_.begin(); it != endpoints_.end();) {
        if (it->first.rfind(prefix, 0) == 0)
          it = endpoints_.erase(it);
        else
          ++it;
      }
      break;
    }
    default:
      break;
  }
}

std::string Graph::participant_name(const rtps::GuidPrefix_t& prefix) const {
  auto it = participants_.find(str(prefix));
  return it == participants_.end() ? str(prefix) : it->second;
}

void Graph::on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string guid = str(info.info.guid());
  if (info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
    endpoints_.erase(guid);
    return;
  }
  Endpoint e;
  e.writer = true;
  e.topic = info.info.topicName().to_string();
  e.type_name = info.info.typeName().to_string();
  e.participant = participant_name(info.info.guid().guidPrefix);
  e.reliable = info.info.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  e.transient_local = info.info.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
  if (info.info.has_type_id() && info.info.has_type()) {
    e.type_id = std::make_shared<ftypes::TypeIdentifier>(info.info.type_id().m_type_identifier);
    e.type_obj = std::make_shared<ftypes::TypeObject>(info.info.type().m_type_object);
  }
  if (info.info.has_type_information() && info.info.type_information().assigned())
    e.type_info = std::make_shared<ftypes::TypeInformation>(info.info.type_information().type_information);
  endpoints_[guid] = std::move(e);
}

void Graph::on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string guid = str(info.info.guid());
  if (info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER) {
    endpoints_.erase(guid);
    return;
  }
  Endpoint e;
  e.topic = info.info.topicName().to_string();
  e.type_name = info.info.typeName().to_string();
  e.participant = participant_name(info.info.guid().guidPrefix);
  endpoints_[guid] = std::move(e);
}

// TypeLookup replies (and type objects seen in discovery): keep every complete type object,
// so that the types depending on it can be built.
void Graph::on_type_discovery(fdds::DomainParticipant*, const rtps::SampleIdentity&,
                              const eprosima::fastrtps::string_255&, const ftypes::TypeIdentifier* id,
                              const ftypes::TypeObject* obj, ftypes::DynamicType_ptr) {
  if (!id || !obj || obj->_d() != ftypes::EK_COMPLETE || !is_hashed(*id)) return;
  auto* f = ftypes::TypeObjectFactory::get_instance();
  if (f->get_type_object(id)) return;
  std::string name;
  const auto& c = obj->complete();
  switch (c._d()) {
    case ftypes::TK_STRUCTURE:
      name = c.struct_type().header().detail().type_name();
      break;
    case ftypes::TK_ENUM:
      name = c.enumerated_type().header().detail().type_name();
      break;
    case ftypes::TK_ALIAS:
      name = c.alias_type().header().detail().type_name();
      break;
    case ftypes::TK_UNION:
      name = c.union_type().header().detail().type_name();
      break;
    case ftypes::TK_BITMASK:
      name = c.bitmask_type().header().detail().type_name();
      break;
    default:
      return;
  }
  if (!name.empty()) f->add_type_object(name, id, obj);
}

std::vector<std::string> Graph::participants() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string own = str(participant_->guid().guidPrefix);
  std::vector<std::string> out;
  for (const auto& [prefix, name] : participants_)
    if (prefix != own) out.push_back(name);
  return out;
}

std::map<std::string, TopicInfo> Graph::topics() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string own = str(participant_->guid().guidPrefix);
  std::map<std::string, TopicInfo> out;
  for (const auto& [guid, e] : endpoints_) {
    if (guid.rfind(own, 0) == 0) continue;
    auto [it, fresh] = out.try_emplace(e.topic);
    TopicInfo& t = it->second;
    if (fresh) {
      t.name = e.topic;
      t.reliable = t.transient_local = true;
    }
    if (t.type_name.empty() || e.writer) t.type_name = e.type_name;
    if (e.writer) {
      ++t.writers;
      t.writer_participants.insert(e.participant);
      t.reliable = t.reliable && e.reliable;
      t.transient_local = t.transient_local && e.transient_local;
      if (e.type_obj) {
        t.type_object = true;
        t.type_id = e.type_id;
        t.type_obj = e.type_obj;
      }
      if (e.type_info) {
        t.type_information = true;
        t.type_info = e.type_info;
      }
    } else {
      ++t.readers;
      t.reader_participants.insert(e.participant);
    }
  }
  for (auto& [name, t] : out) {
    if (t.writers == 0) t.reliable = t.transient_local = false;
  }
  return out;
}

bool Graph::wait_for_writer(const std::string& topic, std::chrono::milliseconds timeout, TopicInfo& out) const {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (true) {
    auto all = topics();
    auto it = all.find(topic);
    // wait a little for the type description too: it comes with the same announcement
    if (it != all.end() && it->second.writers > 0) {
      out = it->second;
      return true;
    }
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::vector<ftypes::TypeIdentifier> Graph::missing_dependencies(const TopicInfo& t) const {
  auto* f = ftypes::TypeObjectFactory::get_instance();
  std::vector<ftypes::TypeIdentifier> missing;
  if (!t.type_info) return missing;
  const auto& complete = t.type_info->complete();
  const auto& deps =
      complete.dependent_typeids().empty() ? t.type_info->minimal().dependent_typeids() : complete.dependent_typeids();
  for (const auto& d : deps) {
    const ftypes::TypeIdentifier& id = d.type_id();
    if (is_hashed(id) && f->get_type_object(&id) == nullptr) missing.push_back(id);
  }
  // the top type itself, when only its TypeInformation came
  const ftypes::TypeIdentifier& top = complete.typeid_with_size().type_id();
  if (!t.type_obj && is_hashed(top) && f->get_type_object(&top) == nullptr) missing.push_back(top);
  return missing;
}

ResolvedType Graph::resolve(const TopicInfo& t, std::chrono::milliseconds timeout) {
  ResolvedType r;
  auto* f = ftypes::TypeObjectFactory::get_instance();
  if (!t.type_obj && !t.type_info) {
    r.error = "the writers of " + t.name + " announce neither a TypeObject nor a TypeInformation for " + t.type_name +
              " (type support generated without -typeobject?)";
    return r;
  }
  if (t.type_obj) f->add_type_object(t.type_name, t.type_id.get(), t.type_obj.get());
  r.source = "discovery";
  if (builtin_) r.source = "discovery + built-in types";
  // Fast DDS 2.9 builds a struct whose member types are unknown by silently dropping those
  // members (the samples would then be decoded at the wrong offsets): complete first.
  auto missing = missing_dependencies(t);
  if (!missing.empty() && t.type_info) {
    // ask the writer's TypeLookup server for the missing type objects; the replies land
    // in the TypeObjectFactory (register_remote_type would also register a type under
    // the topic's type name, which we register ourselves)
    ftypes::TypeIdentifierSeq ask(missing.begin(), missing.end());
    participant_->get_types(ask);
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (!missing_dependencies(t).empty() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    missing = missing_dependencies(t);
    if (missing.empty()) r.source = "discovery + TypeLookup";
  }
  if (!missing.empty() && builtin_) {
    builtin_();
    missing = missing_dependencies(t);
  }
  if (!missing.empty()) {
    r.error = "the type " + t.type_name + " of " + t.name + " depends on " + std::to_string(missing.size()) +
              " type(s) that its publisher did not provide (no TypeLookup server on its participant?)";
    return r;
  }
  const ftypes::TypeIdentifier* id = t.type_id.get();
  const ftypes::TypeObject* obj = t.type_obj.get();
  if (!obj) {
    id = &t.type_info->complete().typeid_with_size().type_id();
    obj = f->get_type_object(id);
  }
  r.type = f->build_dynamic_type(t.type_name, id, obj);
  if (!r.type) r.error = "cannot build a dynamic type for " + t.type_name + " from its type object";
  return r;
}

}  // namespace cell::introspection
