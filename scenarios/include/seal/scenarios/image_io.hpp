// The ONE image preprocessing path of the project: training, seal-eval and the vehicle agent all
// decode through decode_rgb(), so their pixels match bit for bit.
//
// decode_rgb(bytes, w, h):
//   1. reads the source size from the JPEG (SOFn marker) or PNG (IHDR) header without decoding;
//   2. picks cv::IMREAD_REDUCED_COLOR_8 / _4 / _2 when the target is at most 1/8, 1/4, 1/2 of the
//      source in BOTH dimensions (largest reduction that qualifies), else cv::IMREAD_COLOR;
//   3. cv::resize(INTER_AREA) to exactly w x h (skipped when the decoded size already matches);
//   4. BGR -> RGB. Output: packed RGB8, HWC, row-major, size w*h*3.
// Errors (corrupt, truncated, unknown format, zero/negative target) come back in the result,
// never as exceptions. All functions are thread-safe (no shared state).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace seal::scenarios {

// Packed RGB8 image, HWC. data.size() == width * height * 3.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> data;
};

// Result of a decode: ok() => image is valid; else error says why.
struct [[nodiscard]] DecodeResult {
  RgbImage image;
  std::string error;
  [[nodiscard]] bool ok() const { return error.empty(); }
};

enum class ImageFormat { kUnknown, kJpeg, kPng };

struct ImageHeader {
  ImageFormat format = ImageFormat::kUnknown;
  int width = 0;
  int height = 0;
};

// Reads format and size from the header bytes only; nullopt when not a well-formed JPEG/PNG
// header (truncated before the size, unknown magic).
[[nodiscard]] std::optional<ImageHeader> probe_image(std::span<const std::uint8_t> bytes);

// Decodes JPEG/PNG bytes to RGB8 at target_width x target_height (see file comment).
[[nodiscard]] DecodeResult decode_rgb(std::span<const std::uint8_t> bytes, int target_width,
                                      int target_height);

// Reads a file and decodes it as above; a missing/unreadable file is an error in the result.
[[nodiscard]] DecodeResult decode_rgb_file(const std::filesystem::path& path, int target_width,
                                           int target_height);

// Decodes at the source resolution (no reduction, no resize).
[[nodiscard]] DecodeResult decode_rgb_full(std::span<const std::uint8_t> bytes);

// Encodes an RGB8 image. quality in [1, 100]; throws std::invalid_argument for an image whose
// data size does not match width*height*3 or a quality out of range (programming errors).
[[nodiscard]] std::vector<std::uint8_t> encode_jpeg(const RgbImage& rgb, int quality);
// PNG, compression level 0..9 (1 = fast, the default).
[[nodiscard]] std::vector<std::uint8_t> encode_png(const RgbImage& rgb, int compression = 1);

// `rgb` resized to exactly width x height by cv::INTER_AREA (a copy when the size matches).
// Throws std::invalid_argument for an image whose data size does not match or a target < 1.
[[nodiscard]] RgbImage resize_rgb(const RgbImage& rgb, int width, int height);

// Reads a whole file; nullopt when it cannot be opened.
[[nodiscard]] std::optional<std::vector<std::uint8_t>> read_file_bytes(
    const std::filesystem::path& path);

}  // namespace seal::scenarios
