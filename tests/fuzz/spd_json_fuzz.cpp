// SPD / DAIR-V2X JSON files as the SPD reader parses them (scenarios/src/spd_json.hpp): the first
// byte picks the file kind, the rest is the file's text. Each kind runs the reader's parser and,
// for what it accepts, the writer's inverse (what seal-weather appends back).
#include <nlohmann/json.hpp>

#include "../../scenarios/src/spd_json.hpp"
#include "fuzz_util.hpp"

namespace {

namespace d = seal::scenarios::detail;
using nlohmann::json;
using seal::scenarios::Side;

// A data_info.json (vehicle or infrastructure side): a list of frames.
void frame_index(const json& j, Side side) {
  if (!j.is_array()) return;  // the reader rejects it before any entry is parsed
  for (std::size_t i = 0; i < j.size(); ++i) {
    const auto frame = d::parse_frame_info(j[i], side, "data_info.json", i);
    (void)d::frame_info_json(frame).dump();
  }
}

void cooperative_index(const json& j) {
  if (!j.is_array()) return;
  for (std::size_t i = 0; i < j.size(); ++i)
    (void)d::coop_json(d::parse_coop(j[i], "cooperative/data_info.json", i));
}

void parse_kind(unsigned kind, const json& j) {
  switch (kind) {
    case 0: frame_index(j, Side::kVehicle); break;
    case 1: frame_index(j, Side::kInfrastructure); break;
    case 2: cooperative_index(j); break;
    case 3: (void)d::labels_json(d::parse_labels(j, "label.json")); break;
    case 4: {
      const auto t = d::parse_transform(j, "calib.json");
      (void)d::rotation_problem(t);
      (void)d::transform_json(t);
      break;
    }
    case 5: (void)d::intrinsic_json(d::parse_intrinsic(j, "camera_intrinsic.json")); break;
    case 6: (void)d::sidecar_frame_json(d::parse_sidecar_frame(j, "seal/frames/x.json")); break;
    default: (void)d::sequences_json(d::parse_sequences(j, "seal/sequences.json")); break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  // read_json_file: a syntax error is an SpdError("malformed JSON"), so it is not fuzzed further.
  const json j = json::parse(data + 1, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  seal::fuzz::expect_only<seal::scenarios::SpdError>([&] { parse_kind(data[0] % 8u, j); });
  return 0;
}
