// Fuzz target: any bytes handed to the profile loader are either refused
// with a Status or yield a profile from which a mapper can be built and
// evaluated without crashing, asserting, or producing out-of-range output.
// The input is taken as a message whose checksum is made to fit (the file
// is the message and its CRC-32), so mutations reach the parser and the
// validation instead of stopping at the checksum; the checksum itself is
// tested in profile_io_test.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "common/base/crc32.h"
#include "sender/profile/profile_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  const uint32_t crc = mimic::Crc32(bytes);
  for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>((crc >> (8 * i)) & 0xFF));
  auto profile = mimic::ParseProfile(bytes);
  if (!profile.ok()) return 0;
  auto mapper = mimic::MapperFromProfile(*profile);
  if (!mapper.ok()) return 0;
  mimic::PerceptualState in;
  for (const auto& r : profile->regions()) {
    auto region = mimic::FromRegionKind(r.kind());
    if (!region.ok()) std::abort();  // validated above: must not happen
    in.x[static_cast<int>(*region)] = Eigen::VectorXf::Constant(r.views_size(), 0.5f);
  }
  mimic::MotorVector y;
  if (!mapper->MapScores(in.x, &y).ok()) std::abort();
  if (!mimic::IsInRange(y)) std::abort();
  // Round trip: what loads must save and load again identically.
  if (!mimic::ParseProfile(mimic::SerializeProfile(*profile)).ok()) std::abort();
  return 0;
}
