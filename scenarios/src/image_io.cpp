// Image decode/encode: the single preprocessing path (see image_io.hpp).
#include "seal/scenarios/image_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace seal::scenarios {
namespace {

std::optional<ImageHeader> probe_png(std::span<const std::uint8_t> b) {
  // 8-byte signature, then the IHDR chunk: length(4) "IHDR"(4) width(4) height(4), big endian.
  if (b.size() < 24) return std::nullopt;
  if (b[12] != 'I' || b[13] != 'H' || b[14] != 'D' || b[15] != 'R') return std::nullopt;
  auto be32 = [&](std::size_t o) {
    return (std::uint32_t{b[o]} << 24) | (std::uint32_t{b[o + 1]} << 16) |
           (std::uint32_t{b[o + 2]} << 8) | std::uint32_t{b[o + 3]};
  };
  const std::uint32_t w = be32(16), h = be32(20);
  // PNG allows up to 2^31 - 1; the caps (decode_rgb) say whether it is decoded.
  if (w == 0 || h == 0 || w > 0x7fffffffu || h > 0x7fffffffu) return std::nullopt;
  return ImageHeader{ImageFormat::kPng, static_cast<int>(w), static_cast<int>(h)};
}

std::optional<ImageHeader> probe_jpeg(std::span<const std::uint8_t> b) {
  // Walk the marker segments until a start-of-frame (SOF0..SOF15 except DHT/JPG/DAC).
  std::size_t i = 2;
  while (i + 4 <= b.size()) {
    if (b[i] != 0xFF) return std::nullopt;
    std::uint8_t marker = b[i + 1];
    if (marker == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    if (marker == 0xD8 || (marker >= 0xD0 && marker <= 0xD7) || marker == 0x01) {
      i += 2;
      continue;
    }
    if (marker == 0xD9 || marker == 0xDA) return std::nullopt;  // EOI / SOS before SOF
    const std::size_t len = (std::size_t{b[i + 2]} << 8) | b[i + 3];
    if (len < 2) return std::nullopt;
    const bool sof =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      if (i + 9 > b.size()) return std::nullopt;
      const int h = (b[i + 5] << 8) | b[i + 6];
      const int w = (b[i + 7] << 8) | b[i + 8];
      if (w <= 0 || h <= 0) return std::nullopt;
      return ImageHeader{ImageFormat::kJpeg, w, h};
    }
    i += 2 + len;
  }
  return std::nullopt;
}

DecodeResult fail(ImageFailure f, std::string why) {
  DecodeResult r;
  r.failure = f;
  r.error = std::move(why);
  return r;
}

FileBytes file_fail(ImageFailure f, const std::filesystem::path& path, const std::string& why) {
  FileBytes r;
  r.failure = f;
  r.error = "cannot read " + path.string() + ": " + why;
  return r;
}

// The first problem of the header against the caps and the expected size; kNone when none.
ImageFailure header_problem(const ImageHeader& h, SourceSize expected, std::string& why) {
  why = dimensions_problem(h.width, h.height);
  if (!why.empty()) return ImageFailure::kDimensionsOverCap;
  if ((expected.width > 0 && expected.width != h.width) ||
      (expected.height > 0 && expected.height != h.height)) {
    why = "decode: image is " + std::to_string(h.width) + "x" + std::to_string(h.height) + " but " +
          std::to_string(expected.width) + "x" + std::to_string(expected.height) +
          " was expected (camera_intrinsic width/height)";
    return ImageFailure::kSizeMismatch;
  }
  return ImageFailure::kNone;
}

RgbImage to_rgb(const cv::Mat& bgr) {
  RgbImage out;
  out.width = bgr.cols;
  out.height = bgr.rows;
  out.data.resize(static_cast<std::size_t>(bgr.cols) * bgr.rows * 3);
  cv::Mat dst(bgr.rows, bgr.cols, CV_8UC3, out.data.data());
  cv::cvtColor(bgr, dst, cv::COLOR_BGR2RGB);
  return out;
}

cv::Mat bgr_of(const RgbImage& rgb) {
  if (rgb.width <= 0 || rgb.height <= 0 ||
      rgb.data.size() != static_cast<std::size_t>(rgb.width) * rgb.height * 3) {
    throw std::invalid_argument("encode: RgbImage data size does not match width*height*3");
  }
  cv::Mat view(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data.data()));
  cv::Mat bgr;
  cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

}  // namespace

