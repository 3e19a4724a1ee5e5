// SPD writer/reader: field-for-field round trip, append mode, errors naming file and field
// (JSON syntax and numbers out of range with the pointer and line, sidecar fields, RSU
// descriptions, depth / semantic maps, an empty cooperative list).
#include "seal/scenarios/spd.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>

#include "../../scenarios/src/spd_json.hpp"
#include "seal/scenarios/image_io.hpp"

namespace seal::scenarios {
namespace {
namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("seal_spd_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

std::vector<std::uint8_t> tiny_jpeg(int w = 64, int h = 36) {
  RgbImage im;
  im.width = w;
  im.height = h;
  im.data.assign(static_cast<std::size_t>(w) * h * 3, 100);
  return encode_jpeg(im, 90);
}

SpdFrame make_frame(Side side, int id, int seq, std::int64_t t_us, double x) {
  SpdFrame f;
  f.side = side;
  f.frame_id = format_frame_id(id);
  f.sequence_id = format_sequence_id(seq);
  f.image_timestamp_us = t_us;
  f.pointcloud_timestamp_us = t_us + 3;
  f.intersection_loc = "test_loc";
  f.intrinsic.cam_K = {50, 0, 32, 0, 51, 18, 0, 0, 1};
  f.intrinsic.cam_D = {0.1, -0.01, 0, 0, 0};
  f.intrinsic.width = 64;
  f.intrinsic.height = 36;
  f.sensor_to_camera = RigidTransform::from_yaw(0.3, 1.5, -0.2, 0.1);
  f.lidar_to_novatel = RigidTransform::from_yaw(0.0, 0.0, 0.0, 0.5);
  f.sensor_to_world = RigidTransform::from_yaw(0.1, x, 200.0, 1.4);
  SpdLabel l;
  l.type = "Car";
  l.track_id = "17";
  l.truncated_state = 1;
  l.occluded_state = 2;
  l.alpha = -0.25;
  l.xmin = 1.5, l.ymin = 2.5, l.xmax = 30.25, l.ymax = 20.125;
  l.h = 1.5, l.w = 1.8, l.l = 4.4;
  l.x = 10.0 + id, l.y = -2.0, l.z = -0.9;
  l.rotation = 0.123456789;
  f.camera_labels = {l};
  l.type = "Pedestrian";
  l.track_id = "18";
  f.lidar_labels = {l, l};
  f.extra["num_frames"] = "5";
  f.image_bytes = tiny_jpeg();
  return f;
}

void expect_transform_eq(const RigidTransform& a, const RigidTransform& b) {
  for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(a.rotation[i], b.rotation[i]);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(a.translation[i], b.translation[i]);
}

void expect_label_eq(const SpdLabel& a, const SpdLabel& b) {
  EXPECT_EQ(a.type, b.type);
  EXPECT_EQ(a.track_id, b.track_id);
  EXPECT_EQ(a.truncated_state, b.truncated_state);
  EXPECT_EQ(a.occluded_state, b.occluded_state);
  EXPECT_DOUBLE_EQ(a.alpha, b.alpha);
  EXPECT_DOUBLE_EQ(a.xmin, b.xmin);
  EXPECT_DOUBLE_EQ(a.ymin, b.ymin);
  EXPECT_DOUBLE_EQ(a.xmax, b.xmax);
  EXPECT_DOUBLE_EQ(a.ymax, b.ymax);
  EXPECT_DOUBLE_EQ(a.h, b.h);
  EXPECT_DOUBLE_EQ(a.w, b.w);
  EXPECT_DOUBLE_EQ(a.l, b.l);
  EXPECT_DOUBLE_EQ(a.x, b.x);
  EXPECT_DOUBLE_EQ(a.y, b.y);
  EXPECT_DOUBLE_EQ(a.z, b.z);
  EXPECT_DOUBLE_EQ(a.rotation, b.rotation);
}

// Writes one sequence of `n` frames per side; returns the root.
fs::path write_dataset(const std::string& name, int n) {
  const fs::path root = temp_dir(name);
  SpdWriter w(root, SpdWriter::Mode::kCreate);
  for (int i = 0; i < n; ++i) {
    w.add_frame(make_frame(Side::kVehicle, i, 0, 1000000 + i * 100000, 10.0 + i));
    w.add_frame(make_frame(Side::kInfrastructure, i, 0, 1000000 + i * 100000 + 20000, 0.0));
    w.add_cooperative({format_frame_id(i), format_frame_id(i), "0000", "0000", 0.5, -0.25});
  }
  w.set_sequence({"0000", 0, "0000", "", "4way", "left"});
  w.finish();
  return root;
}

TEST(Spd, RoundTripEveryField) {
  const fs::path root = write_dataset("roundtrip", 3);
  SpdReader r(root);
  ASSERT_EQ(r.index(Side::kVehicle).size(), 3u);
  ASSERT_EQ(r.index(Side::kInfrastructure).size(), 3u);
  ASSERT_EQ(r.cooperative().size(), 3u);
  EXPECT_EQ(r.cooperative()[1].vehicle_frame, "000001");
  EXPECT_EQ(r.cooperative()[1].infrastructure_sequence, "0000");
  EXPECT_DOUBLE_EQ(r.cooperative()[1].delta_x, 0.5);
  EXPECT_DOUBLE_EQ(r.cooperative()[1].delta_y, -0.25);
  for (Side side : {Side::kVehicle, Side::kInfrastructure}) {
    for (int i = 0; i < 3; ++i) {
      const SpdFrame want =
          make_frame(side, i, 0, 1000000 + i * 100000 + (side == Side::kVehicle ? 0 : 20000),
                     side == Side::kVehicle ? 10.0 + i : 0.0);
      const SpdFrame got = r.read_frame(side, want.frame_id, true);
      EXPECT_EQ(got.frame_id, want.frame_id);
      EXPECT_EQ(got.sequence_id, want.sequence_id);
      EXPECT_EQ(got.image_timestamp_us, want.image_timestamp_us);
      EXPECT_EQ(got.pointcloud_timestamp_us, want.pointcloud_timestamp_us);
      EXPECT_EQ(got.intersection_loc, want.intersection_loc);
      EXPECT_EQ(got.image_path, "image/" + want.frame_id + ".jpg");
      EXPECT_EQ(got.image_bytes, want.image_bytes);
      EXPECT_EQ(got.intrinsic.cam_K, want.intrinsic.cam_K);
      EXPECT_EQ(got.intrinsic.cam_D, want.intrinsic.cam_D);
      EXPECT_EQ(got.intrinsic.width, 64);
      EXPECT_EQ(got.intrinsic.height, 36);
      expect_transform_eq(got.sensor_to_camera, want.sensor_to_camera);
      expect_transform_eq(got.sensor_to_world, want.sensor_to_world);
      if (side == Side::kVehicle) expect_transform_eq(got.lidar_to_novatel, want.lidar_to_novatel);
      ASSERT_EQ(got.camera_labels.size(), 1u);
      ASSERT_EQ(got.lidar_labels.size(), 2u);
      expect_label_eq(got.camera_labels[0], want.camera_labels[0]);
      expect_label_eq(got.lidar_labels[1], want.lidar_labels[1]);
      EXPECT_EQ(got.extra.at("num_frames"), "5");
    }
  }
  EXPECT_EQ(r.sidecar_sequences().at("0000").intention, "left");
  fs::remove_all(root);
}

TEST(Spd, SidecarRoundTripAndMaps) {
  const fs::path root = temp_dir("sidecar");
  {
    SpdWriter w(root, SpdWriter::Mode::kCreate);
    w.add_frame(make_frame(Side::kVehicle, 0, 0, 1000000, 10));
    w.add_frame(make_frame(Side::kInfrastructure, 0, 0, 1000000, 0));
    w.add_cooperative({"000000", "000000", "0000", "0000", 0, 0});
    SidecarFrame s;
    s.vehicle_frame_id = "000000";
    s.infra_frame_id = "000000";
    s.description = "desc";
    s.infra_description = "infra";
    s.intention = "right";
    s.ego_speed = 3.25;
    s.ego_accel = -0.5;
    s.ego_yaw_rate = 0.01;
    s.history = {{-2, 0.1, 0.0}, {-1, 0.05, 0.01}};
    std::array<seal::geometry::Pose2, 10> fut{};
    std::array<std::vector<TrackedBox>, 10> fob;
    for (int k = 0; k < 10; ++k) {
      fut[k] = {1.5 * (k + 1), -0.1 * k, -0.02 * k};
      fob[k].push_back({{5.0 + k, 1.0, 4.5, 1.8, 0.2, seal::geometry::ObstacleClass::kVan}, "9"});
    }
    s.future = fut;
    s.future_obstacles = fob;
    s.infra_only_agents = 2;
    s.future_yield_hidden = 2;
    s.future_yield_hidden_ids = {"4", "17"};
    s.future_yield_hidden_ids_known = true;
    w.add_sidecar_frame(s);
    DepthMap d{4, 2, {1, 2, 3, 65535, 5, 6, 7, 8}};
    SemanticMap m{4, 2, {0, 1, 2, 3, 10, 11, 15, 255}};
    w.write_depth(Side::kVehicle, "000000", d);
    w.write_semantic(Side::kInfrastructure, "000000", m);
    w.set_sequence({"0000", 2, "0000", "fog_light", "4way", "right"});
    w.finish();
  }
  SpdReader r(root);
  const auto s = r.read_sidecar_frame("000000");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->description, "desc");
  EXPECT_EQ(s->infra_description, "infra");
  EXPECT_DOUBLE_EQ(s->ego_speed, 3.25);
  ASSERT_EQ(s->history.size(), 2u);
  EXPECT_DOUBLE_EQ((*s->future)[9].x, 15.0);
  EXPECT_DOUBLE_EQ((*s->future_obstacles)[3][0].box.x, 8.0);
  EXPECT_EQ((*s->future_obstacles)[3][0].box.cls, seal::geometry::ObstacleClass::kVan);
  EXPECT_EQ((*s->future_obstacles)[3][0].track_id, "9");
  EXPECT_EQ(s->infra_only_agents, 2);
  EXPECT_EQ(s->future_yield_hidden, 2);
  EXPECT_TRUE(s->future_yield_hidden_ids_known);
  EXPECT_EQ(s->future_yield_hidden_ids, (std::vector<std::string>{"4", "17"}));
  const auto d = read_depth(root, Side::kVehicle, "000000");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->cm, (std::vector<std::uint16_t>{1, 2, 3, 65535, 5, 6, 7, 8}));
  const auto m = read_semantic(root, Side::kInfrastructure, "000000");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->ids[7], 255);
  EXPECT_FALSE(read_depth(root, Side::kInfrastructure, "000000"));
  // The sample takes the future from the sidecar and the label from sequences.json.
  const auto samples = r.load_samples();
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_TRUE(samples[0].future_from_sidecar);
  EXPECT_EQ(samples[0].scenario_label, 2);
  EXPECT_EQ(samples[0].weather_preset, "fog_light");
  EXPECT_EQ(samples[0].infra_only_agents, 2);
  EXPECT_EQ(samples[0].description, "desc");
  // future_yield_hidden is 0, 1 or 2; anything else names the file and the field.
  {
    const fs::path f = root / "seal" / "frames" / "000000.json";
    std::ifstream in(f);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    const auto key = text.find("\"future_yield_hidden\"");
    ASSERT_NE(key, std::string::npos) << text;
    const auto digit = text.find('2', key + 21);
    ASSERT_NE(digit, std::string::npos);
    text[digit] = '7';
    std::ofstream(f, std::ios::trunc) << text;
    try {
      (void)SpdReader(root).read_sidecar_frame("000000");
      FAIL() << "future_yield_hidden 7 accepted";
    } catch (const SpdError& e) {
      EXPECT_EQ(e.file(), f) << e.what();
      EXPECT_EQ(e.field(), "future_yield_hidden") << e.what();
      EXPECT_NE(std::string(e.what()).find("got 7"), std::string::npos) << e.what();
    }
    // A track id that is not a string names the field and the entry.
    text[digit] = '2';
    const auto ids = text.find("\"17\"");
    ASSERT_NE(ids, std::string::npos) << text;
    text.replace(ids, 4, "17");
    std::ofstream(f, std::ios::trunc) << text;
    try {
      (void)SpdReader(root).read_sidecar_frame("000000");
      FAIL() << "a numeric track id accepted";
    } catch (const SpdError& e) {
      EXPECT_EQ(e.field(), "future_yield_hidden_ids[1]") << e.what();
    }
  }
  fs::remove_all(root);
}

