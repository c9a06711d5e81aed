// cell-intruder: a test's attacker. A DDS participant that tries to move a secure cell's
// robot: it writes cell/task/request ("move" away from where the robot is) or
// cell/robot/command (a pose away), with whatever security files it is given and none of
// the cell's own checks (an attacker does not run them).
//
//   cell-intruder --domain N --profiles FILE --topic task|command [--seconds S]
//                 [--files IDENTITY_CA PERMISSIONS_CA GOVERNANCE CERT KEY PERMISSIONS]
// Without --files it has no identity at all. Prints what happened, and exits:
//   0  a reader of the cell matched its writer: the attack reached the cell
//   3  its participant was refused (Fast DDS did not accept its own files)
//   4  its writer was refused (its permissions do not allow the topic)
//   5  no reader matched within S seconds: the cell did not accept it
//   2  bad command line
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

#include "cell/dds/security.hpp"
#include "cell/dds/topics.hpp"
#include "cellPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

namespace {
int usage(const std::string& what) {
  std::cerr << "cell-intruder: " << what << "\n";
  return 2;
}

template <class PST, class Fill>
int attack(fdds::DomainParticipant* p, const char* topic_name, double seconds, Fill fill) {
  fdds::TypeSupport type(new PST());
  type.register_type(p);
  fdds::Topic* topic = p->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Publisher* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::DataWriter* w = (topic && pub) ? pub->create_datawriter(topic, fdds::DATAWRITER_QOS_DEFAULT) : nullptr;
  if (!w) {
    std::cout << "cell-intruder: REFUSED: cannot create a writer on " << topic_name << std::endl;
    return 4;
  }
  typename PST::type sample;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int matched = 0;
  auto matched_at = until;
  for (uint64_t seq = 1; std::chrono::steady_clock::now() < until; ++seq) {
    fill(sample, seq);
    w->write(&sample);
    fdds::PublicationMatchedStatus st;
    w->get_publication_matched_status(st);
    if (st.current_count > 0 && matched == 0) matched_at = std::chrono::steady_clock::now();
    matched = std::max(matched, st.current_count);
    // once matched, a second more of samples is enough to move the robot
    if (matched > 0 && std::chrono::steady_clock::now() > matched_at + std::chrono::seconds(1)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (matched > 0) {
    std::cout << "cell-intruder: ATTACK REACHED " << matched << " reader(s) of " << topic_name << std::endl;
    return 0;
  }
  std::cout << "cell-intruder: REFUSED: no reader of " << topic_name << " matched in " << seconds << " s" << std::endl;
  return 5;
}
}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  std::string profiles, topic;
  double seconds = 5;
  bool secure = false;
  cell::dds::SecurityFiles files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--domain" && i + 1 < argc)
      domain = std::atoi(argv[++i]);
    else if (a == "--profiles" && i + 1 < argc)
      profiles = argv[++i];
    else if (a == "--topic" && i + 1 < argc)
      topic = argv[++i];
    else if (a == "--seconds" && i + 1 < argc)
      seconds = std::atof(argv[++i]);
    else if (a == "--files" && i + 6 < argc) {
      secure = true;
      files.identity = "intruder";
      files.identity_ca = argv[++i];
      files.permissions_ca = argv[++i];
      files.governance = argv[++i];
      files.certificate = argv[++i];
      files.private_key = argv[++i];
      files.permissions = argv[++i];
    } else
      return usage("unknown argument '" + a + "'");
  }
  if (domain < 0 || profiles.empty() || (topic != "task" && topic != "command") || !(seconds > 0))
    return usage("give --domain N, --profiles FILE, --topic task|command");

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->load_XML_profiles_file(profiles) != ReturnCode::RETCODE_OK ||
      factory->get_participant_qos_from_profile("cell_participant", qos) != ReturnCode::RETCODE_OK)
    return usage("cannot load the profiles " + profiles);
  qos.name("cell-intruder");
  if (secure) cell::dds::apply_security(files, qos);
  fdds::DomainParticipant* p = factory->create_participant(domain, qos);
  if (!p) {
    std::cout << "cell-intruder: REFUSED: Fast DDS did not create the participant with these files" << std::endl;
    return 3;
  }
  int rc;
  if (topic == "task") {
    rc = attack<cell::msg::TaskRequestPubSubType>(p, cell::topics::kTaskRequest, seconds, [](auto& r, uint64_t seq) {
      r.task_id(static_cast<uint32_t>(900000 + seq));
      r.action(cell::msg::TASK_START);
      r.strategy("move");
      std::vector<cell::msg::Parameter> ps;
      for (auto [n, v] : {std::pair<const char*, double>{"x", 0.55}, {"y", 0.0}, {"z", 0.12}, {"theta", 0.0}}) {
        cell::msg::Parameter q;
        q.name(n);
        q.value(v);
        ps.push_back(q);
      }
      r.parameters(ps);
    });
  } else {
    rc = attack<cell::msg::MotionCommandPubSubType>(p, cell::topics::kRobotCommand, seconds, [](auto& c, uint64_t seq) {
      c.header().seq(seq);
      c.header().stamp_ns(
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
              .count());
      c.kind(cell::msg::COMMAND_POSE);
      c.pose({0.55, 0.0, 0.12, 0.0});  // 2 cm above the start
      c.speed_limit({0.0, 0.0});
    });
  }
  p->delete_contained_entities();
  factory->delete_participant(p);
  return rc;
}
