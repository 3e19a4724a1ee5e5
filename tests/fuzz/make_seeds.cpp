// Writes the binary seeds of the image and wire targets (tests/fuzz/corpus/{image,wire}): a
// tiny JPEG and PNG, and one serialized sample per topic type (checksums sealed where the type
// has one), each prefixed with the wire target's type byte. Run: build-fuzz/bin/fuzz_make_seeds
// tests/fuzz/corpus
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "seal/idl/integrity.hpp"
#include "seal/idl/topics.hpp"
#include "seal/scenarios/image_io.hpp"

namespace {

namespace idl = seal::idl;
namespace fs = std::filesystem;
using eprosima::fastrtps::rtps::SerializedPayload_t;

void write(const fs::path& file, char prefix, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(file, std::ios::binary);
  if (prefix != 0) out.put(prefix);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

template <class PubSub>
std::vector<std::uint8_t> serialize(typename PubSub::type sample) {
  PubSub type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) throw std::runtime_error("serialize failed");
  return {payload.data, payload.data + payload.length};
}

seal::scenarios::RgbImage gradient(int w, int h) {
  seal::scenarios::RgbImage img{w, h,
                                std::vector<std::uint8_t>(static_cast<std::size_t>(w * h * 3))};
  for (std::size_t i = 0; i < img.data.size(); ++i) img.data[i] = static_cast<std::uint8_t>(i * 7);
  return img;
}

idl::Header header(const char* frame_id) {
  idl::Header h;
  h.stamp().sec(12);
  h.stamp().nanosec(500000000);
  h.frame_id(frame_id);
  return h;
}

idl::CameraFrame camera(const std::string& encoding, const std::vector<std::uint8_t>& data, int w,
                        int h) {
  idl::CameraFrame f;
  f.header(header("rsu0/camera"));
  f.sequence_id("0000");
  f.frame_index(3);
  f.encoding(encoding);
  f.width(static_cast<std::uint32_t>(w));
  f.height(static_cast<std::uint32_t>(h));
  f.scale(1.0f);
  f.quality(encoding == "jpeg" ? 90 : 0);
  f.data(data);
  idl::seal(f);
  return f;
}

void wire_seeds(const fs::path& dir, const std::vector<std::uint8_t>& jpeg,
                const std::vector<std::uint8_t>& png) {
  const auto raw = gradient(8, 4);
  write(dir / "camera-jpeg.bin", '0',
        serialize<idl::CameraFramePubSubType>(camera("jpeg", jpeg, 16, 9)));
  write(dir / "camera-png.bin", '0',
        serialize<idl::CameraFramePubSubType>(camera("png", png, 16, 9)));
  write(dir / "camera-raw.bin", '0',
        serialize<idl::CameraFramePubSubType>(camera("raw", raw.data, 8, 4)));
  idl::SceneDescriptor d;
  d.header(header("rsu0/camera"));
  d.description("a car 18 m ahead, moving the same way");
  d.objects().resize(2);
  d.objects()[1].object_class(5);
  idl::seal(d);
  write(dir / "descriptor.bin", '1', serialize<idl::SceneDescriptorPubSubType>(d));
  idl::VisualTokens t;
  t.encoder_id("seal-base");
  t.token_count(2);
  t.dim(4);
  t.dtype(1);
  t.scale(0.5f);
  t.data(std::vector<std::uint8_t>(8, 3));
  idl::seal(t);
  write(dir / "tokens.bin", '2', serialize<idl::VisualTokensPubSubType>(t));
  idl::EgoState e;
  e.speed(7.5f);
  write(dir / "ego.bin", '3', serialize<idl::EgoStatePubSubType>(e));
  idl::PlannedTrajectory p;
  p.dt(0.5f);
  p.x({1, 2, 3});
  p.y({0, 0.1f, 0.2f});
  p.model_id("seal-base");
  write(dir / "trajectory.bin", '4', serialize<idl::PlannedTrajectoryPubSubType>(p));
  idl::CooperativePerception c;
  c.objects().resize(1);
  idl::seal(c);
  write(dir / "perception.bin", '5', serialize<idl::CooperativePerceptionPubSubType>(c));
  idl::VehicleObservation o;
  o.intention("left");
  o.camera(camera("raw", raw.data, 8, 4));
  write(dir / "observation.bin", '6', serialize<idl::VehicleObservationPubSubType>(o));
  idl::RunControl r;
  r.run_id("run");
  r.agent_id("rsu");
  r.command(1);
  idl::seal(r);
  write(dir / "control.bin", '7', serialize<idl::RunControlPubSubType>(r));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds CORPUS_DIR\n");
    return 2;
  }
  const fs::path root = argv[1];
  fs::create_directories(root / "image");
  fs::create_directories(root / "wire");
  const auto img = gradient(16, 9);
  const auto jpeg = seal::scenarios::encode_jpeg(img, 90);
  const auto png = seal::scenarios::encode_png(img);
  write(root / "image" / "tiny.jpg", 0, jpeg);
  write(root / "image" / "tiny.png", 0, png);
  wire_seeds(root / "wire", jpeg, png);
  return 0;
}
