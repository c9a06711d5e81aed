#include "cell/dds/profiles_check.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>
#include <sys/stat.h>
#include <tinyxml2.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>

#include "cell/core/config.hpp"
#include "cell/dds/topics.hpp"

namespace cell::dds {
namespace {

constexpr std::size_t kMaxProfilesBytes = 1 << 20;  // the cell's files are ~10 KiB

struct Needed {
  const char* kind;
  const char* name;
};
// Every profile a service asks for by name (participant.cpp, topics.hpp's qos names).
const Needed kNeeded[] = {
    {"participant", kParticipantProfile}, {"data_writer", qos::kStreamWriter},  {"data_reader", qos::kStreamReader},
    {"data_writer", qos::kCommandWriter}, {"data_reader", qos::kCommandReader}, {"data_writer", qos::kRequestWriter},
    {"data_reader", qos::kRequestReader}, {"data_writer", qos::kStatusWriter},  {"data_reader", qos::kStatusReader},
};

[[noreturn]] void fail(const std::string& origin, int line, const std::string& message) {
  throw ConfigError(origin + (line > 0 ? ":" + std::to_string(line) : "") + ": " + message);
}

std::string text_of(const tinyxml2::XMLElement* e) {
  const char* t = e->GetText();
  std::string s = t ? t : "";
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto end = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? "" : s.substr(b, end - b + 1);
}

bool is_named(const tinyxml2::XMLElement* e, const char* name) { return std::strcmp(e->Name(), name) == 0; }

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "none" : out;
}

// True for an address that is not a local binding: any, or multicast.
bool any_or_multicast(const std::string& address) {
  in_addr a4{};
  if (inet_pton(AF_INET, address.c_str(), &a4) == 1) {
    const uint32_t h = ntohl(a4.s_addr);
    return h == 0 || (h >> 28) == 0xe;
  }
  in6_addr a6{};
  if (inet_pton(AF_INET6, address.c_str(), &a6) == 1) return IN6_IS_ADDR_UNSPECIFIED(&a6) || IN6_IS_ADDR_MULTICAST(&a6);
  return false;
}

// The address as this host writes it (so that "::0001" matches "::1"), or "" if it is none.
std::string canonical_address(const std::string& address) {
  char buf[INET6_ADDRSTRLEN] = {};
  in_addr a4{};
  if (inet_pton(AF_INET, address.c_str(), &a4) == 1) return inet_ntop(AF_INET, &a4, buf, sizeof buf) ? buf : "";
  in6_addr a6{};
  if (inet_pton(AF_INET6, address.c_str(), &a6) == 1) return inet_ntop(AF_INET6, &a6, buf, sizeof buf) ? buf : "";
  return "";
}

void check_local_address(const std::string& origin, const tinyxml2::XMLElement* e, const std::string& what,
                         const HostInterfaces& host) {
  const std::string address = text_of(e);
  if (address.empty() || any_or_multicast(address)) return;
  const std::string canonical = canonical_address(address);
  if (canonical.empty())
    fail(origin, e->GetLineNum(),
         what + ": '" + address + "' is not a numeric IPv4 or IPv6 address" +
             (address.rfind("CELL_", 0) == 0 ? " (a placeholder of the template left unedited)" : "") +
             "; this host's addresses: " + joined(host.addresses));
  if (std::find(host.addresses.begin(), host.addresses.end(), canonical) == host.addresses.end())
    fail(origin, e->GetLineNum(),
         what + ": " + address + " is not an address of this host (" + joined(host.addresses) +
             "): Fast DDS would bind nothing and hear nothing");
}

// The participant's own unicast locators: everything under <rtps> but the remote ones
// (discovery servers, initial peers) and the multicast lists.
void check_locators(const std::string& origin, const tinyxml2::XMLElement* e, const HostInterfaces& host) {
  for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    const std::string name = c->Name();
    if (name == "discoveryServersList" || name == "initialPeersList" || name.find("Multicast") != std::string::npos)
      continue;
    if (name == "address") {
      check_local_address(origin, c, "participant '" + std::string(kParticipantProfile) + "': locator address", host);
      continue;
    }
    check_locators(origin, c, host);
  }
}

}  // namespace

HostInterfaces host_interfaces() {
  HostInterfaces out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return out;
  for (const ifaddrs* i = list; i; i = i->ifa_next) {
    if (i->ifa_name && std::find(out.names.begin(), out.names.end(), i->ifa_name) == out.names.end())
      out.names.push_back(i->ifa_name);
    if (!i->ifa_addr) continue;
    char buf[INET6_ADDRSTRLEN] = {};
    const void* a = nullptr;
    if (i->ifa_addr->sa_family == AF_INET)
      a = &reinterpret_cast<const sockaddr_in*>(i->ifa_addr)->sin_addr;
    else if (i->ifa_addr->sa_family == AF_INET6)
      a = &reinterpret_cast<const sockaddr_in6*>(i->ifa_addr)->sin6_addr;
    if (a && inet_ntop(i->ifa_addr->sa_family, a, buf, sizeof buf)) out.addresses.push_back(buf);
  }
  freeifaddrs(list);
  return out;
}

