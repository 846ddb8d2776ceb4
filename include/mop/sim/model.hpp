#pragma once
//! \file model.hpp
//! A renderable object: a list of parts, each a mesh with a material, a transform into the
//! object's frame and optional surface markers (coloured dots, tape). Model frame: z up, origin
//! at the centre of the object's resting face (it stands on the plane z = 0), metres.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mop/sim/mesh.hpp"

namespace mop::sim {

//! An RGB colour, components in [0, 1] (not BGR).
using Rgb = Eigen::Vector3f;

//! A texture image, shared between parts. The renderer uploads it once per Renderer.
struct Texture {
  cv::Mat image;       //!< CV_8UC3, BGR (OpenCV order); row 0 is texture coordinate v = 0
  bool repeat = true;  //!< wrap coordinates outside [0, 1] (else clamp to the edge)
};

//! Surface appearance: Blinn–Phong terms for the colour cameras plus what the time-of-flight
//! model needs (infrared reflectance, specularity, transparency).
struct Material {
  Rgb diffuse{0.7f, 0.7f, 0.7f};   //!< diffuse albedo (multiplied by the texture)
  Rgb specular{0.1f, 0.1f, 0.1f};  //!< specular colour
  float shininess = 20.0f;         //!< Blinn–Phong exponent
  float opacity = 1.0f;            //!< 1 opaque, < 1 alpha-blended (glass, clear plastic)
  //! Infrared (time-of-flight) reflectance in [0, 1]; < 0: the luminance of the visible albedo.
  float tof_reflectance = -1.0f;
  //! Mirror-like fraction of the infrared return in [0, 1] (polished metal, glossy glaze); the
  //! time-of-flight model loses such returns except near normal incidence.
  float tof_specularity = 0.0f;
  std::shared_ptr<const Texture> texture;  //!< optional, multiplies `diffuse`

  //! Throws InvalidArgument naming the field (prefixed by `where`) for out-of-range values.
  void validate(const std::string& where = "Material") const;
};

//! A coloured mark painted on a part's surface (a dot, a strip of tape), rendered as a decal:
//! every surface point of the part within the marker's footprint whose normal agrees with the
//! marker's normal (cos > 0.5) takes the marker colour, so markers follow curved surfaces and
//! a mark inside a cup does not show through its wall.
struct Marker {
  enum class Shape { Dot, Tape };
  Shape shape = Shape::Dot;
  Eigen::Vector3f position = Eigen::Vector3f::Zero();    //!< centre on the surface, part frame [m]
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();     //!< outward surface normal there (unit)
  Eigen::Vector3f direction = Eigen::Vector3f::UnitX();  //!< tape: long axis (tangent, unit)
  float radius = 0.005f;                                 //!< dot radius [m]
  float length = 0.02f;                                  //!< tape length along `direction` [m]
  float width = 0.01f;                                   //!< tape width [m]
  Rgb color{0.0f, 0.0f, 1.0f};
  void validate(const std::string& where = "Marker") const;
};

//! At most this many markers per part (shader uniform arrays).
constexpr int kMaxMarkersPerPart = 8;

struct Part {
  std::string name;
  std::shared_ptr<const Mesh> mesh;
  Material material;
  Eigen::Isometry3d T_part_in_model = Eigen::Isometry3d::Identity();
  std::vector<Marker> markers;  //!< in the part frame
};

struct Model {
  std::string name;
  std::vector<Part> parts;
  std::size_t triangleCount() const;
  //! Bounds of all parts in the model frame [m].
  Eigen::AlignedBox3d bounds() const;
};

}  // namespace mop::sim
