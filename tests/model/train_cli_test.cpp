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
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "seal/common/config.hpp"
#include "seal/common/files.hpp"
#include "seal/model/config.hpp"
#include "seal/model/planner.hpp"
#include "tool_runner.hpp"

namespace {

namespace fs = std::filesystem;
using namespace seal::model::testing;

class TrainCli : public ::testing::Test {
 protected:
  // The tools run in dir_, where the configs' relative paths (out_dir: run, train: [spd]) point.
  static void SetUpTestSuite() {
    ASSERT_FALSE(bin_dir().empty()) << "SEAL_BIN_DIR";
    dir_ = fresh_dir("seal_train_cli_test");
    fs::current_path(dir_);
    std::string out;
    ASSERT_EQ(
        gen("spd", "--sequences 1 --frames-per-sequence 4 --seed 7 --resolution 320x180 --no-maps",
            out),
        0)
        << out;
  }
  static void TearDownTestSuite() {
    fs::current_path(fs::temp_directory_path());
    fs::remove_all(dir_);
  }

  // seal-gen into dir_/<folder> with `args` (one thread).
  static int gen(const std::string& folder, const std::string& args, std::string& out) {
    auto argv = words("--out " + (dir_ / folder).string() + " --threads 1 " + args);
    return run_tool("seal-gen", argv, &out);
  }