TEST(Spd, AppendModeAllocatesFreshIds) {
  const fs::path root = write_dataset("append", 2);
  {
    SpdWriter w(root, SpdWriter::Mode::kAppend);
    EXPECT_EQ(w.next_sequence_id(), "0001");
    const std::string vid = w.next_frame_id(Side::kVehicle);
    EXPECT_EQ(vid, "000002");
    SpdReader r(root);
    SpdFrame f = r.read_frame(Side::kVehicle, "000000", true);
    f.frame_id = vid;
    f.sequence_id = "0001";
    f.image_path.clear();
    w.add_frame(f);
    w.set_sequence({"0001", 1, "0000", "snow_heavy", "", ""});
    w.finish();
  }
  SpdReader r(root);
  EXPECT_EQ(r.index(Side::kVehicle).size(), 3u);
  EXPECT_EQ(r.sidecar_sequences().at("0001").scenario_label, 1);
  EXPECT_EQ(r.sidecar_sequences().at("0000").scenario_label, 0);
  EXPECT_THROW(SpdWriter(root, SpdWriter::Mode::kCreate), SpdError);
  fs::remove_all(root);
}

// The reader computes futures from novatel_to_world and labels when there is no sidecar.
TEST(Spd, FutureFromPosesWithoutSidecar) {
  const fs::path root = write_dataset("poses", 60);  // 6 s at 10 Hz, ego moves +1 m per frame in x
  fs::remove_all(root / "seal");
  LoadReport rep;
  const auto samples = load_samples(root, {}, &rep);
  ASSERT_EQ(samples.size(), 10u);  // frames 0..9 have a 5 s future
  EXPECT_EQ(rep.without_future, 50u);
  const auto& s = samples[0];
  // World motion is +1 m in x per 0.1 s, ego yaw 0.1 rad: 5 m per waypoint along world x.
  EXPECT_NEAR(std::hypot(s.future[0].x, s.future[0].y), 5.0, 1e-9);
  EXPECT_NEAR(s.future[0].x, 5.0 * std::cos(0.1), 1e-9);
  EXPECT_NEAR(s.future[0].y, -5.0 * std::sin(0.1), 1e-9);
  EXPECT_NEAR(s.ego_speed, 10.0, 1e-6);
  EXPECT_EQ(s.infra_frame_id, "000000");
  EXPECT_FALSE(s.future_from_sidecar);
  EXPECT_FALSE(s.description.empty());
  fs::remove_all(root);
}

