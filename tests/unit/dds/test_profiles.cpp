// The DDS profiles the build generates (deploy/dds/CMakeLists.txt): every one carries the
// endpoint QoS of deploy/dds/endpoints.xml unchanged, and the file the services load by
// default is the generated one, whose QoS Fast DDS reads as endpoints.xml states it.
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include "cell/dds/participant.hpp"
#include "cell/dds/profiles_check.hpp"
#include "cell/dds/topics.hpp"

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::xmlparser::XMLP_ret;
using eprosima::fastrtps::xmlparser::XMLProfileManager;

namespace {

const std::string kDir = CELL_BUILD_PROFILES_DIR;
const std::vector<std::string> kGenerated = {"profiles.xml",
                                             "profiles-udp.xml",
                                             "profiles-discovery-server.xml",
                                             "profiles-discovery-server-host.xml",
                                             "profiles-secure.xml",
                                             "profiles-udp-secure.xml",
                                             "profiles-unicast-secure.xml"};

/// profile_name -> the element printed, for each <data_writer> and <data_reader> of a file
std::map<std::string, std::string> endpoint_profiles(const std::string& path, int* participants = nullptr) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS) << path << ": " << doc.ErrorStr();
  std::map<std::string, std::string> out;
  const tinyxml2::XMLElement* profiles = doc.RootElement() ? doc.RootElement()->FirstChildElement("profiles") : nullptr;
  EXPECT_NE(profiles, nullptr) << path << ": no <dds><profiles>";
  if (!profiles) return out;
  if (participants) *participants = 0;
  for (const tinyxml2::XMLElement* e = profiles->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string kind = e->Name();
    if (kind == "participant" && participants && e->Attribute("profile_name", cell::dds::kParticipantProfile))
      ++*participants;
    if (kind != "data_writer" && kind != "data_reader") continue;
    tinyxml2::XMLPrinter printer(nullptr, true);  // compact: layout does not count
    e->Accept(&printer);
    const char* name = e->Attribute("profile_name");
    EXPECT_NE(name, nullptr) << path << ": a <" << kind << "> without profile_name";
    if (name) {
      EXPECT_TRUE(out.emplace(kind + " " + name, printer.CStr()).second) << path << ": " << name << " twice";
    }
  }
  return out;
}

/// The text of <topic><historyQos><depth>, <qos><reliability><kind> or <qos><durability><kind>.
std::string text_at(const tinyxml2::XMLElement* e, std::initializer_list<const char*> path) {
  for (const char* step : path) e = e ? e->FirstChildElement(step) : nullptr;
  return e && e->GetText() ? e->GetText() : "";
}

TEST(GeneratedProfiles, EachCarriesTheEndpointQosOfEndpointsXmlUnchanged) {
  const auto expected = endpoint_profiles(CELL_ENDPOINTS_XML);
  ASSERT_EQ(expected.size(), 8u) << "endpoints.xml: a writer and a reader for streams, commands, requests, statuses";
  for (const auto& name : kGenerated) {
    int participants = 0;
    const auto got = endpoint_profiles(kDir + "/" + name, &participants);
    EXPECT_EQ(participants, 1) << name << ": the participant profile " << cell::dds::kParticipantProfile;
    EXPECT_EQ(got, expected) << name << " does not hold endpoints.xml's endpoint profiles as they are";
  }
}

TEST(GeneratedProfiles, TheServicesLoadTheGeneratedFileAndFastDdsReadsEndpointsXmlsQos) {
  unsetenv("FASTDDS_DEFAULT_PROFILES_FILE");
  const std::string path = cell::dds::default_profiles_path();
  // an installed cell (scripts/install) takes precedence over the build tree
  EXPECT_TRUE(path == kDir + "/profiles.xml" || path == CELL_INSTALLED_PROFILES_DIR "/profiles.xml") << path;
  ASSERT_NO_THROW(cell::dds::load_profiles_checked(kDir + "/profiles.xml"));

  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(CELL_ENDPOINTS_XML), tinyxml2::XML_SUCCESS);
  // what Fast DDS made of the profiles it loaded (the attributes a writer or reader is created with)
  int checked = 0;
  for (const tinyxml2::XMLElement* e = doc.RootElement()->FirstChildElement("profiles")->FirstChildElement(); e;
       e = e->NextSiblingElement()) {
    const std::string kind = e->Name(), name = e->Attribute("profile_name");
    const std::string reliability = text_at(e, {"qos", "reliability", "kind"});
    const std::string durability = text_at(e, {"qos", "durability", "kind"});
    const int depth = std::atoi(text_at(e, {"topic", "historyQos", "depth"}).c_str());
    fdds::ReliabilityQosPolicyKind rel;
    fdds::DurabilityQosPolicyKind dur;
    int32_t got_depth = 0;
    fdds::DataSharingKind sharing;
    if (kind == "data_writer") {
      eprosima::fastrtps::PublisherAttributes a;
      ASSERT_EQ(XMLProfileManager::fillPublisherAttributes(name, a), XMLP_ret::XML_OK) << name;
      rel = a.qos.m_reliability.kind, dur = a.qos.m_durability.kind, got_depth = a.topic.historyQos.depth;
      sharing = a.qos.data_sharing.kind();
    } else {
      eprosima::fastrtps::SubscriberAttributes a;
      ASSERT_EQ(XMLProfileManager::fillSubscriberAttributes(name, a), XMLP_ret::XML_OK) << name;
      rel = a.qos.m_reliability.kind, dur = a.qos.m_durability.kind, got_depth = a.topic.historyQos.depth;
      sharing = a.qos.data_sharing.kind();
    }
    EXPECT_EQ(rel == fdds::RELIABLE_RELIABILITY_QOS ? "RELIABLE" : "BEST_EFFORT", reliability) << name;
    EXPECT_EQ(dur == fdds::TRANSIENT_LOCAL_DURABILITY_QOS ? "TRANSIENT_LOCAL" : "VOLATILE", durability) << name;
    EXPECT_EQ(got_depth, depth) << name;
    EXPECT_EQ(sharing, fdds::DataSharingKind::OFF) << name << ": data sharing must be off (docs/middleware.md)";
    ++checked;
  }
  EXPECT_EQ(checked, 8);
  // the names the services ask for are among them
  eprosima::fastrtps::PublisherAttributes w;
  eprosima::fastrtps::SubscriberAttributes r;
  for (const char* n :
       {cell::qos::kStreamWriter, cell::qos::kCommandWriter, cell::qos::kRequestWriter, cell::qos::kStatusWriter})
    EXPECT_EQ(XMLProfileManager::fillPublisherAttributes(n, w), XMLP_ret::XML_OK) << n;
  for (const char* n :
       {cell::qos::kStreamReader, cell::qos::kCommandReader, cell::qos::kRequestReader, cell::qos::kStatusReader})
    EXPECT_EQ(XMLProfileManager::fillSubscriberAttributes(n, r), XMLP_ret::XML_OK) << n;
}

}  // namespace