  // Writes `yaml` to a config file, runs seal-train on it with `args` after it (e.g. --set
  // overrides); returns the exit status and the combined output in `out`.
  static int run(const std::string& name, const std::string& yaml, std::string& out,
                 const std::vector<std::string>& args = {}) {
    const auto cfg = dir_ / (name + ".yaml");
    std::ofstream(cfg) << yaml;
    std::vector<std::string> argv{"--quiet", "--config", cfg.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    return run_tool("seal-train", argv, &out);
  }

  // seal-eval with `args` (one thread, quiet); the exit status, the output in `out`.
  static int eval_rc(const std::string& args, std::string& out) {
    return run_tool("seal-eval", words("--quiet --threads 1 " + args), &out);
  }

  // seal-eval of `checkpoint` on the generated frames; returns its results JSON.
  static nlohmann::json eval(const fs::path& checkpoint, const std::string& name) {
    const auto json_path = dir_ / (name + ".json");
    std::string out;
    EXPECT_EQ(
        eval_rc("--checkpoint " + checkpoint.string() + " --data spd --json " + json_path.string(),
                out),
        0)
        << out;
    return nlohmann::json::parse(std::ifstream(json_path));
  }

  static std::string config(const std::string& text_max_tokens_line) {
    return "seed: 3\nthreads: 1\nout_dir: run\ndata:\n  train: [spd]\nstages:\n"
           "  - name: student\n    preset: tiny\n" +
           text_max_tokens_line + "    epochs: 1\n    batch_size: 2\n    max_steps: 2\n";
  }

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

// --set seed=7 on a seed-3 file trains exactly what a seed-7 file trains (the checkpoint records
// the seed and is bit-reproducible), and out_dir given by --set is where the outputs land.
TEST_F(TrainCli, SetOverridesTheSeedAndTheOutputFolder) {
  std::string out;
  ASSERT_EQ(run("seed3", config(""), out, words("--set out_dir=run_seed3")), 0) << out;
  std::string seed7 = config("");
  seed7.replace(seed7.find("seed: 3"), 7, "seed: 7");
  ASSERT_EQ(run("seed7_file", seed7, out, words("--set out_dir=run_seed7_file")), 0) << out;
  ASSERT_EQ(run("seed7_set", config(""), out, words("--set seed=7 --set out_dir=run_seed7_set")), 0)
      << out;
  const auto from_file = slurp(dir_ / "run_seed7_file" / "student.pt");
  const auto from_set = slurp(dir_ / "run_seed7_set" / "student.pt");
  const auto seed3 = slurp(dir_ / "run_seed3" / "student.pt");
  ASSERT_FALSE(from_file.empty());
  EXPECT_TRUE(from_set == from_file)
      << "--set seed=7 trained another model than seed: 7 in the file";
  EXPECT_FALSE(seed3 == from_set) << "--set seed=7 did not change the seed";
  // The checkpoint's metadata records the seed it was trained with (stored uncompressed).
  EXPECT_NE(from_set.find("seed=7\n"), std::string::npos);
  EXPECT_NE(seed3.find("seed=3\n"), std::string::npos);
  // The later of two --set of one field wins.
  ASSERT_EQ(run("seed_twice", config(""), out,
                words("--set seed=3 --set seed=7 --set out_dir=run_seed_twice")),
            0)
      << out;
  EXPECT_TRUE(slurp(dir_ / "run_seed_twice" / "student.pt") == from_file);
}

// Nested fields, by dotted path with list indices (stages.0.x or stages[0].x), a list value in
// YAML syntax, and a field the file does not have.
TEST_F(TrainCli, SetReachesNestedFieldsOfTheConfig) {
  std::string out;
  ASSERT_EQ(run("set_nested", config(""), out,
                {"--set", "out_dir=run_nested", "--set", "stages.0.text_max_tokens=24", "--set",
                 "stages[0].ablations={infrastructure: false}", "--set", "data.max_train=3",
                 "--set", "data.train=[spd]"}),
            0)
      << out;
  EXPECT_NE(out.find("3 training samples"), std::string::npos) << out;
  seal::model::PlannerOptions o;
  o.model_path = (dir_ / "run_nested" / "student.pt").string();
  seal::model::Planner planner(o);
  EXPECT_EQ(planner.info().text_max_tokens, 24);
  EXPECT_FALSE(planner.info().ablations.infrastructure);
  // A relative path given by --set resolves as the same value in the file does (from the working
  // directory, not from the config file's folder): a config in a subfolder still finds spd/.
  fs::create_directories(dir_ / "configs");
  std::ofstream(dir_ / "configs" / "sub.yaml") << config("");
  ASSERT_EQ(
      run_tool(
          "seal-train",
          words("--quiet --config configs/sub.yaml --set out_dir=run_sub --set data.train=spd"),
          &out),
      0)
      << out;
  EXPECT_TRUE(fs::exists(dir_ / "run_sub" / "student.pt"));
  EXPECT_FALSE(fs::exists(dir_ / "configs" / "run_sub"));
}

// An unknown field, a bad value, a missing list entry or a malformed --set: exit 2 and a message
// that names --set and the field (not the config file's lines).
TEST_F(TrainCli, SetRejectsUnknownFieldsAndBadValuesNamingTheField) {
  // {--set argument, the error seal-train prints}; every one exits 2.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"seeds=7", "--set:0:0: seeds: unknown field"},
      {"stages.0.epoch=2", "--set:0:0: stages[0].epoch: unknown field"},
      {"stages.0.epochs=many", "--set:0:0: stages[0].epochs: expected an integer, got 'many'"},
      {"stages[0].lr=2", "--set:0:0: stages[0].lr: value 2 out of range (0, 1)"},
      {"stages.0.ablations.view=false", "--set:0:0: stages[0].ablations.view: unknown field"},
      {"stages.1.epochs=2",
       "--set:0:0: stages.1.epochs: index 1 is past the end of the list (1 items)"},
      {"seed.x=1", "--set:0:0: seed.x: 'seed' is not a mapping or a list"},
      {"seed", "--set:0:0: seed: expected key.path=value"},
      {"seed=[1", "--set:0:0: seed: value is not valid YAML"},
      // A cross-field rule broken by --set names --set too.
      {"stages.0.hazard_context=true",
       "--set:0:0: stages[0].hazard_context: shapes the hazard token's head"},
  };
  std::string out;
  for (const auto& [set, expected] : cases) {
    EXPECT_EQ(run("set_error", config(""), out, {"--set", set}), 2) << set << "\n" << out;
    EXPECT_NE(out.find(expected), std::string::npos) << set << "\n" << out;
  }
  // A value of the file keeps its line and column beside a --set.
  EXPECT_EQ(run("set_file_error", config("    text_max_tokens: 1\n"), out, words("--set seed=7")),
            2)
      << out;
  EXPECT_NE(out.find("set_file_error.yaml:9:22: stages[0].text_max_tokens: expected one of: 0 (the "
                     "preset's); a "
                     "length in [2, 1024]; got '1'"),
            std::string::npos)
      << out;
}

TEST_F(TrainCli, HelpDescribesSet) {
  std::string out;
  EXPECT_EQ(run("help", config(""), out, {"--help"}), 0) << out;
  EXPECT_NE(out.find("--set"), std::string::npos) << out;
  EXPECT_NE(out.find("key.path=value"), std::string::npos) << out;
}

TEST_F(TrainCli, SealEvalRefusesAnOutputFolderItCannotCreateBeforeEvaluating) {
  // --json under a regular file: bad input (exit 2) naming the path, before any frame is
  // planned (the folder was created only when the results were written, and that threw).
  std::ofstream(dir_ / "a-file") << "x";
  const char* src = std::getenv("SEAL_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  const fs::path json_path = dir_ / "a-file" / "out" / "r.json";
  std::string out;
  EXPECT_EQ(eval_rc("--checkpoint " + (fs::path(src) / "models/seal-base.pt").string() +
                        " --data spd --json " + json_path.string(),
                    out),
            2)
      << out;
  EXPECT_NE(out.find("cannot create the folder of --json " + json_path.parent_path().string() +
                     ": Not a directory"),
            std::string::npos)
      << out;
}

TEST_F(TrainCli, BadTextMaxTokensNamesFileLineFieldAndValue) {
  std::string out;
  EXPECT_EQ(run("bad_text", config("    text_max_tokens: 1\n"), out), 2) << out;
  EXPECT_NE(out.find("bad_text.yaml:9:22: stages[0].text_max_tokens: expected one of: 0 (the "
                     "preset's); a length in [2, 1024]; got '1'"),
            std::string::npos)
      << out;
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
  EXPECT_NE(
      out.find("bad_hazard.yaml:9:20: stages[0].hazard_weight: value -1 out of range [0, inf)"),
      std::string::npos)
      << out;
}

TEST_F(TrainCli, InitFromStartsAStageFromAnEarlierOneAndRejectsItWithEncoderFrom) {
  const std::string head =
      "seed: 3\nthreads: 1\nout_dir: run_init\ndata:\n  train: [spd]\nstages:\n"
      "  - name: vonly\n    preset: tiny\n    epochs: 1\n    batch_size: 2\n    max_steps: 2\n"
      "    ablations: {infrastructure: false}\n"
      "  - name: view\n    preset: tiny\n    epochs: 1\n    batch_size: 2\n    max_steps: 2\n";
  std::string out;
  ASSERT_EQ(run("init", head + "    init_from: vonly\n", out), 0) << out;
  seal::model::PlannerOptions o;
  o.model_path = (dir_ / "run_init" / "view.pt").string();
  seal::model::Planner planner(o);
  EXPECT_TRUE(planner.info().ablations.infrastructure);
  EXPECT_EQ(run("init_both", head + "    init_from: vonly\n    encoder_from: vonly\n", out), 2)
      << out;
  EXPECT_NE(out.find("init_both.yaml:18:16: stages[1].init_from: not with encoder_from"),
            std::string::npos)
      << out;
  EXPECT_EQ(run("init_wide", head + "    init_from: vonly\n    text_max_tokens: 24\n", out), 2)
      << out;
  EXPECT_NE(out.find("differs from this stage's"), std::string::npos) << out;
  // hazard_token reaches the model; it is refused on a vehicle-only stage.
  ASSERT_EQ(run("init_token", head + "    init_from: vonly\n    hazard_token: true\n", out), 0)
      << out;
  seal::model::Planner token_planner(o);
  EXPECT_TRUE(token_planner.info().hazard_token);
  EXPECT_FALSE(planner.info().hazard_token);
  const std::string vonly_token =
      "seed: 3\nthreads: 1\nout_dir: run_token\ndata:\n  train: [spd]\nstages:\n"
      "  - name: vonly\n    preset: tiny\n    hazard_token: true\n"
      "    ablations: {infrastructure: false}\n";
  EXPECT_EQ(run("token_vonly", vonly_token, out), 2) << out;
  EXPECT_NE(
      out.find("token_vonly.yaml:9:19: stages[0].hazard_token: needs the infrastructure view"),
      std::string::npos)
      << out;
  // hazard_context shapes the token's head: refused without hazard_token.
  const std::string no_token =
      "seed: 3\nthreads: 1\nout_dir: run_ctx\ndata:\n  train: [spd]\nstages:\n"
      "  - name: view\n    preset: tiny\n    hazard_context: true\n";
  EXPECT_EQ(run("ctx_no_token", no_token, out), 2) << out;
  EXPECT_NE(
      out.find("ctx_no_token.yaml:9:21: stages[0].hazard_context: shapes the hazard token's head"),
      std::string::npos)
      << out;
  EXPECT_NE(out.find("needs hazard_token: true"), std::string::npos) << out;
}

// data.vocabulary_from: a stage trained on more folders than the model it starts
// from keeps that model's text vocabulary (built from the listed folders) so init_from works.
TEST_F(TrainCli, VocabularyFromLetsInitFromTrainOnMoreFolders) {
  std::string out;
  ASSERT_EQ(
      gen("spd_more",
          "--sequences 2 --frames-per-sequence 3 --seed 8 --resolution 320x180 --no-maps", out),
      0)
      << out;
  const std::string stage =
      "  - name: s\n    preset: tiny\n    epochs: 1\n    batch_size: 2\n    max_steps: 2\n";
  ASSERT_EQ(
      run("vocab_base",
          "seed: 3\nthreads: 1\nout_dir: run_vocab_base\ndata:\n  train: [spd]\nstages:\n" + stage,
          out),
      0)
      << out;
  const std::string more =
      "seed: 3\nthreads: 1\nout_dir: run_vocab_more\ndata:\n  train: [spd, spd_more]\n";
  const std::string init = "stages:\n" + stage + "    init_from: run_vocab_base/s.pt\n";
  // The premise: the two folders' descriptions give another vocabulary (word counts order it).
  EXPECT_EQ(run("vocab_refused", more + init, out), 2) << out;
  EXPECT_NE(out.find("its text vocabulary differs"), std::string::npos) << out;
  ASSERT_EQ(run("vocab_kept", more + "  vocabulary_from: [spd]\n" + init, out), 0) << out;
  EXPECT_NE(out.find("text vocabulary from 4 descriptions of data.vocabulary_from"),
            std::string::npos)
      << out;
  seal::model::PlannerOptions o;
  o.model_path = (dir_ / "run_vocab_more" / "s.pt").string();
  EXPECT_NO_THROW(seal::model::Planner planner(o));
  // A folder that is not an SPD folder, and an empty list.
  EXPECT_EQ(run("vocab_missing", more + "  vocabulary_from: [nope]\n" + init, out), 2) << out;
  EXPECT_NE(out.find("data.vocabulary_from: nope"), std::string::npos) << out;
  EXPECT_EQ(run("vocab_empty", more + "  vocabulary_from: []\n" + init, out), 2) << out;
  EXPECT_NE(
      out.find("vocab_empty.yaml:6:20: data.vocabulary_from: expected at least 1 items, got 0"),
      std::string::npos)
      << out;
}

// encoder_only: a stage that trains only the image encoder and the hazard-cell head
// from an earlier stage, scored on the validation folder in the CSV; the combinations it cannot
// train are refused with file, line, field and value.
TEST_F(TrainCli, EncoderOnlyStageScoresTheCellHeadOnValidationAndRejectsWhatItCannotTrain) {
  const std::string head =
      "seed: 3\nthreads: 1\nout_dir: run_enc\ndata:\n  train: [spd]\n  val: [spd]\nstages:\n"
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
  const std::string oracle_args =
      "--oracle-hazard-map --data spd --json " + oracle_eval.string() + " --checkpoint ";
  ASSERT_EQ(eval_rc(oracle_args + "run_enc/cells.pt", out), 0) << out;
  const auto oracle_json = nlohmann::json::parse(std::ifstream(oracle_eval));
  EXPECT_TRUE(oracle_json["model"]["oracle_hazard_map"].get<bool>());
  // No frame of this folder is marked: the map's frame AUC is undefined and written as null.
  EXPECT_EQ(oracle_json["hazard_map"]["source"], "oracle");
  EXPECT_EQ(oracle_json["hazard_map"]["marked"], 0);
  EXPECT_EQ(oracle_json["hazard_map"]["frames"], oracle_json["overall"]["frames"]);
  EXPECT_TRUE(oracle_json["hazard_map"]["frame_auc"].is_null()) << oracle_json["hazard_map"];
  EXPECT_EQ(eval_rc(oracle_args + "run_enc/vonly.pt", out), 2) << out;
  // --hazard-maps-out writes the map each frame's token read; --hazard-maps feeds such a file
  // back: the model's own maps give the same plans, a bad or incomplete file is refused with
  // file, line and field.
  const std::string plain_eval = "--data spd --checkpoint run_enc/cells.pt";
  const auto maps = dir_ / "maps.csv";
  ASSERT_EQ(eval_rc(plain_eval + " --csv own.csv --hazard-maps-out " + maps.string(), out), 0)
      << out;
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
  ASSERT_EQ(eval_rc(plain_eval + " --csv fed.csv --hazard-maps " + maps.string(), out), 0) << out;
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
  auto fed_fails = [&](const std::string& name, const std::vector<std::string>& lines,
                       const std::string& expected) {
    {
      std::ofstream f(dir_ / name);
      for (const auto& l : lines) f << l << "\n";
    }
    std::string fed_log;
    EXPECT_EQ(eval_rc(plain_eval + " --hazard-maps " + name, fed_log), 2) << name;
    EXPECT_NE(fed_log.find(expected), std::string::npos) << fed_log;
  };
  auto bad_value = map_lines;
  {
    auto& l = bad_value[2];
    std::size_t at = 0;
    for (int k = 0; k < 6; ++k) at = l.find(',', at) + 1;  // the 7th field is m4
    l.replace(at, l.find(',', at) - at, "1.5");
  }
  fed_fails("maps_bad.csv", bad_value,
            "maps_bad.csv:3: field 'm4' = '1.5': expected a number in [0, 1]");
  auto short_file = map_lines;
  short_file.pop_back();
  fed_fails("maps_short.csv", short_file, "has no row for sequence");
  fed_fails("maps_header.csv", {"sequence,frame,m0"},
            "maps_header.csv:1: expected the header sequence,frame,m0..m");
  EXPECT_EQ(eval_rc("--data spd --checkpoint run_enc/vonly.pt --hazard-maps-out none.csv", out), 2)
      << out;
  EXPECT_EQ(run("enc_only_none", head, out), 2) << out;
  EXPECT_NE(out.find("enc_only_none.yaml:21:19: stages[1].encoder_only: needs semantic_weight or "
                     "hazard_cell_weight > 0"),
            std::string::npos)
      << out;
  EXPECT_EQ(run("enc_only_kd", head + "    hazard_cell_weight: 1\n    distill_from: vonly\n", out),
            2)
      << out;
  EXPECT_NE(out.find("enc_only_kd.yaml:21:19: stages[1].encoder_only: runs no decoder"),
            std::string::npos)
      << out;
  // The oracle hazard map (a diagnostic) needs the token it feeds.
  const std::string oracle =
      "seed: 3\nthreads: 1\nout_dir: run_oracle\ndata:\n  train: [spd]\nstages:\n"
      "  - name: view\n    preset: tiny\n    oracle_hazard_map: true\n";
  EXPECT_EQ(run("oracle_no_token", oracle, out), 2) << out;
  EXPECT_NE(
      out.find("oracle_no_token.yaml:9:24: stages[0].oracle_hazard_map: feeds the hazard token"),
      std::string::npos)
      << out;
  ASSERT_EQ(
      run("oracle",
          oracle + "    hazard_token: true\n    epochs: 1\n    batch_size: 2\n    max_steps: 2\n",
          out),
      0)
      << out;
  // Decoder input dropout: a probability below 1, and only where a decoder is trained.
  const std::string dd =
      "seed: 3\nthreads: 1\nout_dir: run_dd\ndata:\n  train: [spd]\nstages:\n"
      "  - name: view\n    preset: tiny\n";
  EXPECT_EQ(run("dd_one", dd + "    decoder_input_dropout: 1\n", out), 2) << out;
  EXPECT_NE(
      out.find("dd_one.yaml:9:28: stages[0].decoder_input_dropout: value 1 out of range [0, 1)"),
      std::string::npos)
      << out;
  EXPECT_EQ(
      run("dd_enc",
          dd + "    encoder_only: true\n    semantic_weight: 1\n    decoder_input_dropout: 0.2\n",
          out),
      2)
      << out;
  EXPECT_NE(out.find("dd_enc.yaml:11:28: stages[0].decoder_input_dropout: acts on the decoder"),
            std::string::npos)
      << out;
  ASSERT_EQ(run("dd",
                dd + "    decoder_input_dropout: 0.3\n    epochs: 1\n    batch_size: 2\n    "
                     "max_steps: 2\n",
                out),
            0)
      << out;
}

// Cross-fitting: seal-eval --world-folds / --fold splits a folder by world (weather
// copies and hazard twins stay with their original), seal-train's data.world_folds /
// leave_out_fold drops one fold's worlds, and a stage's hazard_maps feeds such maps to the token
// in training; the bad inputs are refused with file, line, field and value.
TEST_F(TrainCli, CrossFittingSplitsByWorldAndTrainsOnGivenMaps) {
  const auto xf = dir_ / "xfit";
  std::string out;
  ASSERT_EQ(gen("xfit",
                "--sequences 6 --frames-per-sequence 2 --seed 5 --resolution 160x90 --no-maps "
                "--hidden-hazards 1"
                " --hazard-twins",
                out),
            0)
      << out;
  ASSERT_EQ(
      run_tool(
          "seal-weather",
          words("--in xfit --out xfit --weather snow --sequences 0000 --jobs 1 --score-width 64"
                " --contact-rows 0 --no-progress"),
          &out),
      0)
      << out;
  // Each sequence's world, from the sidecar's source_sequence links.
  const auto seqs =
      nlohmann::json::parse(std::ifstream(xf / "seal" / "sequences.json")).at("sequences");
  std::map<std::string, std::string> world;
  for (const auto& [id, e] : seqs.items()) {
    std::string w = id;
    for (int hops = 0; hops < 8 && seqs.contains(w) && seqs[w].value("source_sequence", w) != w;
         ++hops)
      w = seqs[w]["source_sequence"].get<std::string>();
    world[id] = w;
  }
  std::set<std::string> worlds;
  for (const auto& [id, w] : world) worlds.insert(w);
  ASSERT_GE(worlds.size(), 3u);
  ASSERT_LT(worlds.size(), world.size());  // twins and the weather copy share a world
  int frames = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(xf / "seal" / "frames")) ++frames;

  const std::string model_cfg =
      "seed: 3\nthreads: 1\nout_dir: run_xf\ndata:\n  train: [xfit]\nstages:\n"
      "  - name: view\n    preset: tiny\n    hazard_token: true\n"
      "    epochs: 1\n    batch_size: 2\n    max_steps: 2\n";
  ASSERT_EQ(run("xf_model", model_cfg, out), 0) << out;
  const auto model = dir_ / "run_xf" / "view.pt";
  auto xf_eval = [&](const std::string& args) {
    return eval_rc("--checkpoint " + model.string() + " --data xfit " + args, out);
  };
  // The two folds' maps: every frame in exactly one, every world in exactly one fold.
  std::map<std::string, int> fold_of_world;
  std::size_t rows[2] = {0, 0};
  for (int f = 0; f < 2; ++f) {
    const auto maps = dir_ / ("xf_maps" + std::to_string(f) + ".csv");
    const auto json_path = dir_ / ("xf_eval" + std::to_string(f) + ".json");
    ASSERT_EQ(xf_eval("--world-folds 2 --fold " + std::to_string(f) + " --hazard-maps-out " +
                      maps.string() + " --json " + json_path.string()),
              0)
        << out;
    const auto j = nlohmann::json::parse(std::ifstream(json_path));
    EXPECT_EQ(j["data"]["world_folds"], 2);
    EXPECT_EQ(j["data"]["fold"], f);
    std::ifstream in(maps);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      const auto seq = line.substr(0, line.find(','));
      ASSERT_TRUE(world.count(seq)) << line;
      const auto [it, fresh] = fold_of_world.emplace(world[seq], f);
      EXPECT_EQ(it->second, f) << "world " << world[seq] << " in both folds";
      ++rows[f];
    }
    EXPECT_EQ(j["overall"]["frames"].get<std::size_t>(), rows[f]);
  }
  EXPECT_GT(rows[0], 0u);
  EXPECT_GT(rows[1], 0u);
  EXPECT_EQ(rows[0] + rows[1], static_cast<std::size_t>(frames));
  EXPECT_EQ(fold_of_world.size(), worlds.size());
  // seal-eval scores the map the token read as a frame detector: the oracle map (the
  // dataset's hazard-cell targets) is non-zero exactly on the frames whose sidecar says the expert
  // yields to a road user only the RSU sees, so its frame AUC is 1; the counts are the sidecar's.
  int labelled = 0, marked = 0;
  for (const auto& e : fs::directory_iterator(xf / "seal" / "frames")) {
    const int y = nlohmann::json::parse(std::ifstream(e.path())).value("future_yield_hidden", -1);
    labelled += y >= 0;
    marked += y == 2;
  }
  ASSERT_GT(marked, 0);
  ASSERT_LT(marked, labelled);
  const auto oracle_json = dir_ / "xf_oracle.json";
  ASSERT_EQ(xf_eval("--oracle-hazard-map --json " + oracle_json.string()), 0) << out;
  auto h = nlohmann::json::parse(std::ifstream(oracle_json))["hazard_map"];
  EXPECT_EQ(h["source"], "oracle");
  EXPECT_EQ(h["frames"], labelled);
  EXPECT_EQ(h["marked"], marked);
  EXPECT_DOUBLE_EQ(h["frame_auc"].get<double>(), 1.0) << h;
  EXPECT_NE(out.find("RSU hazard map the token read (oracle): frame AUC 1.000 over " +
                     std::to_string(labelled) + " frames, " + std::to_string(marked) + " marked"),
            std::string::npos)
      << out;
  // The model's own head (two training steps): some AUC, over the same frames; a vehicle-only
  // model has no map to score.
  const auto head_json = dir_ / "xf_head.json";
  ASSERT_EQ(xf_eval("--json " + head_json.string()), 0) << out;
  h = nlohmann::json::parse(std::ifstream(head_json))["hazard_map"];
  EXPECT_EQ(h["source"], "head");
  EXPECT_EQ(h["frames"], labelled);
  EXPECT_EQ(h["marked"], marked);
  EXPECT_GE(h["frame_auc"].get<double>(), 0.0);
  EXPECT_LE(h["frame_auc"].get<double>(), 1.0);
  EXPECT_EQ(xf_eval("--world-folds 2 --fold 2"), 2);
  EXPECT_NE(out.find("--fold 2 must be below --world-folds 2"), std::string::npos) << out;
  EXPECT_NE(xf_eval("--fold 1"), 0);
  EXPECT_NE(out.find("--world-folds"), std::string::npos) << out;

