// The ONE image preprocessing path of the project: training, seal-eval and the vehicle agent all
// decode through decode_rgb(), so their pixels match bit for bit.
//
// decode_rgb(bytes, w, h):
//   1. reads the source size from the JPEG (SOFn marker) or PNG (IHDR) header without decoding;
//   2. picks cv::IMREAD_REDUCED_COLOR_8 / _4 / _2 when the target is at most 1/8, 1/4, 1/2 of the
//      source in BOTH dimensions (largest reduction that qualifies), else cv::IMREAD_COLOR;
//   3. cv::resize(INTER_AREA) to exactly w x h (skipped when the decoded size already matches);
//   4. BGR -> RGB. Output: packed RGB8, HWC, row-major, size w*h*3.
// Errors (corrupt, truncated, unknown format, zero/negative target, a header whose size exceeds
// the caps below or differs from the expected one) come back in the result with a reason,
// never as exceptions. All functions are thread-safe (no shared state).
//
// Caps (an image beyond them is refused before any pixel is decoded; a DAIR-V2X camera image is
// 1920x1080, under 1 MB as JPEG):
//   kMaxImageFileBytes  64 MiB per image file (read_image_file; larger files are not read);
//   kMaxImageSide       8192 px in either dimension of the header;
//   kMaxImagePixels     7680 x 4320 (8K UHD, 33.2 Mpx, ~100 MB decoded as RGB8).
// Files: only regular files are read (a FIFO, device such as /dev/zero, or directory is refused
// without blocking); a symlink is followed, a symlink loop is an error.
#pragma once

#include <cstddef>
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

inline constexpr std::uintmax_t kMaxImageFileBytes = std::uintmax_t{64} << 20;
inline constexpr int kMaxImageSide = 8192;
inline constexpr std::int64_t kMaxImagePixels = std::int64_t{7680} * 4320;

// Why an image could not be read or decoded (failure_name gives the key seal-eval / seal-train
// count frames under).
enum class ImageFailure {
  kNone,
  kMissing,            // no such file (or a dangling symlink)
  kUnreadable,         // cannot be opened / stat'ed / read (permissions, symlink loop, I/O)
  kNotRegularFile,     // FIFO, device, socket, directory
  kFileTooLarge,       // over kMaxImageFileBytes
  kEmptyFile,          // zero bytes
  kNotJpegOrPng,       // unknown magic or header truncated before the size
  kDimensionsOverCap,  // header size over kMaxImageSide / kMaxImagePixels
  kSizeMismatch,       // header size differs from the expected source size
  kCorrupt,            // the decoder failed, or an unexpected channel count
  kTruncated,          // JPEG without its end-of-image marker
  kBadTarget,          // target size <= 0 (a caller's error)
};
// "missing", "unreadable", "not_a_regular_file", "file_too_large", "empty_file",
// "not_jpeg_or_png", "dimensions_over_cap", "size_mismatch", "corrupt", "truncated",
// "bad_target"; "ok" for kNone.
[[nodiscard]] const char* failure_name(ImageFailure f);

// Result of a decode: ok() => image is valid; else failure and error say why.
struct [[nodiscard]] DecodeResult {
  RgbImage image;
  std::string error;
  ImageFailure failure = ImageFailure::kNone;
  int source_width = 0;  // from the header, when it was read
  int source_height = 0;
  [[nodiscard]] bool ok() const { return error.empty(); }
};

// The size the source image must have (e.g. its calibration's width / height); 0 = any.
struct SourceSize {
  int width = 0;
  int height = 0;
};

// A whole file's bytes, or why it could not be read.
struct [[nodiscard]] FileBytes {
  std::vector<std::uint8_t> bytes;
  std::string error;
  ImageFailure failure = ImageFailure::kNone;
  [[nodiscard]] bool ok() const { return error.empty(); }
};

// Reads a regular file of at most max_bytes (see the file comment); never blocks on a FIFO or
// device, never reads without end. The error names the path.
[[nodiscard]] FileBytes read_image_file(const std::filesystem::path& path,
                                        std::uintmax_t max_bytes = kMaxImageFileBytes);

enum class ImageFormat { kUnknown, kJpeg, kPng };

struct ImageHeader {
  ImageFormat format = ImageFormat::kUnknown;
  int width = 0;
  int height = 0;
};

// Reads format and size from the header bytes only; nullopt when not a well-formed JPEG/PNG
// header (truncated before the size, unknown magic).
[[nodiscard]] std::optional<ImageHeader> probe_image(std::span<const std::uint8_t> bytes);

// "" when a header of width x height is within kMaxImageSide / kMaxImagePixels, else why not.
[[nodiscard]] std::string dimensions_problem(int width, int height);

// Decodes JPEG/PNG bytes to RGB8 at target_width x target_height (see file comment). The
// header's size must be within the caps and, where `expected` gives one, equal to it.
[[nodiscard]] DecodeResult decode_rgb(std::span<const std::uint8_t> bytes, int target_width,
                                      int target_height, SourceSize expected = {});

// Reads a file (read_image_file) and decodes it as above; every error names the path.
[[nodiscard]] DecodeResult decode_rgb_file(const std::filesystem::path& path, int target_width,
                                           int target_height, SourceSize expected = {});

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

// read_image_file's bytes; nullopt when it fails (callers that need the reason use it).
[[nodiscard]] std::optional<std::vector<std::uint8_t>> read_file_bytes(
    const std::filesystem::path& path);

}  // namespace seal::scenarios
