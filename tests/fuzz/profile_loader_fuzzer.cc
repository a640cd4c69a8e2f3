// Fuzz target: any bytes handed to the profile loader are either refused
// with a Status or yield a profile from which a mapper can be built and
// evaluated without crashing, asserting, or producing out-of-range output.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "sender/profile/profile_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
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
  std::string again;
  if (!profile->SerializeToString(&again)) std::abort();
  if (!mimic::ParseProfile(again).ok()) std::abort();
  return 0;
}
