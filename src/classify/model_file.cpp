#include "mop/classify/model_file.hpp"

#include <fstream>

#include "mop/core/error.hpp"
#include "mop/core/version.hpp"

namespace mop::classify {

namespace {
Json columnJson(const DescriptorColumn& c) {
  return {{"name", c.name},
          {"modality", c.modality},
          {"bow", c.bow},
          {"dim", c.dim},
          {"options", c.options}};
}
}  // namespace

void saveModel(const std::string& path, const ModelFile& m) {
  if (m.vocabularies.size() != m.columns.size())
    throw InvalidArgument("saveModel: one vocabulary slot per descriptor column required");
  Json header;
  header["columns"] = Json::array();
  for (const auto& c : m.columns) header["columns"].push_back(columnJson(c));
  header["vocabularies"] = Json::array();
  for (const auto& v : m.vocabularies)
    header["vocabularies"].push_back(v.empty() ? Json(nullptr) : v.toJson());
  header["training"] = m.training;
  header["mop_version"] = versionString();
  learn::ArchiveWriter w;
  w.tag("header");
  w.str(header.dump());
  m.classifier.save(w);
  w.save(path, kModelMagic, kModelFormatVersion);
}

ModelFile loadModel(const std::string& path) {
  learn::ArchiveReader r = learn::ArchiveReader::open(path, kModelMagic, kModelFormatVersion);
  r.expect("header");
  Json h;
  try {
    h = Json::parse(r.str());
  } catch (const nlohmann::json::exception& e) {
    r.fail(std::string("header is not JSON: ") + e.what());
  }
  ModelFile m;
  try {
    for (const auto& c : h.at("columns")) {
      DescriptorColumn col;
      col.name = c.at("name").get<std::string>();
      col.modality = c.at("modality").get<std::string>();
      col.bow = c.at("bow").get<bool>();
      col.dim = c.at("dim").get<int>();
      col.options = c.at("options");
      m.columns.push_back(col);
    }
    for (const auto& v : h.at("vocabularies"))
      m.vocabularies.push_back(v.is_null() ? features::Vocabulary()
                                           : features::Vocabulary::fromJson(v, path));
    m.training = h.value("training", Json::object());
    m.mop_version = h.value("mop_version", std::string());
  } catch (const nlohmann::json::exception& e) {
    r.fail(std::string("header: ") + e.what());
  }
  m.classifier = CompositeClassifier::load(r);
  r.expectEnd();
  if (m.columns.size() != m.vocabularies.size() ||
      static_cast<int>(m.columns.size()) != m.classifier.bank().descriptors())
    r.fail("descriptor columns, vocabularies and SVM bank disagree in number");
  for (std::size_t c = 0; c < m.columns.size(); ++c) {
    if (m.classifier.bank().descriptor(static_cast<int>(c)).name != m.columns[c].name)
      r.fail("descriptor " + std::to_string(c) + " named differently in header and bank");
    if (m.columns[c].bow && m.vocabularies[c].empty())
      r.fail("bag-of-words descriptor '" + m.columns[c].name + "' has no vocabulary");
  }
  return m;
}

Json modelInfo(const ModelFile& m) {
  Json j = m.classifier.summary();
  j["kind"] = "model";
  j["format_version"] = kModelFormatVersion;
  j["mop_version"] = m.mop_version;
  j["default_mode"] = m.classifier.defaultMode();
  Json cols = Json::array();
  for (const auto& c : m.columns) cols.push_back(columnJson(c));
  j["columns"] = cols;
  j["training"] = m.training;
  return j;
}

void requireCompatibleColumns(const std::vector<DescriptorColumn>& model,
                              const std::vector<DescriptorColumn>& feats,
                              const std::string& where) {
  for (const auto& mc : model) {
    const DescriptorColumn* f = nullptr;
    for (const auto& fc : feats)
      if (fc.name == mc.name) f = &fc;
    if (!f)
      throw DataError(where + ": descriptor '" + mc.name + "' required by the model is missing");
    if (f->bow != mc.bow || f->dim != mc.dim)
      throw DataError(where + ": descriptor '" + mc.name + "' has dimension " +
                      std::to_string(f->dim) + (f->bow ? " (local)" : "") + ", the model expects " +
                      std::to_string(mc.dim) + (mc.bow ? " (local)" : "") +
                      " — another descriptor configuration");
    if (f->options != mc.options)
      throw DataError(where + ": descriptor '" + mc.name + "' was computed with options " +
                      f->options.dump() + ", the model was trained with " + mc.options.dump() +
                      " — another descriptor configuration");
  }
}

std::vector<Prediction> classifyTable(const ModelFile& m, const FeatureTable& t,
                                      const std::string& mode, const std::string& where) {
  if (!m.classifier.hasMode(mode)) throw InvalidArgument("mode '" + mode + "' is not in the model");
  requireCompatibleColumns(m.columns, t.columns, where);
  std::vector<int> col_of;  // model column -> table column
  for (const auto& c : m.columns) col_of.push_back(t.columnIndex(c.name));
  std::vector<Prediction> out;
  out.reserve(t.views.size());
  std::vector<std::vector<float>> values(m.columns.size());
  std::vector<const float*> raw(m.columns.size());
  for (const auto& v : t.views) {
    for (std::size_t k = 0; k < m.columns.size(); ++k) {
      const auto tc = static_cast<std::size_t>(col_of[k]);
      values[k] = m.columns[k].bow ? m.vocabularies[k].histogram(v.local[tc]) : v.global[tc];
      raw[k] = values[k].data();
    }
    out.push_back(m.classifier.predict(mode, raw));
  }
  return out;
}

Json classifyFeatureFiles(const ModelFile& m, const std::vector<std::string>& files,
                          const std::string& mode_given) {
  const std::string mode = mode_given.empty() ? m.classifier.defaultMode() : mode_given;
  if (!m.classifier.hasMode(mode)) throw InvalidArgument("--mode " + mode + ": not in the model");
  const auto& classes = m.classifier.bank().classNames();
  Json views = Json::array();
  for (const auto& file : files) {
    const FeatureTable t = loadFeatureTable(file);
    const std::vector<Prediction> ps = classifyTable(m, t, mode, file);
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const ViewFeatures& v = t.views[i];
      Json scores = Json::object();
      for (std::size_t c = 0; c < ps[i].scores.size(); ++c) scores[classes[c]] = ps[i].scores[c];
      views.push_back({{"view", v.category + "/" + v.instance + "/" + std::to_string(v.view)},
                       {"label", classes[static_cast<std::size_t>(ps[i].label)]},
                       {"confidence", ps[i].confidence},
                       {"scores", scores}});
    }
  }
  return {{"mode", mode}, {"views", views}};
}

}  // namespace mop::classify