  // seal-train keeps the other fold's frames: as many as seal-eval found in fold 0. The text
  // vocabulary stays the whole folder's, so a stage can start from a model trained on all of it.
  const std::string data_head = "seed: 3\nthreads: 1\nout_dir: run_xf2\ndata:\n  train: [xfit]\n";
  const std::string stage =
      "stages:\n  - name: view\n    preset: tiny\n    hazard_token: true\n"
      "    epochs: 1\n    batch_size: 2\n    max_steps: 2\n";
  ASSERT_EQ(run("xf_leave_out",
                data_head + "  world_folds: 2\n  leave_out_fold: 1\n" + stage +
                    "    init_from: " + model.string() + "\n",
                out),
            0)
      << out;
  EXPECT_NE(out.find("world fold 1 of 2 left out: " + std::to_string(rows[0]) + " of " +
                     std::to_string(frames) + " training samples kept"),
            std::string::npos)
      << out;
  EXPECT_EQ(
      run("xf_fold_range", data_head + "  world_folds: 2\n  leave_out_fold: 2\n" + stage, out), 2)
      << out;
  EXPECT_NE(out.find("xf_fold_range.yaml:7:19: data.leave_out_fold: must be in [0, world_folds)"),
            std::string::npos)
      << out;
  EXPECT_EQ(run("xf_fold_alone", data_head + "  leave_out_fold: 0\n" + stage, out), 2) << out;
  EXPECT_NE(out.find("xf_fold_alone.yaml:6:19: data.leave_out_fold: needs data.world_folds"),
            std::string::npos)
      << out;

