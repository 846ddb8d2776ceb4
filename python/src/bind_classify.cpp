#include <pybind11/stl.h>

#include <memory>

#include "bindings.hpp"
#include "convert.hpp"
#include "mop/classify/feature_table.hpp"
#include "mop/classify/train_model.hpp"
#include "mop/classify/view_classifier.hpp"
#include "mop/core/error.hpp"

namespace mop::python {

//! An object view dict(color=uint8 RGB [H,W,3], points=float32 [H,W,3] (camera frame [m], NaN =
//! missing), mask=uint8 [H,W] or None, camera=dict, seed=int).
features::ObjectView objectViewFromDict(const py::handle& obj, const std::string& what) {
  if (!py::isinstance<py::dict>(obj))
    throw InvalidArgument(what + ": expected a dict(color, points, camera[, mask, seed])");
  const auto d = py::reinterpret_borrow<py::dict>(obj);
  for (const char* k : {"color", "points", "camera"})
    if (!d.contains(k)) throw InvalidArgument(what + ": missing key '" + k + "'");
  features::ObjectView v;
  v.color = colorFromArray(d["color"], what + "['color']");
  v.points = pointsFromArray(d["points"], what + "['points']");
  if (d.contains("mask") && !d["mask"].is_none())
    v.mask = maskFromArray(d["mask"], what + "['mask']");
  v.camera = cameraFromDict(d["camera"], what + "['camera']");
  if (d.contains("seed")) v.seed = d["seed"].cast<std::uint64_t>();
  if (v.points.size() != v.color.size() || (!v.mask.empty() && v.mask.size() != v.color.size()))
    throw InvalidArgument(what + ": color, points and mask must have the same height and width");
  return v;
}

void bindClassify(py::module_ m) {
  py::class_<classify::ViewClassifier, std::shared_ptr<classify::ViewClassifier>>(
      m, "Classifier",
      "A trained composite classifier (a `mop train` model file) applied to object views.")
      .def(py::init([](const std::string& path, const std::string& mode) {
             py::gil_scoped_release unlocked;
             return std::make_shared<classify::ViewClassifier>(path, mode);
           }),
           py::arg("path"), py::arg("mode") = "",
           "Loads a model (IoError / DataError name the file); mode: 2d, 3d, 2d+3d or '' (the "
           "model's default).")
      .def_property_readonly("mode", &classify::ViewClassifier::mode)
      .def_property_readonly("classes", &classify::ViewClassifier::classNames)
      .def(
          "classify",
          [](const classify::ViewClassifier& c, const py::dict& view) {
            const features::ObjectView v = objectViewFromDict(view, "view");
            classify::Prediction p;
            {
              py::gil_scoped_release unlocked;
              p = c.classify(v);
            }
            py::dict scores;
            for (std::size_t j = 0; j < p.scores.size(); ++j)
              scores[py::str(c.className(static_cast<int>(j)))] = p.scores[j];
            py::dict probabilities;
            for (std::size_t j = 0; j < p.probabilities.size(); ++j)
              probabilities[py::str(c.className(static_cast<int>(j)))] = p.probabilities[j];
            return py::dict(py::arg("label") = c.className(p.label),
                            py::arg("confidence") = p.confidence, py::arg("scores") = scores,
                            py::arg("probabilities") = probabilities);
          },
          py::arg("view"),
          "Label of an object view dict(color, points, camera[, mask, seed]): dict(label, "
          "confidence in [-1, 1], scores and calibrated probabilities per class).");
  m.def(
      "train",
      [](const std::string& features, const std::string& out, bool quick, int words,
         std::uint64_t seed) {
        classify::TrainModelOptions o;
        o.quick = quick;
        o.words = words;
        o.seed = seed;
        o.validate();
        ProgressOptions quiet;
        quiet.quiet = true;
        {
          py::gil_scoped_release unlocked;
          const classify::FeatureTable table = classify::loadFeatureTable(features);
          classify::saveModel(out, classify::trainModel(table, o, quiet));
        }
        py::gil_scoped_release unlocked;
        return std::make_shared<classify::ViewClassifier>(out);
      },
      py::arg("features"), py::arg("out"), py::arg("quick") = true, py::arg("words") = 50,
      py::arg("seed") = 1,
      "Trains the composite classifier (sec. 2.5, `mop train`) on every view of a feature file "
      "(mop.features.extract, `mop features`), writes the model to `out` and returns it as a "
      "Classifier.");
}

}  // namespace mop::python