// A listed pair further apart in time than pair_tolerance_ms is not used (and reported); a
// sequence without pairs is matched by nearest timestamp within match_tolerance_ms.
TEST(Spd, PairAndMatchTolerancesAndUnmatchedReport) {
  const fs::path root = write_dataset("match", 60);
  ReaderOptions o;
  o.pair_tolerance_ms = 10;  // infra frames are 20 ms after their pairs
  LoadReport rep;
  auto samples = load_samples(root, o, &rep);
  ASSERT_FALSE(samples.empty());
  EXPECT_TRUE(samples[0].infra_frame_id.empty());
  EXPECT_EQ(rep.unmatched.size(), rep.vehicle_frames);
  ASSERT_EQ(rep.contradicted_pairs.size(), rep.vehicle_frames);
  EXPECT_NEAR(rep.contradicted_pairs[0].age_ms, 20.0, 1e-9);
  EXPECT_NEAR(rep.unmatched[0].nearest_ms, 20.0, 1e-9);
  o.drop_unmatched = true;
  EXPECT_TRUE(load_samples(root, o).empty());
  o = {};
  o.sequences = {"0042"};
  EXPECT_TRUE(load_samples(root, o).empty());
  std::ofstream(root / "cooperative" / "data_info.json", std::ios::trunc) << "[]";
  // No pairs at all while there are infrastructure frames: refused unless asked for.
  try {
    (void)load_samples(root);
    FAIL() << "an empty cooperative list was accepted";
  } catch (const SpdError& e) {
    EXPECT_EQ(e.file(), root / "cooperative" / "data_info.json");
    EXPECT_NE(std::string(e.what()).find("lists no frame pairs"), std::string::npos) << e.what();
  }
  o = {};
  o.pair_by_timestamp = true;
  o.match_tolerance_ms = 10;
  samples = load_samples(root, o, &rep);
  ASSERT_FALSE(samples.empty());
  EXPECT_TRUE(samples[0].infra_frame_id.empty());
  EXPECT_TRUE(rep.contradicted_pairs.empty());
  o.match_tolerance_ms = 60;
  samples = load_samples(root, o, &rep);  // still pair_by_timestamp
  ASSERT_FALSE(samples.empty());
  EXPECT_EQ(samples[0].infra_frame_id, "000000");
  EXPECT_TRUE(rep.unmatched.empty());
  fs::remove_all(root);
}

