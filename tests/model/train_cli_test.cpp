// seal-train as a user runs it: a real YAML config on real seal-gen frames, the stage keys
// reaching the trained model (text_max_tokens, checked through the Planner that loads the
// result and through seal-eval's count of descriptions longer than the model reads), and a bad
// value rejected with file, line, field and value.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "seal/model/planner.hpp"

namespace {

namespace fs = std::filesystem;

class TrainCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const char* bin = std::getenv("SEAL_BIN_DIR");
    ASSERT_NE(bin, nullptr);
    bin_ = bin;
    dir_ = fs::temp_directory_path() / ("seal_train_cli_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string cmd = bin_ + "/seal-gen --out " + (dir_ / "spd").string() +
                            " --sequences 1 --frames-per-sequence 4 --seed 7 --resolution 320x180 --threads 1 --no-maps"
                            " > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  // Writes `yaml` to a config file, runs seal-train on it; returns the exit status and the
  // combined output in `out`.
  static int run(const std::string& name, const std::string& yaml, std::string& out) {
    const auto cfg = dir_ / (name + ".yaml");
    std::ofstream(cfg) << yaml;
    const auto log = dir_ / (name + ".log");
    const std::string cmd = "cd " + dir_.string() + " && " + bin_ + "/seal-train --quiet --config " + cfg.string() +
                            " > " + log.string() + " 2>&1";
    const int rc = std::system(cmd.c_str());
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    out = ss.str();
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }

  // seal-eval of `checkpoint` on the generated frames; returns its results JSON.
  static nlohmann::json eval(const fs::path& checkpoint, const std::string& name) {
    const auto json_path = dir_ / (name + ".json");
    const std::string cmd = bin_ + "/seal-eval --quiet --threads 1 --checkpoint " + checkpoint.string() + " --data " +
                            (dir_ / "spd").string() + " --json " + json_path.string() + " > " +
                            (dir_ / (name + ".log")).string() + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return nlohmann::json::parse(std::ifstream(json_path));
  }

  static std::string config(const std::string& text_max_tokens_line) {
    return "seed: 3\nthreads: 1\nout_dir: run\ndata:\n  train: [spd]\nstages:\n"
           "  - name: student\n    preset: tiny\n" +
           text_max_tokens_line +
           "    epochs: 1\n    batch_size: 2\n    max_steps: 2\n";
  }

  static inline std::string bin_;
  static inline fs::path dir_;
};

TEST_F(TrainCli, TextMaxTokensReachesTheTrainedModel) {
  std::string out;
  ASSERT_EQ(run("long_text", config("    text_max_tokens: 24\n"), out), 0) << out;
  seal::model::PlannerOptions o;
  o.model_path = (dir_ / "run" / "student.pt").string();
  seal::model::Planner planner(o);
  EXPECT_EQ(planner.info().preset, "tiny");
  EXPECT_EQ(planner.info().text_max_tokens, 24);
  // seal-gen descriptions are 40-121 tokens: every one is longer than 24.
  const auto short_eval = eval(o.model_path, "eval_short");
  EXPECT_EQ(short_eval["model"]["text_max_tokens"], 24);
  EXPECT_EQ(short_eval["model"]["descriptions_cut"], short_eval["overall"]["frames"]);
  EXPECT_EQ(short_eval["overall"]["frames"], 4);
  // The per-frame CSV beside the JSON: the signed 4.5 s waypoint error (dx, dy) is the vector
  // whose length is l2_at at 4.5 s.
  {
    std::ifstream csv(dir_ / "frames.csv");
    std::string header, line;
    std::getline(csv, header);
    std::vector<std::string> names;
    for (std::stringstream hs(header); std::getline(hs, line, ',');) names.push_back(line);
    const auto col = [&](const std::string& n) {
      return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
    };
    ASSERT_LT(col("model_dx_4.5"), names.size()) << header;
    ASSERT_LT(col("model_dy_4.5"), names.size()) << header;
    int rows = 0;
    while (std::getline(csv, line)) {
      std::vector<std::string> f;
      for (std::stringstream ls(line); std::getline(ls, header, ',');) f.push_back(header);
      ASSERT_EQ(f.size(), names.size()) << line;
      const double dx = std::stod(f[col("model_dx_4.5")]), dy = std::stod(f[col("model_dy_4.5")]);
      EXPECT_NEAR(std::hypot(dx, dy), std::stod(f[col("model_l2_at_4.5")]), 1e-4) << line;
      ++rows;
    }
    EXPECT_EQ(rows, 4);
  }

  ASSERT_EQ(run("whole_text", config("    text_max_tokens: 160\n"), out), 0) << out;
  const auto whole_eval = eval(o.model_path, "eval_whole");
  EXPECT_EQ(whole_eval["model"]["text_max_tokens"], 160);
  EXPECT_EQ(whole_eval["model"]["descriptions_cut"], 0);

  // Without the key the preset's length stays (tiny: 16).
  ASSERT_EQ(run("preset_text", config(""), out), 0) << out;
  seal::model::Planner plain(o);
  EXPECT_EQ(plain.info().text_max_tokens, seal::model::preset("tiny").text_max_tokens);
}

TEST_F(TrainCli, BadTextMaxTokensNamesFileLineFieldAndValue) {
  std::string out;
  EXPECT_EQ(run("bad_text", config("    text_max_tokens: 1\n"), out), 2) << out;
  EXPECT_NE(out.find("bad_text.yaml:9: field 'stages[0].text_max_tokens' = '1'"), std::string::npos) << out;
  EXPECT_EQ(run("word_text", config("    text_max_tokens: long\n"), out), 2) << out;
  EXPECT_NE(out.find("stages[0].text_max_tokens"), std::string::npos) << out;
  EXPECT_NE(out.find("'long'"), std::string::npos) << out;
}

TEST_F(TrainCli, HazardWeightTrainsOnTheSidecarFlagAndRejectsBadValues) {
  std::string out;
  EXPECT_EQ(run("hazard", config("    hazard_weight: 0.5\n"), out), 0) << out;
  // The four generated frames all carry the sidecar flag (seal-gen writes future_yield_hidden).
  EXPECT_NE(out.find("of 4 training frames"), std::string::npos) << out;
  EXPECT_NE(out.find("0 without the flag"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir_ / "run" / "student_epoch001.pt.hazard"));
  std::ifstream log(dir_ / "run" / "student_log.csv");
  std::string header;
  std::getline(log, header);
  EXPECT_NE(header.find(",semantic,hazard,val_gen,"), std::string::npos) << header;
  EXPECT_EQ(run("bad_hazard", config("    hazard_weight: -1\n"), out), 2) << out;
  EXPECT_NE(out.find("bad_hazard.yaml:9: field 'stages[0].hazard_weight' = '-1'"), std::string::npos) << out;
}

TEST_F(TrainCli, InitFromStartsAStageFromAnEarlierOneAndRejectsItWithEncoderFrom) {
  const std::string head = "seed: 3\nthreads: 1\nout_dir: run_init\ndata:\n  train: [spd]\nstages:\n"
                           "  - name: vonly\n    preset: tiny\n    epochs: 1\n    batch_size: 2\n    max_steps: 2\n"
                           "    ablations: {infrastructure: false}\n"
                           "  - name: view\n    preset: tiny\n    epochs: 1\n    batch_size: 2\n    max_steps: 2\n";
  std::string out;
  ASSERT_EQ(run("init", head + "    init_from: vonly\n", out), 0) << out;
  seal::model::PlannerOptions o;
  o.model_path = (dir_ / "run_init" / "view.pt").string();
  seal::model::Planner planner(o);
  EXPECT_TRUE(planner.info().ablations.infrastructure);
  EXPECT_EQ(run("init_both", head + "    init_from: vonly\n    encoder_from: vonly\n", out), 2) << out;
  EXPECT_NE(out.find("init_both.yaml:18: field 'stages[1].init_from' = 'vonly'"), std::string::npos) << out;
  EXPECT_EQ(run("init_wide", head + "    init_from: vonly\n    text_max_tokens: 24\n", out), 2) << out;
  EXPECT_NE(out.find("differs from this stage's"), std::string::npos) << out;
  // hazard_token reaches the model; it is refused on a vehicle-only stage.
  ASSERT_EQ(run("init_token", head + "    init_from: vonly\n    hazard_token: true\n", out), 0) << out;
  seal::model::Planner token_planner(o);
  EXPECT_TRUE(token_planner.info().hazard_token);
  EXPECT_FALSE(planner.info().hazard_token);
  const std::string vonly_token = "seed: 3\nthreads: 1\nout_dir: run_token\ndata:\n  train: [spd]\nstages:\n"
                                  "  - name: vonly\n    preset: tiny\n    hazard_token: true\n"
                                  "    ablations: {infrastructure: false}\n";
  EXPECT_EQ(run("token_vonly", vonly_token, out), 2) << out;
  EXPECT_NE(out.find("token_vonly.yaml:9: field 'stages[0].hazard_token' = 'true'"), std::string::npos) << out;
  // hazard_context (session 14) shapes the token's head: refused without hazard_token.
  const std::string no_token = "seed: 3\nthreads: 1\nout_dir: run_ctx\ndata:\n  train: [spd]\nstages:\n"
                               "  - name: view\n    preset: tiny\n    hazard_context: true\n";
  EXPECT_EQ(run("ctx_no_token", no_token, out), 2) << out;
  EXPECT_NE(out.find("ctx_no_token.yaml:9: field 'stages[0].hazard_context' = 'true'"), std::string::npos) << out;
  EXPECT_NE(out.find("needs hazard_token: true"), std::string::npos) << out;
}

// encoder_only (session 12): a stage that trains only the image encoder and the hazard-cell head
// from an earlier stage, scored on the validation folder in the CSV; the combinations it cannot
// train are refused with file, line, field and value.
TEST_F(TrainCli, EncoderOnlyStageScoresTheCellHeadOnValidationAndRejectsWhatItCannotTrain) {
  const std::string head = "seed: 3\nthreads: 1\nout_dir: run_enc\ndata:\n  train: [spd]\n  val: [spd]\nstages:\n"
                           "  - name: vonly\n    preset: tiny\n    epochs: 1\n    batch_size: 2\n    max_steps: 2\n"
                           "    ablations: {infrastructure: false}\n"
                           "  - name: cells\n    preset: tiny\n    epochs: 1\n    batch_size: 2\n    max_steps: 2\n"
                           "    hazard_token: true\n    init_from: vonly\n    encoder_only: true\n";
  std::string out;
  ASSERT_EQ(run("enc_only", head + "    hazard_cell_weight: 1\n", out), 0) << out;
  seal::model::PlannerOptions o;
  o.model_path = (dir_ / "run_enc" / "cells.pt").string();
  seal::model::Planner planner(o);
  EXPECT_TRUE(planner.info().hazard_token);
  EXPECT_FALSE(planner.info().hazard_context);
  // One world without hidden hazards: every validation frame has a target, none is marked, so the
  // frame AUC is 0.5 and the cross-entropy is that of the model's head.
  std::ifstream log(dir_ / "run_enc" / "cells_log.csv");
  std::string line, epoch_row;
  while (std::getline(log, line))
    if (line.rfind("epoch,", 0) == 0) epoch_row = line;
  ASSERT_FALSE(epoch_row.empty());
  EXPECT_EQ(epoch_row.substr(epoch_row.size() - 4), ",0.5") << epoch_row;
  const auto cells_val = epoch_row.substr(0, epoch_row.size() - 4);
  EXPECT_GT(std::stod(cells_val.substr(cells_val.rfind(',') + 1)), 0.0) << epoch_row;
  // seal-eval feeds the dataset's hazard-cell targets to the token on request, and refuses it for
  // a model without one.
  const auto oracle_eval = dir_ / "oracle_eval.json";
  const std::string eval_cmd = bin_ + "/seal-eval --quiet --threads 1 --oracle-hazard-map --data " +
                               (dir_ / "spd").string() + " --json " + oracle_eval.string() + " --checkpoint ";
  ASSERT_EQ(std::system((eval_cmd + (dir_ / "run_enc" / "cells.pt").string() + " > /dev/null 2>&1").c_str()), 0);
  EXPECT_TRUE(nlohmann::json::parse(std::ifstream(oracle_eval))["model"]["oracle_hazard_map"].get<bool>());
  const int rc = std::system((eval_cmd + (dir_ / "run_enc" / "vonly.pt").string() + " > /dev/null 2>&1").c_str());
  EXPECT_EQ(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, 2);
  // --hazard-maps-out writes the map each frame's token read; --hazard-maps feeds such a file back
  // (session 14): the model's own maps give the same plans, a bad or incomplete file is refused
  // with file, line and field.
  const std::string plain_eval = bin_ + "/seal-eval --quiet --threads 1 --data " + (dir_ / "spd").string() +
                                 " --checkpoint " + (dir_ / "run_enc" / "cells.pt").string();
  const auto maps = dir_ / "maps.csv";
  ASSERT_EQ(std::system((plain_eval + " --csv " + (dir_ / "own.csv").string() + " --hazard-maps-out " + maps.string() +
                         " > /dev/null 2>&1").c_str()),
            0);
  auto read_lines = [](const fs::path& p) {
    std::ifstream f(p);
    std::vector<std::string> lines;
    for (std::string l; std::getline(f, l);) lines.push_back(l);
    return lines;
  };
  const auto map_lines = read_lines(maps);
  const int cells = planner.info().tokens_per_view;
  ASSERT_GT(map_lines.size(), 2u);
  EXPECT_EQ(map_lines[0].rfind("sequence,frame,m0,m1,", 0), 0u) << map_lines[0];
  EXPECT_EQ(std::count(map_lines[1].begin(), map_lines[1].end(), ','), cells + 1) << map_lines[1];
  ASSERT_EQ(std::system((plain_eval + " --csv " + (dir_ / "fed.csv").string() + " --hazard-maps " + maps.string() +
                         " > /dev/null 2>&1").c_str()),
            0);
  auto without_timing = [&](const fs::path& p) {  // drop the inference_ms column (15th)
    auto lines = read_lines(p);
    for (auto& l : lines) {
      std::size_t at = 0;
      for (int k = 0; k < 14; ++k) at = l.find(',', at) + 1;
      l.erase(at, l.find(',', at) - at);
    }
    return lines;
  };
  const auto own_rows = without_timing(dir_ / "own.csv");
  EXPECT_EQ(own_rows.size(), map_lines.size());
  EXPECT_EQ(without_timing(dir_ / "fed.csv"), own_rows);
  auto fed_fails = [&](const std::string& name, const std::vector<std::string>& lines, const std::string& expected) {
    {
      std::ofstream f(dir_ / name);
      for (const auto& l : lines) f << l << "\n";
    }
    const auto log = dir_ / (name + ".log");
    const int code = std::system((plain_eval + " --hazard-maps " + (dir_ / name).string() + " > " + log.string() +
                                  " 2>&1").c_str());
    EXPECT_EQ(WIFEXITED(code) ? WEXITSTATUS(code) : -1, 2) << name;
    std::stringstream ss;
    ss << std::ifstream(log).rdbuf();
    EXPECT_NE(ss.str().find(expected), std::string::npos) << ss.str();
  };
  auto bad_value = map_lines;
  {
    auto& l = bad_value[2];
    std::size_t at = 0;
    for (int k = 0; k < 6; ++k) at = l.find(',', at) + 1;  // the 7th field is m4
    l.replace(at, l.find(',', at) - at, "1.5");
  }
  fed_fails("maps_bad.csv", bad_value, "maps_bad.csv:3: field 'm4' = '1.5': expected a number in [0, 1]");
  auto short_file = map_lines;
  short_file.pop_back();
  fed_fails("maps_short.csv", short_file, "has no row for sequence");
  fed_fails("maps_header.csv", {"sequence,frame,m0"}, "maps_header.csv:1: expected the header sequence,frame,m0..m");
  const int no_token = std::system((bin_ + "/seal-eval --quiet --threads 1 --data " + (dir_ / "spd").string() +
                                    " --checkpoint " + (dir_ / "run_enc" / "vonly.pt").string() + " --hazard-maps-out " +
                                    (dir_ / "none.csv").string() + " > /dev/null 2>&1")
                                       .c_str());
  EXPECT_EQ(WIFEXITED(no_token) ? WEXITSTATUS(no_token) : -1, 2);
  EXPECT_EQ(run("enc_only_none", head, out), 2) << out;
  EXPECT_NE(out.find("enc_only_none.yaml:21: field 'stages[1].encoder_only' = 'true': needs semantic_weight or "
                     "hazard_cell_weight > 0"),
            std::string::npos)
      << out;
  EXPECT_EQ(run("enc_only_kd", head + "    hazard_cell_weight: 1\n    distill_from: vonly\n", out), 2) << out;
  EXPECT_NE(out.find("enc_only_kd.yaml:21: field 'stages[1].encoder_only' = 'true': runs no decoder"), std::string::npos)
      << out;
  // The oracle hazard map (a diagnostic) needs the token it feeds.
  const std::string oracle = "seed: 3\nthreads: 1\nout_dir: run_oracle\ndata:\n  train: [spd]\nstages:\n"
                             "  - name: view\n    preset: tiny\n    oracle_hazard_map: true\n";
  EXPECT_EQ(run("oracle_no_token", oracle, out), 2) << out;
  EXPECT_NE(out.find("oracle_no_token.yaml:9: field 'stages[0].oracle_hazard_map' = 'true': feeds the hazard token"),
            std::string::npos)
      << out;
  ASSERT_EQ(run("oracle", oracle + "    hazard_token: true\n    epochs: 1\n    batch_size: 2\n    max_steps: 2\n", out), 0)
      << out;
  // Decoder input dropout: a probability below 1, and only where a decoder is trained.
  const std::string dd = "seed: 3\nthreads: 1\nout_dir: run_dd\ndata:\n  train: [spd]\nstages:\n"
                         "  - name: view\n    preset: tiny\n";
  EXPECT_EQ(run("dd_one", dd + "    decoder_input_dropout: 1\n", out), 2) << out;
  EXPECT_NE(out.find("dd_one.yaml:9: field 'stages[0].decoder_input_dropout' = '1': must be in [0, 1)"),
            std::string::npos)
      << out;
  EXPECT_EQ(run("dd_enc", dd + "    encoder_only: true\n    semantic_weight: 1\n    decoder_input_dropout: 0.2\n", out), 2)
      << out;
  EXPECT_NE(out.find("dd_enc.yaml:11: field 'stages[0].decoder_input_dropout' = '0.2': acts on the decoder"),
            std::string::npos)
      << out;
  ASSERT_EQ(run("dd", dd + "    decoder_input_dropout: 0.3\n    epochs: 1\n    batch_size: 2\n    max_steps: 2\n", out), 0)
      << out;
}

// seal-probe on a tiny checkpoint: a folder with hazard twins (both flag values), the probes
// fitted and scored, and the bad inputs a user meets first.
TEST_F(TrainCli, ProbeFitsTheHazardFlagAndRejectsFoldersWithoutIt) {
  std::string out;
  ASSERT_EQ(run("probe_model", config(""), out), 0) << out;
  const auto model = dir_ / "run" / "student.pt";
  const auto hz = dir_ / "hazards";
  std::string cmd = bin_ + "/seal-gen --out " + hz.string() +
                    " --sequences 40 --frames-per-sequence 2 --seed 5 --resolution 160x90 --threads 1 --no-maps"
                    " --hidden-hazards 1 --hazard-twins > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  int hazard_frames = 0, frames = 0;
  for (const auto& e : fs::directory_iterator(hz / "seal" / "frames")) {
    const auto j = nlohmann::json::parse(std::ifstream(e.path()));
    ++frames;
    hazard_frames += j.at("future_yield_hidden").get<int>() == 2;
  }
  ASSERT_EQ(frames, 80);
  ASSERT_GT(hazard_frames, 0);
  auto probe = [&](const std::string& args, const std::string& name) {
    const auto log = dir_ / (name + ".log");
    const std::string c = bin_ + "/seal-probe --quiet --threads 1 " + args + " > " + log.string() + " 2>&1";
    const int rc = std::system(c.c_str());
    std::stringstream ss;
    ss << std::ifstream(log).rdbuf();
    out = ss.str();
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  };
  const auto json_path = dir_ / "probe.json";
  ASSERT_EQ(probe("--checkpoint " + model.string() + " --train " + hz.string() + " --test " + hz.string() +
                      " --weight-decay 0.0001 --iterations 300 --json " + json_path.string(),
                  "probe"),
            0)
      << out;
  const auto j = nlohmann::json::parse(std::ifstream(json_path));
  EXPECT_EQ(j.at("train_frames").get<int>(), 80);
  EXPECT_EQ(j.at("test_frames").get<int>(), 80);
  EXPECT_NEAR(j.at("train_hazard_rate").get<double>(), hazard_frames / 80.0, 1e-6);
  seal::model::PlannerOptions o;
  o.model_path = model.string();
  seal::model::Planner planner(o);
  const int t = planner.info().tokens_per_view, d = planner.info().token_dim;
  EXPECT_EQ(j["probes"]["pixels"]["dims"].get<int>(), 3 * t);
  EXPECT_EQ(j["probes"]["vehicle"]["dims"].get<int>(), t * d);
  EXPECT_EQ(j["probes"]["infra"]["dims"].get<int>(), t * d);
  EXPECT_EQ(j["probes"]["both"]["dims"].get<int>(), 2 * t * d);
  for (const char* f : {"pixels", "vehicle", "infra", "both"}) {
    const double auc = j["probes"][f]["test_auc"].get<double>();
    EXPECT_TRUE(auc >= 0 && auc <= 1) << f << " " << auc;
  }
  // The test frames are the training frames here (80 % of them fitted, barely regularised), so
  // a probe that learns at all ranks them well: a broken fit or a flipped AUC lands near 0.5 or below.
  EXPECT_GT(j["probes"]["both"]["test_auc"].get<double>(), 0.8) << out;
  EXPECT_NE(out.find("| both |"), std::string::npos) << out;
  // The fixture's folder has no hidden hazards: every flag is 0.
  EXPECT_EQ(probe("--checkpoint " + model.string() + " --train " + (dir_ / "spd").string() + " --test " + hz.string(),
                  "probe_flat"),
            1);
  EXPECT_NE(out.find("every training frame has hazard flag 0"), std::string::npos) << out;
  EXPECT_EQ(probe("--checkpoint " + model.string() + " --train " + hz.string(), "probe_no_test"), 2);
  EXPECT_NE(out.find("--test"), std::string::npos) << out;
  EXPECT_EQ(probe("--checkpoint " + (dir_ / "missing.pt").string() + " --train " + hz.string() + " --test " + hz.string(),
                  "probe_missing"),
            1);
  EXPECT_NE(out.find("missing.pt"), std::string::npos) << out;
}

}  // namespace
