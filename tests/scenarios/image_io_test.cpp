// The single preprocessing path: header probing, reduced decoding, bad-input errors, files that
// are not regular or over the caps, headers over the dimension cap or of an unexpected size.
#include "seal/scenarios/image_io.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

namespace seal::scenarios {
namespace {

RgbImage noise_image(int w, int h, std::uint64_t seed) {
  RgbImage im;
  im.width = w;
  im.height = h;
  im.data.resize(static_cast<std::size_t>(w) * h * 3);
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < im.data.size(); ++i)
    im.data[i] = static_cast<std::uint8_t>((i / 3 % w) / 4 + rng() % 40);
  return im;
}

TEST(ImageIo, ProbeReadsJpegAndPngSize) {
  const RgbImage im = noise_image(320, 180, 1);
  const auto jpg = encode_jpeg(im, 90);
  const auto png = encode_png(im);
  const auto hj = probe_image(jpg);
  const auto hp = probe_image(png);
  ASSERT_TRUE(hj && hp);
  EXPECT_EQ(hj->format, ImageFormat::kJpeg);
  EXPECT_EQ(hp->format, ImageFormat::kPng);
  EXPECT_EQ(hj->width, 320);
  EXPECT_EQ(hj->height, 180);
  EXPECT_EQ(hp->width, 320);
  EXPECT_EQ(hp->height, 180);
}

// decode_rgb must equal: imdecode with the reduced flag, INTER_AREA resize, BGR->RGB.
TEST(ImageIo, ReducedDecodeMatchesReferencePipeline) {
  const RgbImage im = noise_image(640, 360, 2);
  const auto jpg = encode_jpeg(im, 90);
  struct Case {
    int w, h, flag;
  };
  for (const Case c :
       {Case{160, 90, cv::IMREAD_REDUCED_COLOR_4}, Case{80, 45, cv::IMREAD_REDUCED_COLOR_8},
        Case{300, 170, cv::IMREAD_REDUCED_COLOR_2}, Case{400, 300, cv::IMREAD_COLOR},
        Case{150, 96, cv::IMREAD_REDUCED_COLOR_2}}) {
    const auto r = decode_rgb(jpg, c.w, c.h);
    ASSERT_TRUE(r.ok()) << r.error;
    cv::Mat ref = cv::imdecode(
        cv::Mat(1, static_cast<int>(jpg.size()), CV_8UC1, const_cast<std::uint8_t*>(jpg.data())),
        c.flag);
    if (ref.cols != c.w || ref.rows != c.h)
      cv::resize(ref, ref, cv::Size(c.w, c.h), 0, 0, cv::INTER_AREA);
    cv::cvtColor(ref, ref, cv::COLOR_BGR2RGB);
    ASSERT_EQ(r.image.width, c.w);
    ASSERT_EQ(r.image.height, c.h);
    ASSERT_EQ(r.image.data.size(), static_cast<std::size_t>(c.w) * c.h * 3);
    EXPECT_EQ(0, std::memcmp(r.image.data.data(), ref.data, r.image.data.size()))
        << c.w << "x" << c.h;
  }
}

TEST(ImageIo, PngRoundTripIsLossless) {
  const RgbImage im = noise_image(64, 40, 3);
  const auto r = decode_rgb_full(encode_png(im));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.image.data, im.data);
}