void check_profiles_text(const std::string& xml, const std::string& origin, const HostInterfaces& host) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    fail(origin, doc.ErrorLineNum(),
         std::string("malformed XML (") + doc.ErrorName() +
             "); expected Fast DDS XML profiles, <dds><profiles>...</profiles></dds>");
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root) fail(origin, 0, "no XML element; expected <dds><profiles>...</profiles></dds>");
  // Fast DDS takes <dds> holding <profiles>, or <profiles> alone
  std::vector<const tinyxml2::XMLElement*> profiles;
  if (is_named(root, "profiles")) {
    profiles.push_back(root);
  } else if (is_named(root, "dds")) {
    for (const auto* p = root->FirstChildElement("profiles"); p; p = p->NextSiblingElement("profiles"))
      profiles.push_back(p);
  } else {
    fail(origin, root->GetLineNum(),
         "the root element is <" + std::string(root->Name()) + ">; expected <dds> (or <profiles>)");
  }
  if (profiles.empty()) fail(origin, root->GetLineNum(), "<dds> holds no <profiles>; the cell's QoS profiles go there");

  const tinyxml2::XMLElement* participant = nullptr;
  for (const auto& need : kNeeded) {
    const tinyxml2::XMLElement* found = nullptr;
    for (const auto* p : profiles)
      for (const auto* e = p->FirstChildElement(need.kind); e && !found; e = e->NextSiblingElement(need.kind))
        if (const char* n = e->Attribute("profile_name"); n && std::strcmp(n, need.name) == 0) found = e;
    if (!found) {
      std::string all;
      for (const auto& n : kNeeded) all += (all.empty() ? "" : ", ") + std::string(n.kind) + " '" + n.name + "'";
      fail(origin, 0,
           "no " + std::string(need.kind) + " profile '" + need.name + "'; the cell's services need: " + all);
    }
    if (std::strcmp(need.name, kParticipantProfile) == 0) participant = found;
  }

  // the transports the participant uses, by id, and their bindings
  std::vector<std::string> used;
  if (const auto* rtps = participant->FirstChildElement("rtps")) {
    if (const auto* user = rtps->FirstChildElement("userTransports"))
      for (const auto* t = user->FirstChildElement("transport_id"); t; t = t->NextSiblingElement("transport_id"))
        used.push_back(text_of(t));
    check_locators(origin, rtps, host);
  }
  std::vector<std::string> declared;
  for (const auto* p : profiles)
    for (const auto* ds = p->FirstChildElement("transport_descriptors"); ds;
         ds = ds->NextSiblingElement("transport_descriptors"))
      for (const auto* d = ds->FirstChildElement("transport_descriptor"); d;
           d = d->NextSiblingElement("transport_descriptor")) {
        const auto* id = d->FirstChildElement("transport_id");
        const std::string name = id ? text_of(id) : "";
        declared.push_back(name);
        if (std::find(used.begin(), used.end(), name) == used.end()) continue;
        const auto* white = d->FirstChildElement("interfaceWhiteList");
        if (!white) continue;
        const std::string what = "transport '" + name + "': interfaceWhiteList";
        for (const auto* a = white->FirstChildElement(); a; a = a->NextSiblingElement()) {
          if (is_named(a, "address")) {
            check_local_address(origin, a, what, host);
          } else if (is_named(a, "interface")) {
            const std::string n = text_of(a);
            if (std::find(host.names.begin(), host.names.end(), n) == host.names.end())
              fail(origin, a->GetLineNum(),
                   what + ": no interface '" + n + "' on this host (" + joined(host.names) + ")");
          }
        }
      }
  for (const auto& u : used)
    if (std::find(declared.begin(), declared.end(), u) == declared.end())
      fail(origin, 0,
           "participant '" + std::string(kParticipantProfile) + "' uses transport '" + u +
               "', which no <transport_descriptor> declares (declared: " + joined(declared) + ")");
}

namespace {

// Keeps Fast DDS's error log lines while a file loads, so that what Fast DDS refuses is
// reported with its own reason. Registered once, beside Fast DDS's own consumer.
class LoadErrors : public eprosima::fastdds::dds::LogConsumer {
 public:
  void Consume(const eprosima::fastdds::dds::Log::Entry& entry) override {
    if (!capturing.load() || entry.kind != eprosima::fastdds::dds::Log::Kind::Error) return;
    std::lock_guard<std::mutex> lock(mutex);
    if (first.empty()) first = entry.message;
  }
  static LoadErrors* instance() {
    static LoadErrors* self = [] {
      auto owned = std::make_unique<LoadErrors>();
      LoadErrors* raw = owned.get();
      eprosima::fastdds::dds::Log::RegisterConsumer(std::move(owned));  // Fast DDS owns it from now on
      return raw;
    }();
    return self;
  }
  std::atomic<bool> capturing{false};
  std::mutex mutex;
  std::string first;
};

}  // namespace

void load_profiles_checked(const std::string& path) {
  struct stat st {};
  if (path.empty()) throw ConfigError("DDS profiles: no file given");
  if (::stat(path.c_str(), &st) != 0)
    throw ConfigError(path + ": cannot read the DDS profiles file: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw ConfigError(path + ": not a regular file; expected the DDS XML profiles file");
  if (static_cast<std::size_t>(st.st_size) > kMaxProfilesBytes)
    throw ConfigError(path + ": larger than 1 MiB; a DDS profiles file is a few KiB of XML");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot read the DDS profiles file: " + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  check_profiles_text(text.str(), path, host_interfaces());

  LoadErrors* errors = LoadErrors::instance();
  {
    std::lock_guard<std::mutex> lock(errors->mutex);
    errors->first.clear();
  }
  errors->capturing = true;
  const auto rc = eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path);
  eprosima::fastdds::dds::Log::Flush();
  errors->capturing = false;
  if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    std::lock_guard<std::mutex> lock(errors->mutex);
    throw ConfigError(path + ": Fast DDS refused the profiles: " +
                      (errors->first.empty() ? std::string("(no reason given)") : errors->first) +
                      " (see Fast DDS's XML profiles reference for the elements and values allowed)");
  }
}

}  // namespace cell::dds