  // A stage's hazard_maps: both folds' files cover every frame; one alone, or one twice, is
  // refused.
  const std::string maps0 = (dir_ / "xf_maps0.csv").string(),
                    maps1 = (dir_ / "xf_maps1.csv").string();
  ASSERT_EQ(run("xf_given",
                data_head + stage + "    hazard_maps: [" + maps0 + ", " + maps1 + "]\n" +
                    "    hazard_map_dropout: 0.3\n",
                out),
            0)
      << out;
  EXPECT_NE(out.find("the hazard token reads the given maps of " + std::to_string(frames) +
                     " training frames"),
            std::string::npos)
      << out;
  EXPECT_EQ(run("xf_given_half", data_head + stage + "    hazard_maps: [" + maps0 + "]\n", out), 2)
      << out;
  EXPECT_NE(out.find("hazard_maps: no row for sequence"), std::string::npos) << out;
  EXPECT_NE(out.find("(" + std::to_string(rows[1]) + " of " + std::to_string(frames) +
                     " training frames with an infrastructure view missing)"),
            std::string::npos)
      << out;
  EXPECT_EQ(run("xf_given_twice",
                data_head + stage + "    hazard_maps: [" + maps0 + ", " + maps0 + "]\n", out),
            2)
      << out;
  EXPECT_NE(out.find("is in two files"), std::string::npos) << out;
  const std::string no_token =
      "stages:\n  - name: view\n    preset: tiny\n    hazard_maps: [" + maps0 + "]\n";
  EXPECT_EQ(run("xf_given_no_token", data_head + no_token, out), 2) << out;
  EXPECT_NE(out.find("xf_given_no_token.yaml:9:18: stages[0].hazard_maps: feed the hazard token"),
            std::string::npos)
      << out;
  EXPECT_EQ(run("xf_drop_alone", data_head + stage + "    hazard_map_dropout: 0.3\n", out), 2)
      << out;
  EXPECT_NE(
      out.find(
          "xf_drop_alone.yaml:13:25: stages[0].hazard_map_dropout: drops the token's given map"),
      std::string::npos)
      << out;
  EXPECT_EQ(
      run("xf_drop_one",
          data_head + stage + "    oracle_hazard_map: true\n    hazard_map_dropout: 1\n", out),
      2)
      << out;
  EXPECT_NE(
      out.find("xf_drop_one.yaml:14:25: stages[0].hazard_map_dropout: value 1 out of range [0, 1)"),
      std::string::npos)
      << out;
}

// seal-probe on a tiny checkpoint: a folder with hazard twins (both flag values), the probes
// fitted and scored, and the bad inputs a user meets first.
TEST_F(TrainCli, ProbeFitsTheHazardFlagAndRejectsFoldersWithoutIt) {
  std::string out;
  ASSERT_EQ(run("probe_model", config(""), out), 0) << out;
  const auto model = dir_ / "run" / "student.pt";
  const auto hz = dir_ / "hazards";
  ASSERT_EQ(gen("hazards",
                "--sequences 40 --frames-per-sequence 2 --seed 5 --resolution 160x90 --no-maps"
                " --hidden-hazards 1 --hazard-twins",
                out),
            0)
      << out;
  int hazard_frames = 0, frames = 0;
  for (const auto& e : fs::directory_iterator(hz / "seal" / "frames")) {
    const auto j = nlohmann::json::parse(std::ifstream(e.path()));
    ++frames;
    hazard_frames += j.at("future_yield_hidden").get<int>() == 2;
  }
  ASSERT_EQ(frames, 80);
  ASSERT_GT(hazard_frames, 0);
  auto probe = [&](const std::string& args) {
    return run_tool("seal-probe", words("--quiet --threads 1 " + args), &out);
  };
  const auto json_path = dir_ / "probe.json";
  ASSERT_EQ(
      probe("--checkpoint " + model.string() + " --train " + hz.string() + " --test " +
            hz.string() + " --weight-decay 0.0001 --iterations 300 --json " + json_path.string()),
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
  // a probe that learns at all ranks them well: a broken fit or a flipped AUC lands near 0.5 or
  // below.
  EXPECT_GT(j["probes"]["both"]["test_auc"].get<double>(), 0.8) << out;
  EXPECT_NE(out.find("| both |"), std::string::npos) << out;
  // The fixture's folder has no hidden hazards: every flag is 0.
  EXPECT_EQ(probe("--checkpoint " + model.string() + " --train " + (dir_ / "spd").string() +
                  " --test " + hz.string()),
            1);
  EXPECT_NE(out.find("every training frame has hazard flag 0"), std::string::npos) << out;
  EXPECT_EQ(probe("--checkpoint " + model.string() + " --train " + hz.string()), 2);
  EXPECT_NE(out.find("--test"), std::string::npos) << out;
  EXPECT_EQ(probe("--checkpoint " + (dir_ / "missing.pt").string() + " --train " + hz.string() +
                  " --test " + hz.string()),
            1);
  EXPECT_NE(out.find("missing.pt"), std::string::npos) << out;
}

// schemas/train-config.schema.json declares exactly the model's presets and ablation switches,
// and every shipped train config (models/, experiments/*/configs/) validates against it.
TEST(TrainConfigSchema, MatchesTheModelAndValidatesTheShippedConfigs) {
  const char* src = std::getenv("SEAL_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  const fs::path root(src);
  const seal::common::Schema schema(
      seal::common::read_file(root / "schemas" / "train-config.schema.json"));
  const auto& stage = schema.json()["definitions"]["stage"]["properties"];
  std::vector<std::string> presets = stage["preset"]["enum"], names = seal::model::preset_names();
  std::sort(presets.begin(), presets.end());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(presets, names);
  std::vector<std::string> switches;
  for (const auto& [name, _] : stage["ablations"]["properties"].items()) switches.push_back(name);
  auto ablations = seal::model::ablation_names();
  std::sort(switches.begin(), switches.end());
  std::sort(ablations.begin(), ablations.end());
  EXPECT_EQ(switches, ablations);
  std::vector<fs::path> configs;
  for (const auto& e : fs::directory_iterator(root / "models"))
    if (e.path().extension() == ".yaml") configs.push_back(e.path());
  if (fs::is_directory(root / "experiments"))
    for (const auto& e : fs::recursive_directory_iterator(root / "experiments"))
      if (e.path().extension() == ".yaml" && e.path().parent_path().filename() == "configs")
        configs.push_back(e.path());
  ASSERT_FALSE(configs.empty());
  for (const auto& c : configs) {
    try {
      schema.validate(seal::common::load_yaml_file(c), c.string());
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
  }
}

}  // namespace
