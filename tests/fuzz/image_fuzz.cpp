// A frame's image bytes as the vehicle and seal-eval read them (image_io.hpp): header probing,
// then decode_rgb to a small target (the reduced-decode path) and to a target of the header's
// own size (the full-size path). Errors come back in the result, never as exceptions.
#include <opencv2/core/utility.hpp>

#include "fuzz_util.hpp"
#include "seal/scenarios/image_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool once = [] {
    cv::setNumThreads(0);  // one thread: reproducible coverage, no pool start-up per input
    return true;
  }();
  (void)once;
  const std::span<const std::uint8_t> bytes(data, size);
  const auto header = seal::scenarios::probe_image(bytes);
  const auto small = seal::scenarios::decode_rgb(bytes, 32, 18);
  if (small.ok() && small.image.data.size() != 32u * 18u * 3u) __builtin_trap();
  // Full size only for small headers: a large image costs memory, not coverage.
  if (header && static_cast<long>(header->width) * header->height <= 512L * 512L) {
    const auto full = seal::scenarios::decode_rgb(bytes, header->width, header->height);
    (void)full;
  }
  return 0;
}