void overwrite(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::trunc) << text;
}

// Every kind of malformed input gives SpdError naming the file and the field.
TEST(Spd, MalformedInputNamesFileAndField) {
  struct Case {
    std::string rel, content, field;
    bool at_open;  // detected by the constructor (indexes) or by read_frame
  };
  const std::vector<Case> cases = {
      {"vehicle-side/data_info.json", "[{\"frame_id\": \"000000\"", "/0/frame_id", true},
      {"vehicle-side/data_info.json",
       "[{\"frame_id\": \"000000\", \"image_path\": \"image/000000.jpg\"}]", "[0].image_timestamp",
       true},
      {"vehicle-side/data_info.json",
       "[{\"frame_id\": \"000000\", \"image_path\": \"i.jpg\", \"image_timestamp\": \"12ab\"}]",
       "[0].image_timestamp", true},
      {"cooperative/data_info.json",
       "[{\"vehicle_frame\": \"999999\", \"infrastructure_frame\": \"000000\"}]",
       "[0].vehicle_frame", true},
      {"seal/sequences.json", "{\"sequences\": {\"0000\": {\"scenario_label\": 7}}}",
       "sequences.0000.scenario_label", true},
      {"vehicle-side/calib/novatel_to_world/000000.json",
       "{\"rotation\": [[1,0,0],[0,2,0],[0,0,1]], \"translation\": [[0],[0],[0]]}", "rotation",
       false},
      {"vehicle-side/calib/lidar_to_camera/000000.json",
       "{\"rotation\": [[1,0,0],[0,1,0],[0,0,1]]}", "translation", false},
      {"vehicle-side/calib/camera_intrinsic/000000.json", "{\"cam_K\": [0,0,0,0,0,0,0,0,1]}",
       "cam_K", false},
      {"vehicle-side/label/camera/000000.json",
       "[{\"type\": \"Car\", \"3d_dimensions\": {\"h\": 1, \"w\": 1}}]", "[0].3d_dimensions.l",
       false},
      {"vehicle-side/label/lidar/000000.json", "{\"not\": \"a list\"}", "", false},
  };
  for (const auto& c : cases) {
    const fs::path root = write_dataset("bad", 2);
    overwrite(root / c.rel, c.content);
    try {
      SpdReader r(root);
      ASSERT_FALSE(c.at_open) << "constructor accepted " << c.rel;
      (void)r.read_frame(Side::kVehicle, "000000", false);
      FAIL() << "read_frame accepted " << c.rel;
    } catch (const SpdError& e) {
      EXPECT_EQ(e.file(), root / c.rel) << e.what();
      EXPECT_EQ(e.field(), c.field) << e.what();
    }
    fs::remove_all(root);
  }
  // Missing file.
  const fs::path root = write_dataset("missing", 2);
  fs::remove(root / "vehicle-side/calib/lidar_to_novatel/000000.json");
  SpdReader r(root);
  try {
    (void)r.read_frame(Side::kVehicle, "000000", false);
    FAIL();
  } catch (const SpdError& e) {
    EXPECT_EQ(e.file(), root / "vehicle-side/calib/lidar_to_novatel/000000.json");
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos);
  }
  // check_dataset collects the error instead of throwing, and flags size mismatches.
  const auto rep = check_dataset(root);
  EXPECT_EQ(rep.errors.size(), 1u);
  fs::remove_all(root);
}

