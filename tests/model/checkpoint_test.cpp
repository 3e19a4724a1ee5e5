// Checkpoint IO: save/load gives bit-identical outputs; corrupt, truncated and mismatched
// files give CheckpointError naming the problem.
#include "checkpoint.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "modules.hpp"
#include "seal/model/text_tokenizer.hpp"

namespace seal::model {
namespace {

namespace fs = std::filesystem;

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string temp_path(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("seal_model_ckpt_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

nn::NetInputs inputs(const ModelConfig& c, std::int64_t b, std::int64_t vocab) {
  nn::NetInputs in;
  in.vehicle_tokens = torch::randn({b, c.tokens_per_view(), c.encoder_dim()});
  in.infra_tokens = torch::randn({b, c.tokens_per_view(), c.encoder_dim()});
  in.infra_present = torch::tensor({true, false}).slice(0, 0, b);
  in.text_ids = torch::randint(0, vocab, {b, 6}, torch::kLong);
  in.text_padding = torch::zeros({b, 6}, torch::kBool);
  in.labels = torch::tensor({1, 2}, torch::kLong).slice(0, 0, b);
  in.ego_speed = torch::tensor({3.0f, 7.5f}).slice(0, 0, b);
  return in;
}

// A tiny network (in eval mode) seeded with `seed`, built over `descriptions`; two samples'
// inputs, their encoding and random trajectory targets.
struct TinyNet {
  ModelConfig cfg = preset("tiny");
  TextTokenizer tok;
  nn::SealNet net{nullptr};
  nn::NetInputs in;
  nn::NetEncoded enc;
  torch::Tensor targets;
};

TinyNet tiny_net(std::uint64_t seed, const std::vector<std::string>& descriptions) {
  torch::manual_seed(seed);
  TinyNet t;
  t.tok = TextTokenizer::build(descriptions);
  t.net = nn::SealNet(t.cfg, static_cast<std::int64_t>(t.tok.vocab_size()));
  t.net->eval();
  t.in = inputs(t.cfg, 2, static_cast<std::int64_t>(t.tok.vocab_size()));
  torch::NoGradGuard ng;
  t.enc = t.net->encode(t.in);
  t.targets = torch::randint(1, 81, {2, kTrajectoryTokens}, torch::kLong);
  return t;
}

TEST(Checkpoint, SaveLoadGivesBitIdenticalOutputs) {
  auto [cfg, tok, net, in, enc, targets] =
      tiny_net(11, {"snowy road ahead", "fog at the junction 12.5 m"});
  torch::NoGradGuard ng;
  const auto logits = net->decode_teacher_forced(enc, targets);
  const auto tokens = net->generate(enc);
  const auto path = temp_path("a.pt");
  save_checkpoint(path, cfg, tok, net, {{"stage", "test"}});
  EXPECT_TRUE(is_seal_checkpoint(path));
  auto loaded = load_checkpoint(path, torch::kCPU);
  EXPECT_EQ(to_text(loaded.config), to_text(cfg));
  EXPECT_EQ(loaded.tokenizer.to_text(), tok.to_text());
  EXPECT_EQ(loaded.meta.at("stage"), "test");
  const auto enc2 = loaded.net->encode(in);
  EXPECT_TRUE(torch::equal(loaded.net->decode_teacher_forced(enc2, targets), logits));
  EXPECT_TRUE(torch::equal(loaded.net->generate(enc2), tokens));
}

// decode_teacher_forced's blank mask (TrainOptions::decoder_input_dropout): a blanked input is
// the BOS token, exactly as if the previous target had been BOS; outputs before it are
// unchanged (causal decoder); with every input blanked the targets no longer matter.
// Text records of zero bytes (the meta record of a checkpoint saved without metadata) round-trip;
// under `make asan` this failed with UBSan's "null pointer passed as argument 1" (memcpy).
TEST(Checkpoint, EmptyTextRecordRoundTrips) {
  const auto t = text_to_tensor("");
  EXPECT_EQ(t.numel(), 0);
  EXPECT_EQ(tensor_to_text(t), "");
  EXPECT_EQ(tensor_to_text(text_to_tensor(std::string("a\0b", 3))), std::string("a\0b", 3));
}

TEST(Checkpoint, BlankedDecoderInputsAreBos) {
  auto [cfg, tok, net, in, enc, targets] = tiny_net(12, {"snowy road ahead"});
  torch::NoGradGuard ng;
  const auto clean = net->decode_teacher_forced(enc, targets);
  auto none = torch::zeros({2, kTrajectoryTokens}, torch::kBool);
  EXPECT_TRUE(torch::equal(net->decode_teacher_forced(enc, targets, none), clean));
  const std::int64_t k = 7;
  auto one = none.clone();
  one[1][k] = true;  // sample 1, input position k (= target k-1)
  auto as_bos = targets.clone();
  as_bos[1][k - 1] = TrajectoryTokenizer::kBos;
  const auto blanked = net->decode_teacher_forced(enc, targets, one);
  EXPECT_TRUE(torch::equal(blanked, net->decode_teacher_forced(enc, as_bos)));
  EXPECT_TRUE(torch::equal(blanked[0], clean[0]));  // other sample untouched
  EXPECT_TRUE(
      torch::equal(blanked[1].slice(0, 0, k), clean[1].slice(0, 0, k)));  // before k untouched
  EXPECT_FALSE(
      torch::allclose(blanked[1].slice(0, k), clean[1].slice(0, k)));  // from k on it differs
  const auto all = torch::ones({2, kTrajectoryTokens}, torch::kBool);
  const auto other = torch::randint(1, 81, {2, kTrajectoryTokens}, torch::kLong);
  EXPECT_TRUE(torch::equal(net->decode_teacher_forced(enc, targets, all),
                           net->decode_teacher_forced(enc, other, all)));
  EXPECT_THROW((void)net->decode_teacher_forced(enc, targets, none.slice(1, 1)),
               c10::Error);  // wrong shape
  EXPECT_THROW((void)net->decode_teacher_forced(enc, targets, none.to(torch::kLong)),
               c10::Error);  // not bool
}

// ModelConfig::hazard_context's head, logit_t = w . GELU(A x_t + p_t + C c) + b (exact erf GELU),
// against values computed by hand: x_0 = (1, 2), x_1 = (-1, 0.5), c = (0.5, 1), A = I,
// p = ((0.5, -0.5), (0, 1)), C = ((1, 1), (0, -1)), w = (2, -1), b = 0.1:
// h_0 = (3, 0.5) -> 2 * 2.9959503 - 0.3457312 + 0.1 = 5.7461694; h_1 = (0.5, 0.5) -> 0.4457312;
// with c = 0, h_0 = (1.5, 1.5) -> 1.3997892 + 0.1 = 1.4997892.
TEST(Checkpoint, HazardCellMlpMatchesHandComputedLogits) {
  nn::HazardCellMlp head(2, 2, 2, 2);
  {
    torch::NoGradGuard ng;
    head->token->weight.copy_(torch::eye(2));
    head->token->bias.zero_();
    head->position.copy_(torch::tensor({0.5f, -0.5f, 0.0f, 1.0f}).view({2, 2}));
    head->context->weight.copy_(torch::tensor({1.0f, 1.0f, 0.0f, -1.0f}).view({2, 2}));
    head->context->bias.zero_();
    head->out->weight.copy_(torch::tensor({2.0f, -1.0f}).view({1, 2}));
    head->out->bias.fill_(0.1);
  }
  const auto x = torch::tensor({1.0f, 2.0f, -1.0f, 0.5f}).view({1, 2, 2});
  const auto logits = head(x, torch::tensor({0.5f, 1.0f}).view({1, 2}));
  ASSERT_EQ(logits.sizes(), torch::IntArrayRef({1, 2, 1}));
  EXPECT_NEAR(logits[0][0][0].item<double>(), 5.7461694, 1e-5);
  EXPECT_NEAR(logits[0][1][0].item<double>(), 0.4457312, 1e-5);
  EXPECT_NEAR(head(x, torch::zeros({1, 2}))[0][0][0].item<double>(), 1.4997892, 1e-5);
  EXPECT_THROW((void)head(x, torch::zeros({1, 3})), c10::Error);  // wrong context width
  EXPECT_THROW((void)head(x.view({1, 4, 1}), torch::zeros({1, 2})),
               c10::Error);  // wrong token grid
}

TEST(Checkpoint, CorruptTruncatedAndMissingFilesAreClearErrors) {
  EXPECT_THROW((void)load_checkpoint(temp_path("does_not_exist.pt"), torch::kCPU), CheckpointError);
  const auto junk = temp_path("junk.pt");
  std::ofstream(junk) << "this is not a checkpoint";
  try {
    (void)load_checkpoint(junk, torch::kCPU);
    FAIL() << "expected CheckpointError";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("junk.pt"), std::string::npos) << e.what();
  }
  // A truncated real checkpoint.
  torch::manual_seed(1);
  const auto cfg = preset("tiny");
  const TextTokenizer tok;
  nn::SealNet net(cfg, static_cast<std::int64_t>(tok.vocab_size()));
  const auto full = temp_path("full.pt");
  save_checkpoint(full, cfg, tok, net, {});
  const auto size = fs::file_size(full);
  const auto cut = temp_path("cut.pt");
  fs::copy_file(full, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, size / 2);
  EXPECT_THROW((void)load_checkpoint(cut, torch::kCPU), CheckpointError);
}

// 64 bytes flipped inside a stored weight tensor: the archive still reads (LibTorch does not check
// its zip CRCs) and every shape matches, so only the digest can tell.
TEST(Checkpoint, FlippedWeightBytesFailTheDigest) {
  TinyNet t = tiny_net(3, {"a car ahead"});
  auto& net = t.net;
  const auto path = temp_path("flipped.pt");
  save_checkpoint(path, t.cfg, t.tok, net, {{"stage", "test"}});
  EXPECT_NO_THROW((void)load_checkpoint(path, torch::kCPU));
  // The largest parameter's bytes, found in the file by their first 32 bytes.
  torch::Tensor big;
  for (const auto& p : net->named_parameters())
    if (!big.defined() || p.value().numel() > big.numel()) big = p.value().contiguous();
  ASSERT_GE(big.numel() * 4, 160);
  std::string bytes = read_bytes(path);
  const std::string head(static_cast<const char*>(big.data_ptr()), 32);
  const auto at = bytes.find(head);
  ASSERT_NE(at, std::string::npos) << "tensor bytes not found in the archive";
  for (std::size_t i = at + 64; i < at + 128; ++i) bytes[i] = static_cast<char>(~bytes[i]);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  try {
    (void)load_checkpoint(path, torch::kCPU);
    FAIL() << "expected CheckpointError";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("digest"), std::string::npos) << e.what();
  }
}

// An archive laid out by hand: the records a checkpoint has, without a digest.
void write_archive(const std::string& path, const char* format, const ModelConfig& cfg,
                   const TextTokenizer& tok, nn::SealNet& net) {
  torch::serialize::OutputArchive archive, net_archive;
  archive.write("format", text_to_tensor(format));
  archive.write("config", text_to_tensor(to_text(cfg)));
  archive.write("tokenizer", text_to_tensor(tok.to_text()));
  archive.write("meta", text_to_tensor(""));
  net->save(net_archive);
  archive.write("net", net_archive);
  archive.save_to(path);
}

// Files of the previous format (no digest record) still load.
TEST(Checkpoint, VersionOneFilesWithoutDigestStillLoad) {
  TinyNet t = tiny_net(4, {"a car ahead"});
  auto& net = t.net;
  const auto path = temp_path("v1.pt");
  write_archive(path, kCheckpointFormatV1, t.cfg, t.tok, net);
  const auto m = load_checkpoint(path, torch::kCPU);
  EXPECT_TRUE(
      torch::equal(m.net->named_parameters()[0].value(), net->named_parameters()[0].value()));
}

TEST(Checkpoint, MismatchedWeightsAreRejected) {
  torch::manual_seed(2);
  // Weights of a d=32 net stored under a config that claims d=64.
  auto cfg = preset("tiny");
  const TextTokenizer tok;
  nn::SealNet net(cfg, static_cast<std::int64_t>(tok.vocab_size()));
  auto lie = cfg;
  lie.d_model = 64;
  const auto path = temp_path("lie.pt");
  write_archive(path, kCheckpointFormat, lie, tok, net);
  try {
    (void)load_checkpoint(path, torch::kCPU);
    FAIL() << "expected CheckpointError";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("shape"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace seal::model
