// Integrity check of the samples that cross the impaired link (seal_msgs.idl's header).
//
// checksum(s) is the CRC-32 (zlib's polynomial) of s's plain CDR serialization (little endian,
// no encapsulation) up to its final `checksum` member (the zero padding before it included);
// seal() stores it, intact() compares.
// The CRC covers every field, so any flipped bit of the decoded sample is found; flips in RTPS
// headers or CDR lengths make Fast DDS drop the datagram instead (a loss).
#pragma once

#include <cstdint>

#include "seal/idl/topics.hpp"

namespace seal::idl {

[[nodiscard]] std::uint32_t checksum(const CameraFrame& s);
[[nodiscard]] std::uint32_t checksum(const SceneDescriptor& s);
[[nodiscard]] std::uint32_t checksum(const VisualTokens& s);
[[nodiscard]] std::uint32_t checksum(const CooperativePerception& s);
[[nodiscard]] std::uint32_t checksum(const RunControl& s);

// Stores the sample's checksum (call after the last change, right before writing).
template <class T>
void seal(T& s) {
  s.checksum(checksum(s));
}

// True when the stored checksum matches the contents.
template <class T>
[[nodiscard]] bool intact(const T& s) {
  return s.checksum() == checksum(s);
}

}  // namespace seal::idl