std::optional<ImageHeader> probe_image(std::span<const std::uint8_t> bytes) {
  if (bytes.size() >= 8 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' &&
      bytes[3] == 'G' && bytes[4] == 0x0D && bytes[5] == 0x0A && bytes[6] == 0x1A &&
      bytes[7] == 0x0A) {
    return probe_png(bytes);
  }
  if (bytes.size() >= 4 && bytes[0] == 0xFF && bytes[1] == 0xD8) return probe_jpeg(bytes);
  return std::nullopt;
}

const char* failure_name(ImageFailure f) {
  switch (f) {
    case ImageFailure::kNone: return "ok";
    case ImageFailure::kMissing: return "missing";
    case ImageFailure::kUnreadable: return "unreadable";
    case ImageFailure::kNotRegularFile: return "not_a_regular_file";
    case ImageFailure::kFileTooLarge: return "file_too_large";
    case ImageFailure::kEmptyFile: return "empty_file";
    case ImageFailure::kNotJpegOrPng: return "not_jpeg_or_png";
    case ImageFailure::kDimensionsOverCap: return "dimensions_over_cap";
    case ImageFailure::kSizeMismatch: return "size_mismatch";
    case ImageFailure::kCorrupt: return "corrupt";
    case ImageFailure::kTruncated: return "truncated";
    case ImageFailure::kBadTarget: return "bad_target";
  }
  return "unknown";
}

std::string dimensions_problem(int width, int height) {
  if (width <= kMaxImageSide && height <= kMaxImageSide &&
      std::int64_t{width} * height <= kMaxImagePixels)
    return "";
  return "decode: image header says " + std::to_string(width) + "x" + std::to_string(height) +
         ", over the cap of " + std::to_string(kMaxImageSide) + " px a side and " +
         std::to_string(kMaxImagePixels) + " pixels";
}

DecodeResult decode_rgb(std::span<const std::uint8_t> bytes, int target_width, int target_height,
                        SourceSize expected) {
  if (target_width <= 0 || target_height <= 0) {
    return fail(ImageFailure::kBadTarget, "decode: target size must be positive, got " +
                                              std::to_string(target_width) + "x" +
                                              std::to_string(target_height));
  }
  if (bytes.empty()) return fail(ImageFailure::kEmptyFile, "decode: no bytes (empty file)");
  const auto header = probe_image(bytes);
  if (!header)
    return fail(ImageFailure::kNotJpegOrPng, "decode: not a JPEG/PNG or header truncated");
  std::string why;
  if (const auto problem = header_problem(*header, expected, why); problem != ImageFailure::kNone)
    return fail(problem, why);
  // libjpeg decodes truncated JPEGs partially without failing; require the end-of-image marker
  // (checked first, so a cut file is "truncated" whether or not the decoder would fail).
  if (header->format == ImageFormat::kJpeg) {
    // EOI must appear in the tail (entropy-coded data never contains 0xFFD9; trailing
    // vendor bytes after EOI are tolerated).
    const std::size_t tail = std::min<std::size_t>(bytes.size(), 4096);
    bool eoi = false;
    for (std::size_t k = bytes.size() - tail; k + 1 < bytes.size(); ++k) {
      if (bytes[k] == 0xFF && bytes[k + 1] == 0xD9) {
        eoi = true;
        break;
      }
    }
    if (!eoi)
      return fail(ImageFailure::kTruncated, "decode: truncated JPEG (no end-of-image marker)");
  }
  int flag = cv::IMREAD_COLOR;
  int factor = 1;
  // Largest reduction r in {8,4,2} with target <= source / r in both dimensions.
  for (int r : {8, 4, 2}) {
    if (target_width * r <= header->width && target_height * r <= header->height) {
      factor = r;
      break;
    }
  }
  if (factor == 8) flag = cv::IMREAD_REDUCED_COLOR_8;
  if (factor == 4) flag = cv::IMREAD_REDUCED_COLOR_4;
  if (factor == 2) flag = cv::IMREAD_REDUCED_COLOR_2;
  // cv::imdecode takes a Mat header over the bytes (no copy).
  const cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8UC1,
                    const_cast<std::uint8_t*>(bytes.data()));
  cv::Mat decoded;
  try {
    decoded = cv::imdecode(buf, flag);
  } catch (const cv::Exception& e) {
    return fail(ImageFailure::kCorrupt, std::string("decode: OpenCV error: ") + e.what());
  }
  if (decoded.empty())
    return fail(ImageFailure::kCorrupt, "decode: corrupt or truncated image data");
  if (decoded.channels() != 3)
    return fail(ImageFailure::kCorrupt, "decode: unexpected channel count");
  if (decoded.cols != target_width || decoded.rows != target_height) {
    cv::Mat resized;
    cv::resize(decoded, resized, cv::Size(target_width, target_height), 0, 0, cv::INTER_AREA);
    decoded = resized;
  }
  DecodeResult r;
  r.image = to_rgb(decoded);
  r.source_width = header->width;
  r.source_height = header->height;
  return r;
}