TEST(ImageIo, BadBytesGiveErrorsNotExceptions) {
  const RgbImage im = noise_image(320, 180, 4);
  auto jpg = encode_jpeg(im, 90);
  const std::vector<std::uint8_t> empty;
  const std::vector<std::uint8_t> garbage = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  std::vector<std::uint8_t> truncated(jpg.begin(), jpg.begin() + static_cast<long>(jpg.size() / 2));
  std::vector<std::uint8_t> header_only(jpg.begin(), jpg.begin() + 8);
  auto png = encode_png(im);
  std::vector<std::uint8_t> png_trunc(png.begin(), png.begin() + static_cast<long>(png.size() / 3));
  for (const std::vector<std::uint8_t>* b : std::initializer_list<const std::vector<std::uint8_t>*>{
           &empty, &garbage, &truncated, &header_only, &png_trunc}) {
    DecodeResult r;
    EXPECT_NO_THROW(r = decode_rgb(*b, 160, 90));
    EXPECT_FALSE(r.ok());
    EXPECT_FALSE(r.error.empty());
  }
  EXPECT_FALSE(decode_rgb(jpg, 0, 90).ok());
  EXPECT_FALSE(decode_rgb_file("/nonexistent/x.jpg", 160, 90).ok());
  EXPECT_THROW((void)encode_jpeg(im, 0), std::invalid_argument);
}

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("seal_image_io_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void write_bytes(const fs::path& p, const std::vector<std::uint8_t>& b) {
  std::ofstream(p, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// Every way a path can fail to be an image file gives its reason and names the path, at once:
// /dev/zero and a FIFO without a writer would otherwise never end / block.
TEST(ImageIo, FilesThatAreNotImagesAreRefusedWithTheirReason) {
  const fs::path dir = temp_dir("files");
  const auto jpg = encode_jpeg(noise_image(64, 36, 5), 90);
  write_bytes(dir / "empty.jpg", {});
  write_bytes(dir / "truncated.jpg",
              {jpg.begin(), jpg.begin() + static_cast<long>(jpg.size() / 2)});
  write_bytes(dir / "good.jpg", jpg);
  fs::create_symlink(dir / "loop_b.jpg", dir / "loop_a.jpg");
  fs::create_symlink(dir / "loop_a.jpg", dir / "loop_b.jpg");
  fs::create_symlink("/dev/zero", dir / "zero.jpg");
  ASSERT_EQ(::mkfifo((dir / "fifo.jpg").c_str(), 0600), 0);
  fs::create_directories(dir / "folder.jpg");
  struct Case {
    fs::path path;
    ImageFailure failure;
  };
  for (const auto& c : {Case{dir / "missing.jpg", ImageFailure::kMissing},
                        Case{dir / "empty.jpg", ImageFailure::kEmptyFile},
                        Case{dir / "truncated.jpg", ImageFailure::kTruncated},
                        Case{dir / "loop_a.jpg", ImageFailure::kUnreadable},
                        Case{"/dev/zero", ImageFailure::kNotRegularFile},
                        Case{dir / "zero.jpg", ImageFailure::kNotRegularFile},
                        Case{dir / "fifo.jpg", ImageFailure::kNotRegularFile},
                        Case{dir / "folder.jpg", ImageFailure::kNotRegularFile}}) {
    const auto r = decode_rgb_file(c.path, 32, 18);
    EXPECT_FALSE(r.ok()) << c.path;
    EXPECT_EQ(failure_name(r.failure), std::string(failure_name(c.failure))) << r.error;
    EXPECT_NE(r.error.find(c.path.string()), std::string::npos) << r.error;
  }
  EXPECT_TRUE(decode_rgb_file(dir / "good.jpg", 32, 18).ok());
  // The file size cap: the same file refused under a smaller cap, before it is read.
  const auto small = read_image_file(dir / "good.jpg", jpg.size() - 1);
  EXPECT_EQ(small.failure, ImageFailure::kFileTooLarge) << small.error;
  EXPECT_TRUE(small.bytes.empty());
  EXPECT_TRUE(read_image_file(dir / "good.jpg", jpg.size()).ok());
  fs::remove_all(dir);
}

// A real JPEG / PNG whose header is patched to claim 65500 x 65500 is refused from the header
// (nothing decoded); one whose size differs from the expected source size too.
TEST(ImageIo, HeadersOverTheCapOrOfAnotherSizeAreRefused) {
  const fs::path dir = temp_dir("headers");
  auto jpg = encode_jpeg(noise_image(64, 36, 6), 90);
  std::size_t sof = 2;  // walk the segments to SOF0 (FF C0): length(2) precision(1) h(2) w(2)
  while (!(jpg[sof] == 0xFF && jpg[sof + 1] == 0xC0))
    sof += 2 + ((jpg[sof + 2] << 8) | jpg[sof + 3]);
  const std::uint8_t big[2] = {0xFF, 0xDC};  // 65500
  std::memcpy(&jpg[sof + 5], big, 2);
  std::memcpy(&jpg[sof + 7], big, 2);
  write_bytes(dir / "huge.jpg", jpg);
  auto png = encode_png(noise_image(64, 36, 7));
  const std::uint8_t big32[4] = {0, 0, 0xFF, 0xDC};
  std::memcpy(&png[16], big32, 4);  // IHDR width, height
  std::memcpy(&png[20], big32, 4);
  write_bytes(dir / "huge.png", png);
  for (const char* name : {"huge.jpg", "huge.png"}) {
    const auto h = probe_image(read_image_file(dir / name).bytes);
    ASSERT_TRUE(h) << name;
    EXPECT_EQ(h->width, 65500);
    const auto r = decode_rgb_file(dir / name, 32, 18);
    EXPECT_EQ(r.failure, ImageFailure::kDimensionsOverCap) << name << ": " << r.error;
    EXPECT_NE(r.error.find("65500x65500"), std::string::npos) << r.error;
  }
  EXPECT_FALSE(dimensions_problem(kMaxImageSide, kMaxImagePixels / kMaxImageSide).size());
  EXPECT_TRUE(dimensions_problem(kMaxImageSide + 1, 10).size());
  EXPECT_TRUE(dimensions_problem(8000, 8000).size());  // each side within, pixels over
  write_bytes(dir / "small.jpg", encode_jpeg(noise_image(64, 36, 8), 90));
  EXPECT_TRUE(decode_rgb_file(dir / "small.jpg", 32, 18, {64, 36}).ok());
  const auto r = decode_rgb_file(dir / "small.jpg", 32, 18, {1920, 1080});
  EXPECT_EQ(r.failure, ImageFailure::kSizeMismatch) << r.error;
  EXPECT_NE(r.error.find("64x36 but 1920x1080"), std::string::npos) << r.error;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace seal::scenarios
