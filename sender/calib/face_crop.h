// FaceCrop: the part of a frame the tracker's regions were scored on, kept
// so that views added later can be scored on it again: a calibration's
// kept frames (CalibratorOptions::crop_frames) and the online learner's
// samples (sender/learn).
//
// The crop bounds every region's window as placed in the frame, plus a
// margin for the lattice's rotated and scaled units and the pyramid's
// filter, and starts at a multiple of 2^levels pixels: then pyramid level
// L of the crop is level L of the frame, shifted by a whole number of
// pixels, and CorrelationNetwork::ScoresAt on the crop at the shifted
// transforms gives the frame's scores.
//
// Units: level-0 pixels. Thread-safety: a value.
#pragma once

#include <array>

#include <opencv2/core.hpp>

#include <optional>

#include "sender/observe/landmarks.h"
#include "sender/track/perceptual_state.h"

namespace mimic {

class CorrelationNetwork;
class LandmarkDetector;
class Tracker;

struct FaceCrop {
  cv::Mat grey;  // CV_8UC1, a copy (owns its pixels; shared by CropAlreadyCut)
  cv::Point origin;  // the crop's top-left corner in the frame
  // Each region's transform in the crop's coordinates; valid[r] false for a
  // region the frame did not score.
  std::array<RegionTransform, kNumFaceRegions> where{};
  std::array<bool, kNumFaceRegions> valid{};
};

// The crop of `grey` (CV_8UC1) around `state`'s regions, for `networks`
// (null or viewless: the region is left out). Empty grey when the face was
// not found.
FaceCrop CropAroundRegions(const cv::Mat& grey, const PerceptualState& state,
                           const std::array<const CorrelationNetwork*, kNumFaceRegions>& networks);
// The same for `tracker`'s networks (initialized).
FaceCrop CropAroundRegions(const cv::Mat& grey, const PerceptualState& state,
                           const Tracker& tracker);
// A crop cut before (`crop_grey`, its top-left at `origin` in the frame;
// its pixels are shared, not copied) with `state`'s regions placed in it
// for `tracker`'s networks.
FaceCrop CropAlreadyCut(const cv::Mat& crop_grey, cv::Point origin, const PerceptualState& state,
                        const Tracker& tracker);

// The observer's landmarks on the crop, in the frame's pixels: the
// detector scans the face's neighbourhood only (a full-frame search of a
// small face upsamples the whole frame). nullopt when it finds no face.
std::optional<Landmarks> DetectInCrop(LandmarkDetector& detector, const FaceCrop& crop);

}  // namespace mimic