DecodeResult decode_rgb_full(std::span<const std::uint8_t> bytes) {
  const auto header = probe_image(bytes);
  if (!header)
    return fail(ImageFailure::kNotJpegOrPng, "decode: not a JPEG/PNG or header truncated");
  return decode_rgb(bytes, header->width, header->height);
}

RgbImage resize_rgb(const RgbImage& rgb, int width, int height) {
  if (rgb.width < 1 || rgb.height < 1 ||
      rgb.data.size() != static_cast<std::size_t>(rgb.width) * rgb.height * 3 || width < 1 ||
      height < 1)
    throw std::invalid_argument("resize_rgb: image data does not match its size, or target < 1");
  if (rgb.width == width && rgb.height == height) return rgb;
  const cv::Mat src(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data.data()));
  RgbImage out{width, height,
               std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height * 3)};
  cv::Mat dst(height, width, CV_8UC3, out.data.data());
  cv::resize(src, dst, dst.size(), 0, 0, cv::INTER_AREA);
  return out;
}

FileBytes read_image_file(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  // O_NONBLOCK: opening a FIFO without a writer returns at once instead of waiting; fstat on
  // the open descriptor then decides (no race between a check and the open).
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    return file_fail(err == ENOENT ? ImageFailure::kMissing : ImageFailure::kUnreadable, path,
                     std::strerror(err));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    return file_fail(ImageFailure::kUnreadable, path, std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    return file_fail(ImageFailure::kNotRegularFile, path,
                     S_ISDIR(st.st_mode) ? "a directory, not a regular file"
                                         : "not a regular file (FIFO, device or socket)");
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  if (size > max_bytes)
    return file_fail(ImageFailure::kFileTooLarge, path,
                     std::to_string(size) + " bytes, over the cap of " + std::to_string(max_bytes));
  if (size == 0) return file_fail(ImageFailure::kEmptyFile, path, "empty file (0 bytes)");
  FileBytes r;
  r.bytes.resize(static_cast<std::size_t>(size));
  std::size_t got = 0;
  while (got < r.bytes.size()) {
    const ssize_t n = ::read(fd, r.bytes.data() + got, r.bytes.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return file_fail(ImageFailure::kUnreadable, path, std::strerror(errno));
    if (n == 0) break;  // shrank while being read: decode what is there (truncation is caught)
    got += static_cast<std::size_t>(n);
  }
  r.bytes.resize(got);
  return r;
}

std::optional<std::vector<std::uint8_t>> read_file_bytes(const std::filesystem::path& path) {
  auto r = read_image_file(path);
  if (!r.ok()) return std::nullopt;
  return std::move(r.bytes);
}

DecodeResult decode_rgb_file(const std::filesystem::path& path, int target_width, int target_height,
                             SourceSize expected) {
  auto bytes = read_image_file(path);
  if (!bytes.ok()) return fail(bytes.failure, "decode: " + bytes.error);
  auto r = decode_rgb(bytes.bytes, target_width, target_height, expected);
  if (!r.ok()) r.error += " (" + path.string() + ")";
  return r;
}

namespace {

// `rgb` encoded by OpenCV as `ext` with one parameter (`flag` = `value`).
std::vector<std::uint8_t> encode_as(const RgbImage& rgb, const char* ext, int flag, int value) {
  std::vector<std::uint8_t> out;
  cv::imencode(ext, bgr_of(rgb), out, {flag, value});
  return out;
}

}  // namespace

std::vector<std::uint8_t> encode_jpeg(const RgbImage& rgb, int quality) {
  if (quality < 1 || quality > 100)
    throw std::invalid_argument("encode_jpeg: quality out of [1,100]");
  return encode_as(rgb, ".jpg", cv::IMWRITE_JPEG_QUALITY, quality);
}

std::vector<std::uint8_t> encode_png(const RgbImage& rgb, int compression) {
  if (compression < 0 || compression > 9)
    throw std::invalid_argument("encode_png: compression out of [0,9]");
  return encode_as(rgb, ".png", cv::IMWRITE_PNG_COMPRESSION, compression);
}

}  // namespace seal::scenarios