TEST(Spd, NumericStringsAreAccepted) {
  const fs::path root = write_dataset("strings", 1);
  overwrite(root / "vehicle-side/label/camera/000000.json",
            "[{\"type\": \"Car\", \"track_id\": 5, \"truncated_state\": \"0\", \"occluded_state\": "
            "1, \"alpha\": \"0.5\","
            " \"2d_box\": {\"xmin\": \"1\", \"ymin\": 2, \"xmax\": 3, \"ymax\": 4},"
            " \"3d_dimensions\": {\"h\": \"1.5\", \"w\": 1.8, \"l\": \"4.2\"},"
            " \"3d_location\": {\"x\": \"10.5\", \"y\": 0, \"z\": -1}, \"rotation\": \"0.25\"}]");
  SpdReader r(root);
  const auto f = r.read_frame(Side::kVehicle, "000000", false);
  ASSERT_EQ(f.camera_labels.size(), 1u);
  EXPECT_EQ(f.camera_labels[0].track_id, "5");
  EXPECT_DOUBLE_EQ(f.camera_labels[0].l, 4.2);
  EXPECT_DOUBLE_EQ(f.camera_labels[0].x, 10.5);
  EXPECT_DOUBLE_EQ(f.camera_labels[0].rotation, 0.25);
  fs::remove_all(root);
}

