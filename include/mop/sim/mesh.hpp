#pragma once
//! \file mesh.hpp
//! Triangle meshes for the simulator: vertex positions, normals and texture coordinates, and the
//! procedural builders the object library uses (boxes, revolved profiles, extrusions, tubes,
//! flat parts). Model frame convention: z up, lengths in metres.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace mop::sim {

//! An indexed triangle mesh. Triangles are counter-clockwise when seen from the side their
//! normals point to (outside). Texture coordinates: u to the right, v downwards in the texture
//! image (v = 0 is the image's top row).
struct Mesh {
  std::vector<Eigen::Vector3f> positions;  //!< [m], in the mesh's own frame
  std::vector<Eigen::Vector3f> normals;    //!< unit vertex normals, one per position
  std::vector<Eigen::Vector2f> uvs;        //!< texture coordinates, one per position
  std::vector<std::uint32_t> indices;      //!< three per triangle

  std::size_t vertexCount() const { return positions.size(); }
  std::size_t triangleCount() const { return indices.size() / 3; }
  bool empty() const { return indices.empty(); }
  //! Axis-aligned bounds of the vertices (empty box for an empty mesh).
  Eigen::AlignedBox3f bounds() const;
  //! Appends `other` transformed by `T` (normals by its rotation part).
  void append(const Mesh& other, const Eigen::Affine3f& T = Eigen::Affine3f::Identity());
  //! Applies `T` to every vertex (normals re-normalised with the inverse transpose).
  void transform(const Eigen::Affine3f& T);
  //! Throws DataError ("<what>: ...") when sizes disagree, indices are out of range or values
  //! are not finite.
  void validate(const std::string& what = "mesh") const;
};

//! Closest point of a mesh surface to `p` and the face normal there (brute force; meshes of the
//! object library are small). Used to place markers given only a position.
struct SurfacePoint {
  Eigen::Vector3f point;
  Eigen::Vector3f normal;
  float distance = 0;
};
SurfacePoint closestSurfacePoint(const Mesh& mesh, const Eigen::Vector3f& p);

// ---- Procedural builders ---------------------------------------------------------------------

//! Axis-aligned box of full edge lengths `size` [m], centred on the origin. Each face carries
//! the whole texture (u along the face's first in-plane axis).
Mesh makeBox(const Eigen::Vector3f& size);

//! One face of makeBox (face 0..5 = +x, -x, +y, -y, +z, -z) as a separate quad; together the six
//! faces close exactly. Lets each side of a box carry its own material.
Mesh makeBoxFace(const Eigen::Vector3f& size, int face);

//! Rectangle in the xy plane of size w × h, centred on the origin, normal +z.
Mesh makeRect(float width, float height);

//! Surface of revolution about the z axis of a profile of (r, z) points [m] (r >= 0), traversed
//! so that the outside of the material is on the right-hand side when walking along the profile
//! in the (r, z) plane (e.g. bottom centre → outer wall up → rim → inner wall down for a cup).
//! Corners where the profile turns by more than `crease_deg` get split normals. u = angle / 2π,
//! v = arc length along the profile / total length.
Mesh makeRevolution(const std::vector<Eigen::Vector2f>& profile, int segments = 48,
                    float crease_deg = 35.0f);

//! Closed cylinder of radius r, height h, base at z = 0.
Mesh makeCylinder(float radius, float height, int segments = 48);

//! Ellipsoid with semi-axes `radii`, centred on the origin.
Mesh makeEllipsoid(const Eigen::Vector3f& radii, int segments = 32, int rings = 16);

//! Prism: the simple polygon `outline` (xy, [m], either orientation, may be concave) extruded
//! from z = 0 to z = height, with caps. Side u = arc length / perimeter, v = 1 - z / height;
//! cap uv = the outline's bounding box.
Mesh makeExtrusion(const std::vector<Eigen::Vector2f>& outline, float height);

//! Flat part: an extrusion of `outline` of thickness `thickness` centred on z = 0 (blades,
//! fork heads, scissor handles).
Mesh makeFlatPart(const std::vector<Eigen::Vector2f>& outline, float thickness);

//! Tube of radius `radius` swept along the polyline `path` (parallel-transport frames), with
//! flat end caps when `caps`. u = angle / 2π, v = arc length / total length.
Mesh makeTube(const std::vector<Eigen::Vector3f>& path, float radius, int segments = 16,
              bool caps = true);

//! Triangulates a simple polygon (ear clipping). Returns index triples into `polygon`, counter-
//! clockwise. Throws DataError for fewer than 3 points or a self-intersecting outline that
//! cannot be triangulated.
std::vector<std::uint32_t> triangulatePolygon(const std::vector<Eigen::Vector2f>& polygon);

//! Signed area of a polygon (positive when counter-clockwise).
float polygonArea(const std::vector<Eigen::Vector2f>& polygon);

//! Rounded rectangle outline (w × h centred on the origin, corner radius r, `corner_segments`
//! points per corner), counter-clockwise.
std::vector<Eigen::Vector2f> roundedRectOutline(float width, float height, float radius,
                                                int corner_segments = 6);

}  // namespace mop::sim
