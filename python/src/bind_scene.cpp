#include <pybind11/stl.h>

#include <iomanip>
#include <memory>
#include <sstream>

#include "bindings.hpp"
#include "convert.hpp"
#include "mop/classify/view_classifier.hpp"
#include "mop/core/error.hpp"
#include "mop/scene/candidate_view.hpp"
#include "mop/scene/table_top.hpp"
#include "mop/scene/table_top_parameters.hpp"

namespace mop::python {
namespace {

scene::TableTopValue toValue(const std::string& name, const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) return v.cast<std::int64_t>();
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  throw InvalidArgument(name + ": expected a bool, int, float or str, got " +
                        py::str(py::type::handle_of(v)).cast<std::string>());
}

py::object fromValue(const scene::TableTopValue& v) {
  return std::visit([](const auto& x) { return py::object(py::cast(x)); }, v);
}

py::array vec3(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  std::copy(v.data(), v.data() + 3, a.mutable_data());
  return a;
}

}  // namespace

void bindScene(py::module_ m) {
  m.def(
      "options",
      []() {
        py::dict d;
        const scene::TableTopOptions o;
        for (const auto& p : scene::tableTopParameters()) d[py::str(p.name)] = fromValue(p.get(o));
        return d;
      },
      "The options of segment() and their defaults (those of `mop scene`): name -> value.");
  m.def(
      "segment",
      [](const py::object& xyz, const py::object& rgb, int width, int height,
         const py::kwargs& kwargs) {
        std::map<std::string, scene::TableTopValue> given;
        std::shared_ptr<const classify::ViewClassifier> classifier;
        std::optional<PinholeCamera> camera;
        for (const auto& [key, value] : kwargs) {
          const std::string name = key.cast<std::string>();
          if (name == "model") {
            if (py::isinstance<py::str>(value))
              classifier = std::make_shared<classify::ViewClassifier>(value.cast<std::string>());
            else
              classifier = value.cast<std::shared_ptr<const classify::ViewClassifier>>();
          } else if (name == "camera") {
            camera = cameraFromDict(value, "camera");
          } else {
            given[name] = toValue(name, value);
          }
        }
        const scene::TableTopOptions o = scene::tableTopOptionsFrom(given);
        const CloudXYZRGBA cloud = cloudFromArrays(xyz, rgb, width, height);
        scene::TableTopScene s;
        std::vector<classify::Prediction> predictions;
        {
          py::gil_scoped_release unlocked;
          s = scene::segmentTableTop(cloud, o);
          if (classifier && !s.candidates.empty()) {
            if (height <= 1)
              throw DataError(
                  "unorganized cloud: candidates cannot become image views to classify");
            if (!camera) camera = scene::estimateCamera(cloud);
            for (std::size_t k = 0; k < s.candidates.size(); ++k)
              predictions.push_back(classifier->classify(
                  scene::makeCandidateView(cloud, *camera, s.candidates[k]), o.plane.seed + k));
          }
        }
        py::list out;
        for (std::size_t k = 0; k < s.candidates.size(); ++k) {
          const auto& c = s.candidates[k];
          py::dict d;
          py::array_t<std::int64_t> idx(static_cast<py::ssize_t>(c.indices.size()));
          std::copy(c.indices.begin(), c.indices.end(), idx.mutable_data());
          d["points"] = idx;
          d["centroid"] = vec3(c.centroid);
          d["mode"] = vec3(c.mode);
          d["box_min"] = vec3(c.box_in_table.min());
          d["box_max"] = vec3(c.box_in_table.max());
          const auto corners = scene::boxCornersInCamera(c, s.plane.T_table_in_camera);
          py::array_t<double> box({py::ssize_t{8}, py::ssize_t{3}});
          for (std::size_t q = 0; q < 8; ++q)
            for (int j = 0; j < 3; ++j)
              box.mutable_at(static_cast<py::ssize_t>(q), j) = corners[q][j];
          d["box_corners"] = box;
          d["image_box"] = c.image_box.empty()
                               ? py::object(py::none())
                               : py::object(py::make_tuple(c.image_box.x, c.image_box.y,
                                                           c.image_box.width, c.image_box.height));
          if (classifier) {
            const auto& p = predictions[k];
            d["label"] = classifier->className(p.label);
            d["confidence"] = p.confidence;
            py::dict scores;
            for (std::size_t j = 0; j < p.scores.size(); ++j)
              scores[py::str(classifier->className(static_cast<int>(j)))] = p.scores[j];
            d["scores"] = scores;
            py::dict probabilities;
            for (std::size_t j = 0; j < p.probabilities.size(); ++j)
              probabilities[py::str(classifier->className(static_cast<int>(j)))] =
                  p.probabilities[j];
            d["probabilities"] = probabilities;
          }
          out.append(d);
        }
        return out;
      },
      py::arg("xyz"), py::arg("rgb"), py::arg("width"), py::arg("height"),
      "Object candidates of a table-top cloud (the pipeline of `mop scene`). xyz: float [N,3] "
      "(NaN = no point), rgb: uint8 [N,3] or None, N = width x height (height > 1: organized). "
      "Options as keywords with the names of options() (bandwidth=0.06, plain=True, ...); "
      "model= a classifier model path or mop.classify.Classifier labels the candidates "
      "(organized clouds; camera= dict(fx, fy, cx, cy, width, height), else fitted). Returns a "
      "list of dicts, largest first: points (indices into the cloud), centroid, mode (camera "
      "frame [m]), box_min, box_max (table frame [m]), box_corners [8,3] (camera frame), "
      "image_box (x, y, w, h) or None, and with a model label, confidence, scores, probabilities.");
  m.def(
      "candidate_view",
      [](const py::object& xyz, const py::object& rgb, int width, int height,
         const py::dict& candidate, const py::object& camera_obj, int margin, std::uint64_t seed) {
        if (height <= 1)
          throw InvalidArgument("candidate_view: needs an organized cloud (height > 1)");
        const CloudXYZRGBA cloud = cloudFromArrays(xyz, rgb, width, height);
        if (!candidate.contains("points"))
          throw InvalidArgument("candidate: expected a dict of segment() with 'points'");
        const auto idx =
            py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(
                candidate["points"]);
        if (!idx || idx.ndim() != 1)
          throw InvalidArgument("candidate['points']: expected a 1-D array of point indices");
        scene::SceneCandidate c;
        for (py::ssize_t i = 0; i < idx.shape(0); ++i) {
          const std::int64_t k = idx.at(i);
          if (k < 0 || k >= static_cast<std::int64_t>(cloud.size()))
            throw InvalidArgument("candidate['points']: index " + std::to_string(k) +
                                  " outside the cloud of " + std::to_string(cloud.size()) +
                                  " points");
          c.indices.push_back(static_cast<int>(k));
        }
        scene::CandidateView v;
        {
          py::gil_scoped_release unlocked;
          const PinholeCamera camera = camera_obj.is_none() ? scene::estimateCamera(cloud) : [&] {
            py::gil_scoped_acquire gil;
            return cameraFromDict(camera_obj, "camera");
          }();
          v = scene::makeCandidateView(cloud, camera, c, margin);
        }
        py::dict d;
        d["color"] = colorToArray(v.frame.color);
        d["points"] = matToArray(v.points);
        d["mask"] = matToArray(v.frame.mask);
        d["camera"] = cameraToDict(v.frame.camera);
        d["seed"] = seed;
        d["crop"] = py::make_tuple(v.crop.x, v.crop.y, v.crop.width, v.crop.height);
        return d;
      },
      py::arg("xyz"), py::arg("rgb"), py::arg("width"), py::arg("height"), py::arg("candidate"),
      py::arg("camera") = py::none(), py::arg("margin") = 8, py::arg("seed") = 0,
      "A candidate of segment() as an object view dict(color, points, mask, camera, seed, crop) "
      "for mop.features.compute / mop.classify.Classifier.classify (what `mop scene --model` "
      "classifies). camera: the cloud's intrinsics, fitted when None.");
}

}  // namespace mop::python