// An integer field beyond int's range is an error, not an undefined conversion (seeds:
// tests/fuzz/corpus/spd_json/crash-int-range*.json).
TEST(Spd, IntegerFieldsOutOfRangeAreErrors) {
  const detail::json k = detail::json::parse(R"({"cam_K": [1, 0, 0, 0, 1, 0, 0, 0, 1]})");
  for (const char* v : {"3000000000", "-3000000000", "1e300", "\"4e9\""}) {
    detail::json j = k;
    j["width"] = detail::json::parse(v);
    try {
      (void)detail::parse_intrinsic(j, "k.json");
      ADD_FAILURE() << v;
    } catch (const SpdError& e) {
      EXPECT_EQ(e.field(), "width") << v;
    }
  }
  detail::json ok = k;
  ok["width"] = 2147483647;
  EXPECT_EQ(detail::parse_intrinsic(ok, "k.json").width, 2147483647);
  const auto labels = detail::json::parse(
      R"([{"type": "Car", "truncated_state": 1e12, "3d_dimensions": {"h": 1, "w": 1, "l": 1},
           "3d_location": {"x": 0, "y": 0, "z": 0}, "rotation": 0}])");
  EXPECT_THROW((void)detail::parse_labels(labels, "l.json"), SpdError);
  const auto sidecar =
      detail::json::parse(R"({"vehicle_frame_id": "000000", "infra_only_agents": 1e12})");
  EXPECT_THROW((void)detail::parse_sidecar_frame(sidecar, "s.json"), SpdError);
}

// The SpdError of `f()`; fails the test when it throws none.
template <class F>
SpdError error_of(F&& f) {
  try {
    f();
  } catch (const SpdError& e) {
    return e;
  }
  ADD_FAILURE() << "no SpdError";
  return SpdError("", "", "none");
}

