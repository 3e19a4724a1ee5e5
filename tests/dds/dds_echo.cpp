// Test helper process: echoes every CameraFrame received on the ping topic back on the pong
// topic (reliable), until `count` frames were echoed or `timeout_s` passed.
// Usage: seal-dds-echo DOMAIN udp|shm COUNT TIMEOUT_S
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "dds_test_util.hpp"
#include "seal/agents/participant.hpp"

namespace fdds = eprosima::fastdds::dds;

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s DOMAIN udp|shm COUNT TIMEOUT_S\n", argv[0]);
    return 2;
  }
  seal::agents::ParticipantOptions o;
  o.domain_id = std::atoi(argv[1]);
  o.transport = seal::agents::parse_transport(argv[2]);
  o.name = "seal-dds-echo";
  const int count = std::atoi(argv[3]);
  const auto timeout = std::chrono::seconds(std::atoi(argv[4]));
  seal::agents::Participant p(o);
  const auto preset = seal::idl::default_preset(seal::idl::TopicKind::kReliable);
  auto* reader = p.make_reader(seal::idl::topics::kPing,
                               fdds::TypeSupport(new seal::idl::CameraFramePubSubType()), preset);
  auto* writer = p.make_writer(seal::idl::topics::kPong,
                               fdds::TypeSupport(new seal::idl::CameraFramePubSubType()), preset);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int echoed = 0;
  while (echoed < count && std::chrono::steady_clock::now() < deadline) {
    auto frame =
        seal::test::take_one<seal::idl::CameraFrame>(reader, std::chrono::milliseconds(200));
    if (!frame) continue;
    // The sender's pong reader may have met this writer on its side only: a volatile writer
    // sends nothing to a reader it meets after the write, so wait for the match here first.
    if (!seal::agents::wait_for_readers(writer, 1, std::chrono::milliseconds(10000))) {
      std::fprintf(stderr, "seal-dds-echo: no reader for the echo within 10 s\n");
      return 1;
    }
    writer->write(&*frame);
    ++echoed;
  }
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0));
  return echoed == count ? 0 : 1;
}
