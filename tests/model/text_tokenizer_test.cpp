// Scene-description tokenizer: normalisation, vocabulary order, truncation, round trip.
#include "seal/model/text_tokenizer.hpp"

#include <gtest/gtest.h>

namespace seal::model {
namespace {

TEST(TextTokenizer, SplitsWordsDigitsAndDecimalPoints) {
  const auto p = TextTokenizer::split("Ego at 12.5 m/s, FOG ahead.");
  const std::vector<std::string> want = {"ego", "at", "1", "2", ".", "5", "m", "s", "fog", "ahead"};
  EXPECT_EQ(p, want);
  EXPECT_TRUE(TextTokenizer::split("  ,;  ").empty());
}

TEST(TextTokenizer, VocabularyIsSortedByCountThenWord) {
  const auto t = TextTokenizer::build({"b a a", "c b a"});
  ASSERT_EQ(t.vocab_size(), 6u);
  EXPECT_EQ(t.word(3), "a");
  EXPECT_EQ(t.word(4), "b");
  EXPECT_EQ(t.word(5), "c");
  const auto ids = t.encode("a zebra c", 10);
  EXPECT_EQ(ids, (std::vector<std::int64_t>{TextTokenizer::kCls, 3, TextTokenizer::kUnk, 5}));
  EXPECT_EQ(t.encode("a a a a a", 3).size(), 3u);
  EXPECT_THROW((void)t.word(6), std::out_of_range);
  EXPECT_THROW((void)t.encode("a", 0), std::invalid_argument);
}

TEST(TextTokenizer, TextRoundTripAndCorruptVocabulary) {
  const auto t = TextTokenizer::build({"snow on the road", "fog at the junction"}, 3);
  EXPECT_EQ(t.vocab_size(), 6u);  // max_words caps the vocabulary
  const auto back = TextTokenizer::from_text(t.to_text());
  EXPECT_EQ(back.to_text(), t.to_text());
  EXPECT_EQ(back.encode("the fog", 8), t.encode("the fog", 8));
  EXPECT_THROW(TextTokenizer::from_text("hello\n"), std::invalid_argument);
  EXPECT_THROW(TextTokenizer::from_text("[PAD]\n[UNK]\n[CLS]\nx\nx\n"), std::invalid_argument);
}

}  // namespace
}  // namespace seal::model