// A number out of double range (1e999) is malformed JSON: the error names the file, the JSON
// pointer of the value and its line, not a bare nlohmann exception; check_dataset counts it and
// goes on.
TEST(Spd, JsonErrorsNameTheFilePointerAndLine) {
  const fs::path root = write_dataset("overflow", 2);
  const fs::path label = root / "vehicle-side/label/camera/000000.json";
  overwrite(label,
            "[{\"type\": \"Car\", \"3d_dimensions\": {\"h\": 1, \"w\": 1, \"l\": 1},\n"
            "  \"3d_location\": {\"y\": 0,\n"
            "                  \"x\": 1e999, \"z\": 0}, \"rotation\": 0}]");
  const SpdReader r(root);
  const auto e = error_of([&] { (void)r.read_frame(Side::kVehicle, "000000", false); });
  EXPECT_EQ(e.file(), label);
  EXPECT_EQ(e.field(), "/0/3d_location/x");
  EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("number overflow parsing '1e999'"), std::string::npos)
      << e.what();
  const auto rep = check_dataset(root);
  ASSERT_EQ(rep.errors.size(), 1u);
  EXPECT_NE(rep.errors[0].find(label.string() + ": /0/3d_location/x"), std::string::npos)
      << rep.errors[0];
  EXPECT_EQ(rep.vehicle_frames, 2u);
  EXPECT_EQ(rep.infra_frames, 2u);
  // In an index file the constructor says the same.
  overwrite(root / "infrastructure-side/data_info.json", "[{\"frame_id\": -1e999}]");
  const auto ei = error_of([&] { SpdReader{root}; });
  EXPECT_EQ(ei.file(), root / "infrastructure-side/data_info.json");
  EXPECT_EQ(ei.field(), "/0/frame_id");
  fs::remove_all(root);
}

// The frame sidecar's ego state is required (0 would be a silent stand-still) and its integer
// fields must be integers (2.5 was truncated to a class).
TEST(Spd, SidecarFrameFieldsAreRequiredAndIntegersChecked) {
  const fs::path root = write_dataset("sidecar_fields", 1);
  const fs::path f = root / "seal" / "frames" / "000000.json";
  fs::create_directories(f.parent_path());
  const std::string ego = "\"ego\": {\"speed\": 1, \"accel\": 0, \"yaw_rate\": 0}";
  const std::string steps = "[], [], [], [], [], [], [], [], []";
  struct Case {
    std::string body, field;
  };
  for (const auto& c : {
           Case{"", "ego"},
           Case{", \"ego\": {\"speed\": 1}", "ego.accel"},
           Case{", " + ego + ", \"infra_only_agents\": 1.5", "infra_only_agents"},
           Case{", " + ego + ", \"infra_only_agents\": 1e10", "infra_only_agents"},
           Case{", " + ego + ", \"future_yield_hidden\": \"two\"", "future_yield_hidden"},
           Case{", " + ego +
                    ", \"future_obstacles\": [[{\"x\": 1, \"y\": 0, \"l\": 4, \"w\": 2, "
                    "\"yaw\": 0, \"cls\": 2.5}], " +
                    steps + "]",
                "future_obstacles[0][0].cls"},
       }) {
    overwrite(f, "{\"vehicle_frame_id\": \"000000\"" + c.body + "}");
    const auto e = error_of([&] { (void)SpdReader(root).read_sidecar_frame("000000"); });
    EXPECT_EQ(e.file(), f) << c.body;
    EXPECT_EQ(e.field(), c.field) << e.what();
  }
  overwrite(f, "{\"vehicle_frame_id\": \"000000\", " + ego + "}");
  EXPECT_DOUBLE_EQ(SpdReader(root).read_sidecar_frame("000000")->ego_speed, 1.0);
  fs::remove_all(root);
}

