// Word-level tokenizer for scene descriptions (the text E of the paper). Plain C++.
//
// Normalisation: lower-case ASCII; a word is a run of letters; every digit and every '.'
// between digits is its own token (so "12.5 m/s" -> "1" "2" "." "5" "m" "s" and numbers
// never fall out of the vocabulary); all other characters separate words. The vocabulary is
// built from a training corpus (words seen at least `min_count` times) and stored in the
// checkpoint. Ids: 0 [PAD], 1 [UNK], 2 [CLS], then words sorted by (count desc, word asc) —
// deterministic for a given corpus. Thread-safe for concurrent encode() calls.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace seal::model {

class TextTokenizer {
 public:
  static constexpr std::int64_t kPad = 0;
  static constexpr std::int64_t kUnk = 1;
  static constexpr std::int64_t kCls = 2;

  // An empty vocabulary (only the special tokens).
  TextTokenizer();

  // Builds the vocabulary from `corpus`, keeping at most `max_words` words seen at least
  // `min_count` times.
  [[nodiscard]] static TextTokenizer build(const std::vector<std::string>& corpus,
                                           std::size_t max_words = 4000, int min_count = 1);

  // The normalised pieces of `text` (see file comment), before the vocabulary lookup.
  [[nodiscard]] static std::vector<std::string> split(std::string_view text);

  // [CLS] followed by the ids of split(text), truncated to `max_tokens` (>= 1) in total.
  [[nodiscard]] std::vector<std::int64_t> encode(std::string_view text,
                                                 std::size_t max_tokens) const;

  // The word of an id ("[PAD]", "[UNK]", "[CLS]" for the specials); throws std::out_of_range.
  [[nodiscard]] const std::string& word(std::int64_t id) const;
  [[nodiscard]] std::size_t vocab_size() const { return words_.size(); }

  // One word per line, in id order (specials included). from_text throws std::invalid_argument
  // when the specials are missing or a word repeats.
  [[nodiscard]] std::string to_text() const;
  [[nodiscard]] static TextTokenizer from_text(const std::string& text);

 private:
  std::vector<std::string> words_;
  std::unordered_map<std::string, std::int64_t> ids_;
};

}  // namespace seal::model
