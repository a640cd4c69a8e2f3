// Profile files: what calibration learned about one user's face (stored
// views per region, region windows, RBF interpolators, calibrated
// expressions), in the mimic.profile.Profile schema (proto/mimic/
// profile.proto, documented in docs/profile-format.md).
//
// On disk a profile is the serialised message followed by the CRC-32 of
// those bytes (4 bytes, little-endian; format version 2), so a file with
// any byte changed is refused before it is parsed.
//
// A profile is untrusted input: a sender may be handed any file. Parsing
// validates everything before anything is built from it — magic, format
// version, muscle-set id and version, every count and size (view width ×
// height = mean size, centres = n × input_dim, weights = n × outputs,
// output indices < kNumMuscles, no control driven twice), finiteness of
// every float, and the limits below. A profile that fails is refused with
// one Status naming the first violated constraint (kCorrupt for broken
// files, kUnsupported for a different format version or muscle set).
// Saving validates too and writes with WriteFileAtomic, so a profile on
// disk is always a complete one.
//
// Thread-safety: functions are reentrant.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "common/base/status.h"
#include "proto/mimic/profile.pb.h"
#include "sender/map/mapper.h"

namespace mimic {

inline constexpr uint32_t kProfileMagic = 0x4D494D50u;  // "MIMP"
inline constexpr uint32_t kProfileFormatVersion = 2;

// Limits a valid profile stays within (docs/profile-format.md).
inline constexpr int kProfileMaxRegions = kNumFaceRegions;
inline constexpr int kProfileMaxViewsPerRegion = 64;
inline constexpr int kProfileMinViewSide = 4;
inline constexpr int kProfileMaxViewSide = 512;
inline constexpr int kProfileMaxExamples = 1024;
inline constexpr int kProfileMaxExpressions = 256;
inline constexpr size_t kProfileMaxStringBytes = 256;
inline constexpr size_t kProfileMaxFileBytes = 64u << 20;
inline constexpr float kProfileMaxAbsValue = 1e6f;

// The schema's region enum and the mapper's.
profile::RegionKind ToRegionKind(FaceRegion region);
StatusOr<FaceRegion> FromRegionKind(int kind);
profile::Kernel ToProtoKernel(RbfKernel kernel);

// A profile header for this build: magic, format and muscle-set fields set.
profile::Profile NewProfile();

Status ValidateProfile(const profile::Profile& p);

// The file's bytes: the message and its CRC-32.
std::string SerializeProfile(const profile::Profile& p);
// Checks the CRC-32, parses and validates `bytes` (a whole file).
StatusOr<profile::Profile> ParseProfile(std::string_view bytes);
// Reads, parses and validates `path`; errors carry the path.
StatusOr<profile::Profile> LoadProfile(const std::string& path);
// Validates `p`, then writes it to `path` atomically.
Status SaveProfile(const profile::Profile& p, const std::string& path);

// Builds the mapper the profile describes (coupling from `decoupled`).
StatusOr<Mapper> MapperFromProfile(const profile::Profile& p);
// Writes the mapper's interpolators and coupling into `p`: each region's
// RegionModel gets its interpolator (a RegionModel is added for a region
// the profile lacks); regions the mapper does not drive lose theirs.
void StoreMapper(const Mapper& mapper, profile::Profile* p);

}  // namespace mimic
