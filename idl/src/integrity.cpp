#include "seal/idl/integrity.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <zlib.h>

#include <algorithm>
#include <vector>

namespace seal::idl {

namespace {

// CRC-32 of the CDR bytes before the struct's last member (the 4-byte checksum, which ends the
// serialization: a trailing unsigned long needs no padding after it).
template <class T>
std::uint32_t crc_without_checksum(const T& s) {
  std::vector<char> bytes(T::getCdrSerializedSize(s));  // zeroed: padding is always 0
  eprosima::fastcdr::FastBuffer buffer(bytes.data(), bytes.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  s.serialize(cdr);
  const std::size_t covered = cdr.getSerializedDataLength() - sizeof(std::uint32_t);
  uLong crc = crc32(0L, Z_NULL, 0);
  const auto* p = reinterpret_cast<const Bytef*>(bytes.data());
  for (std::size_t done = 0; done < covered;) {  // zlib takes uInt lengths
    const auto n = static_cast<uInt>(std::min<std::size_t>(covered - done, 1u << 30));
    crc = crc32(crc, p + done, n);
    done += n;
  }
  return static_cast<std::uint32_t>(crc);
}

}  // namespace

std::uint32_t checksum(const CameraFrame& s) { return crc_without_checksum(s); }
std::uint32_t checksum(const SceneDescriptor& s) { return crc_without_checksum(s); }
std::uint32_t checksum(const VisualTokens& s) { return crc_without_checksum(s); }
std::uint32_t checksum(const CooperativePerception& s) { return crc_without_checksum(s); }
std::uint32_t checksum(const RunControl& s) { return crc_without_checksum(s); }

}  // namespace seal::idl
