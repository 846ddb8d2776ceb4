// mop.sim: the simulator's rigs (in-hand iCub rig, table-top Kinect rig) rendering offscreen
// through EGL.

#include <pybind11/stl.h>

#include <memory>

#include "bindings.hpp"
#include "convert.hpp"
#include "mop/active/view_sphere.hpp"
#include "mop/core/error.hpp"
#include "mop/sim/inhand_presets.hpp"
#include "mop/sim/inhand_rig.hpp"
#include "mop/sim/object_set.hpp"
#include "mop/sim/renderer.hpp"
#include "mop/sim/tabletop.hpp"

namespace mop::python {
namespace {

py::array isometryToArray(const Eigen::Isometry3d& T) {
  py::array_t<double> a({py::ssize_t{4}, py::ssize_t{4}});
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.mutable_at(r, c) = T.matrix()(r, c);
  return a;
}

// The in-hand rig holding one object of a set at a time.
class InHandRigHandle {
 public:
  InHandRigHandle(const std::string& set, double pixel_noise, double encoder_noise_deg)
      : set_(sim::loadInHandSet(set)) {
    if (set_.objects.empty()) throw DataError(set + ": the object set has no objects");
    sim::InHandRigOptions o;
    o.pixel_noise_sigma = pixel_noise;
    o.encoder_noise_deg = encoder_noise_deg;
    o.validate();
    rig_ = std::make_unique<sim::InHandRig>(o);
    setObject(0);
  }
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& o : set_.objects) n.push_back(o.name);
    return n;
  }
  void setObject(int k) {
    if (k < 0 || k >= static_cast<int>(set_.objects.size()))
      throw InvalidArgument("object: " + std::to_string(k) + " not in 0.." +
                            std::to_string(set_.objects.size() - 1));
    rig_->setObject(set_.objects[static_cast<std::size_t>(k)].model);
    object_ = k;
  }
  int object() const { return object_; }
  sim::InHandRig& rig() { return *rig_; }

 private:
  sim::ObjectSet set_;
  std::unique_ptr<sim::InHandRig> rig_;
  int object_ = 0;
};

class TableTopRigHandle {
 public:
  explicit TableTopRigHandle(const std::string& kind, bool ideal) {
    sim::TableTopRigOptions o;
    o.kind = sim::tableTopKindFromString(kind);
    o.ideal_sensor = ideal;
    o.validate();
    rig_ = std::make_unique<sim::TableTopRig>(o);
    renderer_ = std::make_unique<sim::Renderer>();
  }
  sim::TableTopSample render(int index, std::uint64_t seed) {
    return rig_->render(*renderer_, index, seed);
  }

 private:
  std::unique_ptr<sim::TableTopRig> rig_;
  std::unique_ptr<sim::Renderer> renderer_;
};

}  // namespace

void bindSim(py::module_ m) {
  m.def("inhand_sets", &sim::inHandPresetNames, "Names of the built-in in-hand object sets.");

  py::class_<InHandRigHandle>(m, "InHandRig",
                              "The simulated iCub (torso + right arm, gaze camera) holding an "
                              "object of an in-hand set (docs/sim-inhand.md).")
      .def(py::init([](const std::string& set, double pixel_noise, double encoder_noise_deg) {
             py::gil_scoped_release unlocked;
             return std::make_unique<InHandRigHandle>(set, pixel_noise, encoder_noise_deg);
           }),
           py::arg("set") = "office8", py::arg("pixel_noise") = 2.5,
           py::arg("encoder_noise_deg") = 0.0,
           "set: a preset (inhand_sets()) or a mop-object-set JSON file. UnavailableError without "
           "EGL.")
      .def_property_readonly("objects", &InHandRigHandle::names)
      .def_property("object", &InHandRigHandle::object, &InHandRigHandle::setObject,
                    "index of the held object")
      .def("home_pose",
           [](InHandRigHandle& h) { return vectorToArray(h.rig().geometry().homePose()); })
      .def("joint_limits",
           [](InHandRigHandle& h) {
             const auto& arm = h.rig().geometry().arm();
             return py::make_tuple(vectorToArray(arm.lowerLimits()),
                                   vectorToArray(arm.upperLimits()));
           })
      .def(
          "render",
          [](InHandRigHandle& h, const py::object& q_obj, std::uint64_t seed) {
            const Eigen::VectorXd q = vectorXdFromArray(q_obj, "q");
            const auto n = static_cast<Eigen::Index>(h.rig().geometry().arm().size());
            if (q.size() != n)
              throw InvalidArgument("q: " + std::to_string(q.size()) +
                                    " joints given, the arm has " + std::to_string(n));
            sim::InHandView v;
            {
              py::gil_scoped_release unlocked;
              v = h.rig().render(q, seed);
            }
            py::dict d;
            d["color"] = colorToArray(v.color);
            d["second_color"] = v.second_color.empty() ? py::object(py::none())
                                                       : py::object(colorToArray(v.second_color));
            d["depth"] = matToArray(v.depth);
            d["mask"] = matToArray(v.mask);
            d["robot_mask"] = matToArray(v.robot_mask);
            d["q"] = vectorToArray(v.q);
            d["q_reported"] = vectorToArray(v.q_reported);
            d["viewpoint"] = v.state.viewpoint;
            d["reported_viewpoint"] = v.reported_viewpoint;
            d["visible"] = v.state.visible;
            d["camera"] = cameraToDict(v.state.main_camera);
            d["T_camera_in_root"] = isometryToArray(v.state.main_camera.T_camera_in_world());
            d["T_hand_in_root"] = isometryToArray(v.state.T_N_in_root);
            d["object_pixels"] = v.object_pixels;
            return d;
          },
          py::arg("q"), py::arg("seed") = 1,
          "Renders the eye's view at joints q [rad] (torso + arm): dict(color, second_color, "
          "depth [m], mask, robot_mask, q, q_reported, viewpoint, reported_viewpoint, visible, "
          "camera, T_camera_in_root, T_hand_in_root (4x4), object_pixels).");

  py::class_<TableTopRigHandle>(m, "TableTopRig",
                                "Table-top scenes seen by a simulated Kinect (docs/sim.md).")
      .def(py::init([](const std::string& kind, bool ideal) {
             py::gil_scoped_release unlocked;
             return std::make_unique<TableTopRigHandle>(kind, ideal);
           }),
           py::arg("kind") = "boxes", py::arg("ideal_sensor") = false,
           "kind: boxes, stacked, occluded, cylinders, mixed or complex.")
      .def(
          "render",
          [](TableTopRigHandle& h, int index, std::uint64_t seed) {
            sim::TableTopSample s;
            {
              py::gil_scoped_release unlocked;
              s = h.render(index, seed);
            }
            py::dict d = cloudToDict(*s.cloud);
            py::array_t<std::uint32_t> label(static_cast<py::ssize_t>(s.labels.size()));
            std::copy(s.labels.begin(), s.labels.end(), label.mutable_data());
            d["label"] = label;
            d["camera"] = cameraToDict(s.camera);
            py::list objects;
            for (const auto& o : s.objects)
              objects.append(py::dict(py::arg("name") = o.name, py::arg("shape") = o.shape,
                                      py::arg("label") = o.label, py::arg("points") = o.points));
            d["objects"] = objects;
            return d;
          },
          py::arg("index") = 0, py::arg("seed") = 1,
          "One scene as an organized labelled cloud: dict(xyz, rgb, label (mOSD convention), "
          "width, height, camera, objects).");
}

}  // namespace mop::python