// seal/infra_frames/<id>.json: bad JSON, wrong types and missing fields are refused naming the
// file and the field, by the reader (which reads every one there is) and by check_dataset
// (which also names a file of no infrastructure frame).
TEST(Spd, MalformedInfraDescriptionsAreRefused) {
  const fs::path root = write_dataset("infra_desc", 60);
  const fs::path f = root / "seal" / "infra_frames" / "000000.json";
  fs::create_directories(f.parent_path());
  overwrite(f, "{\"description\": \"roadside text\"}");
  const auto samples = load_samples(root);
  ASSERT_FALSE(samples.empty());
  EXPECT_EQ(samples[0].infra_description, "roadside text");
  EXPECT_TRUE(check_dataset(root).errors.empty());
  struct Case {
    std::string text, field, says;
  };
  for (const auto& c : {Case{"{\"description\": 5}", "description", "got number 5"},
                        Case{"{\"text\": \"x\"}", "description", "missing"},
                        Case{"[\"x\"]", "", "expected an object"},
                        Case{"{\"description\": \"cut", "/description", "malformed JSON"},
                        Case{"", "", "malformed JSON at line 1"}}) {
    overwrite(f, c.text);
    const auto e = error_of([&] { (void)load_samples(root); });
    EXPECT_EQ(e.file(), f) << c.text;
    EXPECT_EQ(e.field(), c.field) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    const auto rep = check_dataset(root);
    ASSERT_EQ(rep.errors.size(), 1u) << c.text;
    EXPECT_NE(rep.errors[0].find(f.string()), std::string::npos) << rep.errors[0];
  }
  overwrite(f, "{\"description\": \"roadside text\"}");
  overwrite(f.parent_path() / "777777.json", "{\"description\": \"of no frame\"}");
  const auto rep = check_dataset(root);
  ASSERT_EQ(rep.errors.size(), 1u);
  EXPECT_NE(rep.errors[0].find("777777.json: names no infrastructure frame"), std::string::npos)
      << rep.errors[0];
  fs::remove_all(root);
}

// Depth / semantic maps that are not a PNG of the pixel type and the image's size are refused
// naming the file and what it is; /dev/zero behind the name is refused without reading it.
TEST(Spd, BadDepthAndSemanticMapsNameTheFileAndWhatIsWrong) {
  const fs::path root = write_dataset("maps", 1);
  const fs::path d = root / "seal" / "depth" / "vehicle" / "000000.png";
  fs::create_directories(d.parent_path());
  auto png_of = [](const cv::Mat& m) {
    std::vector<std::uint8_t> b;
    cv::imencode(".png", m, b);
    return std::string(b.begin(), b.end());
  };
  const std::string depth16 = png_of(cv::Mat(36, 64, CV_16UC1, cv::Scalar(500)));
  const SourceSize image{64, 36};
  overwrite(d, depth16);
  ASSERT_TRUE(read_depth(root, Side::kVehicle, "000000", image));
  struct Case {
    std::string bytes, field, says;
  };
  for (const auto& c : {Case{png_of(cv::Mat(36, 64, CV_8UC3, cv::Scalar(1, 2, 3))), "",
                             "expected a PNG of 16-bit 1-channel pixels, got 8-bit 3-channel"},
                        Case{png_of(cv::Mat(18, 32, CV_16UC1, cv::Scalar(500))), "size",
                             "32x18, the image is 64x36"},
                        Case{"not a png at all", "", "not a PNG"},
                        Case{depth16.substr(0, depth16.size() / 2), "", "cannot decode the PNG"},
                        Case{"", "", "empty file"}}) {
    overwrite(d, c.bytes);
    const auto e = error_of([&] { (void)read_depth(root, Side::kVehicle, "000000", image); });
    EXPECT_EQ(e.file(), d);
    EXPECT_EQ(e.field(), c.field) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
  }
  fs::remove(d);
  fs::create_symlink("/dev/zero", d);
  const auto e = error_of([&] { (void)read_depth(root, Side::kVehicle, "000000", image); });
  EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  const fs::path sem = root / "seal" / "semantic" / "vehicle" / "000000.png";
  fs::create_directories(sem.parent_path());
  overwrite(sem, depth16);
  const auto es = error_of([&] { (void)read_semantic(root, Side::kVehicle, "000000", image); });
  EXPECT_NE(
      std::string(es.what()).find("expected a PNG of 8-bit 1-channel pixels, got 16-bit 1-channel"),
      std::string::npos)
      << es.what();
  fs::remove_all(root);
}

}  // namespace
}  // namespace seal::scenarios
