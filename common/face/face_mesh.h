// FaceMesh: the plain value the face model hands to the renderer (and the
// synthetic actor): one indexed triangle mesh of the whole head in its
// current shape. No behaviour, no GL: the renderer consumes it as data.
//
// Units and frame: millimetres, head frame. Origin between the eyeballs'
// centres; +x toward the subject's LEFT (the viewer's right when the face
// looks at the camera), +y up, +z out of the face toward the viewer. The
// face looks down +z, so a camera on +z sees it frontally.
//
// Thread-safety: a value; copy it to hand it to another thread.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace mimic {

// What a vertex is made of; the renderer shades each differently.
enum class Material : uint8_t {
  kSkin = 0,
  kLip,
  kBrow,
  kSclera,
  kIris,
  kPupil,
  kTeeth,
  kMouthInterior,  // dark inside of the mouth, tongue
  kEyelid,         // lid skin (skin shade, possibly with a lash line)
  kHair,           // optional scalp/hairline
  kCount
};

struct FaceMesh {
  std::vector<Eigen::Vector3f> positions;       // mm, head frame
  std::vector<Eigen::Vector3f> normals;         // unit length, per vertex
  std::vector<Material> materials;              // per vertex
  std::vector<std::array<uint32_t, 3>> triangles;  // counter-clockwise seen from outside
  // Optional, per vertex (empty: the renderer shades by `materials` alone).
  // Smooth paint fields measured on the rest shape, carried along as the
  // face moves: x, y, z are signed distances in mm to the outline of the
  // brow, the lips and the hair (> 0 inside), w is 1 on the eye-socket
  // backing. A renderer thresholds the interpolated distances per pixel, so
  // those outlines follow the features' curves instead of the grid's
  // per-vertex material classes.
  std::vector<Eigen::Vector4f> paint;
  // Optional, per vertex (empty: no wrinkles): activation-driven wrinkles
  // (face_model.cc). x = line depth, |x| in 0..1, > 0 forehead lines,
  // < 0 crow's feet; y = the lines' phase in mm on the rest shape (across
  // the forehead lines; 30 mm times the angle about the eye's outer corner
  // for crow's feet); z = crease depth, |z| in 0..1, > 0 nasolabial fold,
  // < 0 infraorbital furrow; w = signed distance in mm to the crease's line
  // on the rest shape (> 0 on the cheek side). The renderer draws them per
  // pixel from the interpolated values.
  std::vector<Eigen::Vector4f> wrinkle;

  size_t vertex_count() const { return positions.size(); }
};

}  // namespace mimic
