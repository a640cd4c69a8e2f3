// Rebuilding a Tracker from a calibration profile: every stored region's
// window (proto/mimic/profile.proto Window: centre and size as fractions of
// the calibrated face width) and views (View.mean = canonical template
// + 128, as Calibrator::MakeProfile writes it; optional variance) become
// the tracker's networks, at the profile's face_width_px (head scale 1).
// Kept out of mimic_profile (which has no OpenCV, so it can be fuzzed
// alone) and out of mimic_track (which knows no protobuf); the tracker side
// is Tracker::Restore (sender/track/tracker.h).
//
// Thread-safety: reentrant.
#pragma once

#include <memory>

#include "common/base/status.h"
#include "proto/mimic/profile.pb.h"
#include "sender/track/tracker.h"

namespace mimic {

// The profile's tracker state as plain values. Validates the profile first
// (ValidateProfile); kInvalidArgument for a profile that validates but
// cannot drive a tracker (no face_width_px, a region twice).
StatusOr<StoredTracker> StoredTrackerFromProfile(const profile::Profile& p);

// A tracker (learning off) that matches the profile's views: the face is
// localised on the first frame (options.roi, else the cascades) and its
// scale set to the found width / face_width_px. Refuses, with the Status
// naming the region and view, a profile whose views and windows are
// inconsistent (Tracker::Restore).
StatusOr<std::unique_ptr<Tracker>> TrackerFromProfile(const profile::Profile& p,
                                                      const TrackerOptions& options);

// Writes view v of `net` into `rm` as a stored view (mean = template + 128,
// the variance when it has statistics, the anchor).
void AppendView(const CorrelationNetwork& net, int v, profile::RegionModel* rm);

// Appends to each of `p`'s regions the views `tracker` holds beyond those
// the region stores (views learned during a call only ever grow a
// network), up to kProfileMaxViewsPerRegion.
void AppendLearnedViews(const Tracker& tracker, profile::Profile* p);

}  // namespace mimic
