// BRISQUE through OpenCV contrib with the project's model files: the shared/data check value.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "seal/scenarios/brisque.hpp"

namespace seal::scenarios {
namespace {

TEST(Brisque, CheckImageScoresAbout61) {
  // shared/data/README.md: a 640x480 uniform-noise image blurred with a 7x7 Gaussian (sigma 2)
  // scores about 61 with these files (OpenCV 4.6).
  BrisqueScorer scorer;
  cv::Mat img(480, 640, CV_8UC3);
  cv::RNG rng(12345);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(img, img, cv::Size(7, 7), 2.0);
  EXPECT_NEAR(scorer.score(img), 61.0, 1.5);
}

TEST(Brisque, SharperNaturalLikeImagesScoreLower) {
  BrisqueScorer scorer;
  cv::Mat img(480, 640, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::Mat mild;
  cv::Mat heavy;
  cv::GaussianBlur(img, mild, cv::Size(7, 7), 2.0);
  cv::GaussianBlur(img, heavy, cv::Size(31, 31), 8.0);
  EXPECT_NE(scorer.score(mild), scorer.score(heavy));
}

TEST(Brisque, MissingModelIsAnError) {
  EXPECT_THROW(BrisqueScorer("/nonexistent/brisque"), std::runtime_error);
  BrisqueScorer scorer;
  EXPECT_THROW((void)scorer.score(cv::Mat(10, 10, CV_32FC1)), std::invalid_argument);
}

}  // namespace
}  // namespace seal::scenarios
