// Image decode/encode: the single preprocessing path (see image_io.hpp).
#include "seal/scenarios/image_io.hpp"

#include <algorithm>
#include <fstream>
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
  if (w == 0 || h == 0 || w > (1u << 16) || h > (1u << 16)) return std::nullopt;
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

DecodeResult fail(std::string why) {
  DecodeResult r;
  r.error = std::move(why);
  return r;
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

DecodeResult decode_rgb(std::span<const std::uint8_t> bytes, int target_width, int target_height) {
  if (target_width <= 0 || target_height <= 0) {
    return fail("decode: target size must be positive, got " + std::to_string(target_width) + "x" +
                std::to_string(target_height));
  }
  const auto header = probe_image(bytes);
  if (!header) return fail("decode: not a JPEG/PNG or header truncated");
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
    return fail(std::string("decode: OpenCV error: ") + e.what());
  }
  if (decoded.empty()) return fail("decode: corrupt or truncated image data");
  // libjpeg decodes truncated JPEGs partially without failing; require the end-of-image marker.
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
    if (!eoi) return fail("decode: truncated JPEG (no end-of-image marker)");
  }
  if (decoded.channels() != 3) return fail("decode: unexpected channel count");
  if (decoded.cols != target_width || decoded.rows != target_height) {
    cv::Mat resized;
    cv::resize(decoded, resized, cv::Size(target_width, target_height), 0, 0, cv::INTER_AREA);
    decoded = resized;
  }
  DecodeResult r;
  r.image = to_rgb(decoded);
  return r;
}

DecodeResult decode_rgb_full(std::span<const std::uint8_t> bytes) {
  const auto header = probe_image(bytes);
  if (!header) return fail("decode: not a JPEG/PNG or header truncated");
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

std::optional<std::vector<std::uint8_t>> read_file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size < 0) return std::nullopt;
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.seekg(0, std::ios::beg);
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size)) return std::nullopt;
  return bytes;
}

DecodeResult decode_rgb_file(const std::filesystem::path& path, int target_width,
                             int target_height) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return fail("decode: cannot read " + path.string());
  auto r = decode_rgb(*bytes, target_width, target_height);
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
