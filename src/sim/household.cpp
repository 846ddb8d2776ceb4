#include "mop/sim/household.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "mop/core/error.hpp"
#include "mop/core/rng.hpp"
#include "mop/sim/object_set.hpp"

namespace mop::sim {

namespace {

// ---- small JSON builders ------------------------------------------------------------------------

using Color = std::array<double, 3>;

Json cj(const Color& c) { return Json::array({c[0], c[1], c[2]}); }

Color hsv(double h, double s, double v) {
  h = std::fmod(std::fmod(h, 360.0) + 360.0, 360.0) / 60.0;
  const int i = static_cast<int>(h);
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (i) {
    case 0:
      return {v, t, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, t};
    case 3:
      return {p, q, v};
    case 4:
      return {t, p, v};
    default:
      return {v, p, q};
  }
}

Color mix(const Color& a, const Color& b, double t) {
  return {a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t};
}

// Any hue; saturation/value ranges control how vivid.
Color anyColor(Rng& r, double s0 = 0.4, double s1 = 0.95, double v0 = 0.35, double v1 = 0.95) {
  return hsv(r.uniform(0, 360), r.uniform(s0, s1), r.uniform(v0, v1));
}
Color grey(double v) { return {v, v, v}; }
// A neutral (white/grey/black/silver) or a colour, with probability p_neutral of neutral.
Color paletteColor(Rng& r, double p_neutral) {
  if (r.bernoulli(p_neutral)) return grey(r.uniform(0.05, 0.95));
  return anyColor(r);
}
Color contrasting(Rng& r, const Color& c) {
  const double lum = 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2];
  return lum > 0.5 ? hsv(r.uniform(0, 360), r.uniform(0, 0.9), r.uniform(0.02, 0.3))
                   : hsv(r.uniform(0, 360), r.uniform(0, 0.5), r.uniform(0.85, 1.0));
}

Json transform(double tx, double ty, double tz, double rx = 0, double ry = 0, double rz = 0) {
  Json t{{"translation", Json::array({tx, ty, tz})}};
  if (rx != 0 || ry != 0 || rz != 0) t["rotation_deg"] = Json::array({rx, ry, rz});
  return t;
}

Json material(const Color& c, double specular = 0.1, double shininess = 20) {
  return Json{{"color", cj(c)}, {"specular", specular}, {"shininess", shininess}};
}
Json metal(const Color& c, double tof_specularity) {
  Json m = material(c, 0.8, 80);
  m["tof_specularity"] = tof_specularity;
  return m;
}

std::string randomWord(Rng& r, int min_len, int max_len) {
  static const char* kLetters = "ABCDEFGHIKLMNOPRSTUVWZ";
  const int n = static_cast<int>(r.uniformInt(min_len, max_len));
  std::string s;
  for (int i = 0; i < n; ++i) s += kLetters[r.uniformInt(0, 21)];
  return s;
}

std::uint64_t layerSeed(Rng& r) { return static_cast<std::uint64_t>(r.uniformInt(1, 1LL << 40)); }

// A printed packaging design: background, optional stripes/bands, a logo, a brand word, text
// blocks, noise. Used for cans, cartons, bottle labels, book covers, dish liquids.
Json printedTexture(Rng& r, int w, int h, const Color& bg, double busy = 1.0) {
  Json layers = Json::array();
  const Color accent = anyColor(r), ink = contrasting(r, bg);
  if (r.bernoulli(0.4 * busy))
    layers.push_back({{"type", "stripes"},
                      {"colors", Json::array({cj(bg), cj(mix(bg, accent, r.uniform(0.3, 1.0)))})},
                      {"count", r.uniformInt(2, 12)},
                      {"angle_deg", r.bernoulli(0.5) ? 0.0 : r.uniform(-60, 60)}});
  const int bands = static_cast<int>(r.uniformInt(0, static_cast<int>(2 * busy + 0.5)));
  for (int b = 0; b < bands; ++b) {
    const double v0 = r.uniform(0, 0.85);
    layers.push_back({{"type", "rect"},
                      {"rect", Json::array({0.0, v0, 1.0, v0 + r.uniform(0.05, 0.25)})},
                      {"color", cj(r.bernoulli(0.5) ? accent : anyColor(r))}});
  }
  if (r.bernoulli(0.7)) {
    const double cu = r.uniform(0.2, 0.8), cv = r.uniform(0.2, 0.7);
    layers.push_back({{"type", "ellipse"},
                      {"center", Json::array({cu, cv})},
                      {"radii", Json::array({r.uniform(0.05, 0.2), r.uniform(0.05, 0.2)})},
                      {"color", cj(anyColor(r))}});
  }
  layers.push_back({{"type", "text"},
                    {"text", randomWord(r, 3, 7)},
                    {"position", Json::array({r.uniform(0.05, 0.4), r.uniform(0.2, 0.6)})},
                    {"height", r.uniform(0.06, 0.14)},
                    {"color", cj(ink)},
                    {"thickness", static_cast<int>(r.uniformInt(1, 4))}});
  const double tv = r.uniform(0.6, 0.75);
  layers.push_back({{"type", "text_blocks"},
                    {"rect", Json::array({r.uniform(0.05, 0.2), tv, r.uniform(0.6, 0.95),
                                          tv + r.uniform(0.1, 0.22)})},
                    {"color", cj(ink)},
                    {"lines", r.uniformInt(2, 6)},
                    {"seed", layerSeed(r)}});
  layers.push_back({{"type", "noise"},
                    {"amplitude", r.uniform(0.03, 0.12)},
                    {"scale", r.uniform(0.02, 0.2)},
                    {"seed", layerSeed(r)}});
  return Json{{"width", w}, {"height", h}, {"background", cj(bg)}, {"layers", layers}};
}

Json part(const std::string& name, const std::string& kind, Json geom, Json mat,
          Json tf = nullptr) {
  Json p{{"name", name}, {kind, std::move(geom)}, {"material", std::move(mat)}};
  if (!tf.is_null()) p["transform"] = std::move(tf);
  return p;
}

Json profileJ(const std::vector<std::array<double, 2>>& pts) {
  Json a = Json::array();
  for (const auto& p : pts) a.push_back(Json::array({p[0], p[1]}));
  return a;
}

// ---- the 18 categories
// ---------------------------------------------------------------------------

Json books(Rng& r) {
  const double w = r.uniform(0.12, 0.24), h = r.uniform(0.17, 0.30), t = r.uniform(0.012, 0.06);
  const Color cover = paletteColor(r, 0.3);
  const Color pages = mix(grey(0.95), Color{0.95, 0.9, 0.75}, r.uniform(0, 1));
  Json front = material(cover, 0.15, 30);
  front["texture"] = printedTexture(r, 256, 384, cover, 1.2);
  Json back = material(cover, 0.15, 30);
  back["texture"] = {{"width", 256},
                     {"height", 384},
                     {"background", cj(cover)},
                     {"layers", Json::array({{{"type", "text_blocks"},
                                              {"rect", Json::array({0.1, 0.15, 0.9, 0.7})},
                                              {"color", cj(contrasting(r, cover))},
                                              {"lines", r.uniformInt(6, 14)},
                                              {"seed", layerSeed(r)}}})}};
  Json spine = material(cover, 0.15, 30);
  spine["texture"] = {{"width", 64},
                      {"height", 384},
                      {"background", cj(cover)},
                      {"layers", Json::array({{{"type", "rect"},
                                               {"rect", Json::array({0.15, 0.1, 0.85, 0.6})},
                                               {"color", cj(contrasting(r, cover))}}})}};
  Json paper = material(pages, 0.05, 10);
  paper["texture"] = {
      {"width", 64},
      {"height", 64},
      {"background", cj(pages)},
      {"layers", Json::array({{{"type", "stripes"},
                               {"colors", Json::array({cj(pages), cj(mix(pages, grey(0.6), 0.3))})},
                               {"count", 24},
                               {"angle_deg", 90}}})}};
  // Standing upright: cover faces +y/-y, spine -x, page edges +x/top/bottom.
  Json p = part("block", "box", {{"size", Json::array({w, t, h})}}, paper, transform(0, 0, h / 2));
  p["face_materials"] = {{"+y", back},  {"-y", front}, {"-x", spine},
                         {"+x", paper}, {"+z", paper}, {"-z", paper}};
  return Json{{"parts", Json::array({p})}};
}

Json bottles(Rng& r) {
  const double R = r.uniform(0.028, 0.045), H = r.uniform(0.19, 0.33);
  const double neck = r.uniform(0.011, 0.016), neck_len = r.uniform(0.02, 0.06);
  const double shoulder = H - neck_len - r.uniform(0.03, 0.08);
  const bool glass = r.bernoulli(0.45), clear_plastic = !glass && r.bernoulli(0.5);
  const Color tint =
      glass
          ? (r.bernoulli(0.5) ? Color{0.3, 0.55, 0.3}
                              : (r.bernoulli(0.5) ? Color{0.5, 0.3, 0.15} : Color{0.85, 0.9, 0.9}))
          : (clear_plastic ? mix(grey(0.9), anyColor(r), r.uniform(0, 0.4)) : paletteColor(r, 0.3));
  Json body = material(tint, glass || clear_plastic ? 0.7 : 0.3, glass ? 120 : 40);
  if (glass || clear_plastic) {
    body["opacity"] = r.uniform(0.3, 0.6);
    body["tof_specularity"] = 0.6;
  }
  std::vector<std::array<double, 2>> prof = {{0, 0}, {R * 0.9, 0}, {R, R * 0.1}, {R, shoulder}};
  const int steps = 5;
  for (int i = 1; i <= steps; ++i) {  // curved shoulder
    const double t = static_cast<double>(i) / steps;
    prof.push_back({neck + (R - neck) * std::cos(t * M_PI / 2),
                    shoulder + (H - neck_len - shoulder) * std::sin(t * M_PI / 2)});
  }
  prof.push_back({neck, H});
  prof.push_back({0, H});
  Json parts =
      Json::array({part("body", "revolve", {{"profile", profileJ(prof)}, {"segments", 40}}, body)});
  const Color cap = anyColor(r);
  const double cap_h = r.uniform(0.012, 0.025);
  parts.push_back(part("cap", "cylinder",
                       {{"radius", neck * 1.2}, {"height", cap_h}, {"segments", 24}},
                       material(cap, 0.3, 40), transform(0, 0, H - 0.004)));
  if (r.bernoulli(0.85)) {  // label band
    const double lh = r.uniform(0.25, 0.45) * shoulder, lz = r.uniform(0.15, 0.35) * shoulder;
    const Color bg = paletteColor(r, 0.35);
    Json lab = material(bg, 0.15, 20);
    lab["texture"] = printedTexture(r, 512, 128, bg);
    std::vector<std::array<double, 2>> lp = {{R * 1.004, lz}, {R * 1.004, lz + lh}};
    parts.push_back(part("label", "revolve", {{"profile", profileJ(lp)}, {"segments", 40}}, lab));
  }
  return Json{{"parts", parts}};
}

Json binders(Rng& r) {
  const double depth = r.uniform(0.26, 0.32), spine = r.uniform(0.035, 0.085),
               h = r.uniform(0.29, 0.32);
  const Color c = paletteColor(r, 0.25);
  Json cover = material(c, 0.25, 30);
  if (r.bernoulli(0.3))
    cover["texture"] = {
        {"width", 128},
        {"height", 128},
        {"background", cj(c)},
        {"layers",
         Json::array(
             {{{"type", "noise"}, {"amplitude", 0.25}, {"scale", 0.05}, {"seed", layerSeed(r)}}})}};
  Json sp = material(c, 0.25, 30);
  const Color label = mix(grey(0.97), anyColor(r), r.uniform(0, 0.3));
  sp["texture"] = {{"width", 64},
                   {"height", 256},
                   {"background", cj(c)},
                   {"layers", Json::array({{{"type", "rect"},
                                            {"rect", Json::array({0.15, 0.08, 0.85, 0.55})},
                                            {"color", cj(label)}},
                                           {{"type", "text_blocks"},
                                            {"rect", Json::array({0.2, 0.1, 0.8, 0.3})},
                                            {"lines", 3},
                                            {"seed", layerSeed(r)}},
                                           {{"type", "ellipse"},
                                            {"center", Json::array({0.5, 0.75})},
                                            {"radii", Json::array({0.28, 0.06})},
                                            {"color", cj(grey(0.05))}}})}};
  // Standing on the shelf edge: spine faces -x; a binder is open-edged: page side darker inside.
  Json p = part("body", "box", {{"size", Json::array({spine, depth, h})}}, cover,
                transform(0, 0, h / 2));
  p["face_materials"] = {{"-x", sp}, {"+x", material(mix(c, grey(0.2), 0.4), 0.1, 10)}};
  Json parts = Json::array({p});
  // Metal ring mechanism visible on the open side.
  parts.push_back(part("mechanism", "box", {{"size", Json::array({0.004, depth * 0.6, h * 0.12})}},
                       metal(grey(0.7), 0.7), transform(spine / 2 + 0.001, 0, h * 0.5)));
  return Json{{"parts", parts}};
}

Json cans(Rng& r) {
  const bool slim = r.bernoulli(0.35);
  const double R = slim ? r.uniform(0.026, 0.029) : r.uniform(0.031, 0.034);
  const double H = slim ? r.uniform(0.13, 0.17) : r.uniform(0.09, 0.125);
  const double neck = R * r.uniform(0.82, 0.9);
  const Color bg = paletteColor(r, 0.3);
  Json body = material(bg, 0.6, 60);
  body["texture"] = printedTexture(r, 512, 256, bg, 1.3);
  body["tof_specularity"] = r.uniform(0.1, 0.35);
  Json parts = Json::array();
  // body (printed) and the metal top/bottom
  parts.push_back(part("body", "revolve",
                       {{"profile", profileJ({{R, 0.008}, {R, H - 0.012}})}, {"segments", 48}},
                       body));
  parts.push_back(
      part("ends", "revolve",
           {{"profile", profileJ({{0, 0.004}, {R * 0.85, 0}, {R, 0.008}})}, {"segments", 48}},
           metal(grey(0.75), 0.7)));
  parts.push_back(
      part("top", "revolve",
           {{"profile", profileJ({{R, H - 0.012}, {neck, H - 0.002}, {neck, H}, {0, H - 0.003}})},
            {"segments", 48}},
           metal(grey(r.uniform(0.6, 0.85)), 0.7)));
  return Json{{"parts", parts}};
}

Json coffeePots(Rng& r) {
  const double R = r.uniform(0.055, 0.08), H = r.uniform(0.17, 0.26);
  const bool carafe = r.bernoulli(0.4);
  const Color c = carafe ? Color{0.85, 0.9, 0.9} : paletteColor(r, 0.5);
  Json body =
      carafe ? material(c, 0.8, 120) : (r.bernoulli(0.4) ? metal(c, 0.5) : material(c, 0.4, 50));
  if (carafe) {
    body["opacity"] = r.uniform(0.3, 0.5);
    body["tof_specularity"] = 0.6;
  }
  const double bulge = r.uniform(0.9, 1.15), top = R * r.uniform(0.7, 0.95);
  std::vector<std::array<double, 2>> prof = {{0, 0}, {R * 0.92, 0}, {R, 0.01}};
  for (int i = 1; i <= 6; ++i) {
    const double t = i / 6.0;
    prof.push_back(
        {R + (R * bulge - R) * std::sin(t * M_PI) + (top - R) * t, 0.01 + t * (H * 0.85 - 0.01)});
  }
  prof.push_back({top * 0.97, H * 0.85});
  prof.push_back({0, H * 0.85});
  Json parts =
      Json::array({part("body", "revolve", {{"profile", profileJ(prof)}, {"segments", 40}}, body)});
  const Color trim = carafe ? grey(r.uniform(0.05, 0.3)) : contrasting(r, c);
  parts.push_back(
      part("lid", "revolve",
           {{"profile",
             profileJ({{top, H * 0.85}, {top, H * 0.9}, {top * 0.5, H * 0.97}, {0, H * 0.97}})},
            {"segments", 32}},
           material(trim, 0.3, 30)));
  parts.push_back(part("knob", "ellipsoid", {{"radii", Json::array({0.012, 0.012, 0.012})}},
                       material(trim, 0.3, 30), transform(0, 0, H * 0.98)));
  const double hr = r.uniform(0.006, 0.01);
  parts.push_back(part(
      "handle", "tube",
      {{"path",
        Json::array({Json::array({R * 0.9, 0, H * 0.75}), Json::array({R + 0.04, 0, H * 0.72}),
                     Json::array({R + 0.045, 0, H * 0.4}), Json::array({R * 0.95, 0, H * 0.25})})},
       {"radius", hr}},
      material(trim, 0.3, 30)));
  parts.push_back(part("spout", "tube",
                       {{"path", Json::array({Json::array({-top * 0.8, 0, H * 0.8}),
                                              Json::array({-top - 0.025, 0, H * 0.86})})},
                        {"radius", 0.008}},
                       body));
  return Json{{"parts", parts}};
}

Json cups(Rng& r) {
  const double Rb = r.uniform(0.025, 0.04), Rt = Rb * r.uniform(1.0, 1.35),
               H = r.uniform(0.065, 0.115);
  const double wall = r.uniform(0.0025, 0.005);
  const Color c = paletteColor(r, 0.4);
  Json mat = material(c, 0.5, 60);
  if (r.bernoulli(0.45)) {
    const Color c2 = anyColor(r);
    const int kind = static_cast<int>(r.uniformInt(0, 2));
    Json layers = Json::array();
    if (kind == 0)
      layers.push_back({{"type", "stripes"},
                        {"colors", Json::array({cj(c), cj(c2)})},
                        {"count", r.uniformInt(2, 10)},
                        {"angle_deg", r.bernoulli(0.5) ? 90.0 : 0.0}});
    else if (kind == 1)
      layers = printedTexture(r, 256, 128, c, 0.6)["layers"];
    else
      for (int i = 0; i < 6; ++i)
        layers.push_back({{"type", "ellipse"},
                          {"center", Json::array({r.uniform(0, 1), r.uniform(0.1, 0.5)})},
                          {"radii", Json::array({0.04, 0.08})},
                          {"color", cj(c2)}});
    mat["texture"] = {{"width", 256}, {"height", 128}, {"background", cj(c)}, {"layers", layers}};
  }
  const std::vector<std::array<double, 2>> prof = {
      {0, 0}, {Rb, 0}, {Rt, H}, {Rt - wall, H}, {Rb - wall, wall * 1.5}, {0, wall * 1.5}};
  Json parts =
      Json::array({part("body", "revolve", {{"profile", profileJ(prof)}, {"segments", 48}}, mat)});
  if (r.bernoulli(0.85)) {
    const double hr = r.uniform(0.004, 0.007), reach = r.uniform(0.018, 0.03);
    const double z0 = H * r.uniform(0.72, 0.85), z1 = H * r.uniform(0.2, 0.35);
    const double rz0 = Rb + (Rt - Rb) * z0 / H - wall / 2, rz1 = Rb + (Rt - Rb) * z1 / H - wall / 2;
    Json path = Json::array();
    for (int i = 0; i <= 10; ++i) {
      const double t = i / 10.0, z = z0 + (z1 - z0) * t;
      const double rr = rz0 + (rz1 - rz0) * t + reach * std::sin(t * M_PI);
      path.push_back(Json::array({rr, 0.0, z}));
    }
    parts.push_back(part("handle", "tube", {{"path", path}, {"radius", hr}, {"segments", 12}},
                         r.bernoulli(0.8) ? material(c, 0.5, 60) : material(anyColor(r), 0.5, 60)));
  }
  return Json{{"parts", parts}};
}

Json plates(Rng& r) {
  const double R = r.uniform(0.09, 0.14), h = r.uniform(0.015, 0.03),
               well = R * r.uniform(0.55, 0.75);
  const Color c = r.bernoulli(0.5) ? grey(r.uniform(0.85, 0.98)) : paletteColor(r, 0.3);
  Json mat = material(c, 0.6, 80);
  mat["tof_specularity"] = r.uniform(0.0, 0.3);
  if (r.bernoulli(0.5)) {
    const Color rim = anyColor(r);
    mat["texture"] = {{"width", 256},
                      {"height", 64},
                      {"background", cj(c)},
                      {"layers", Json::array({{{"type", "stripes"},
                                               {"colors", Json::array({cj(c), cj(rim), cj(c)})},
                                               {"count", r.uniformInt(3, 9)},
                                               {"angle_deg", 90}}})}};
  }
  const double t = 0.004;
  const std::vector<std::array<double, 2>> prof = {
      {0, 0},     {well * 0.9, 0},       {well, 0.003}, {R, h},
      {R - t, h}, {well - t, 0.003 + t}, {0, 0.003 + t}};
  return Json{{"parts", Json::array({part("plate", "revolve",
                                          {{"profile", profileJ(prof)}, {"segments", 64}}, mat)})}};
}

Json dishLiquids(Rng& r) {
  const double W = r.uniform(0.05, 0.08), D = W * r.uniform(0.35, 0.6), H = r.uniform(0.17, 0.26);
  const Color c = anyColor(r, 0.5, 1.0, 0.5, 1.0);
  Json body = material(c, 0.5, 60);
  if (r.bernoulli(0.4)) {
    body["opacity"] = r.uniform(0.5, 0.8);
    body["tof_specularity"] = 0.4;
  }
  const double neck = r.uniform(0.01, 0.014);
  std::vector<std::array<double, 2>> prof = {{0, 0}, {0.95, 0}, {1.0, 0.03}, {1.0, 0.7}};
  const double taper = r.uniform(0.0, 0.25);
  prof[3][0] = 1.0 - taper;
  for (int i = 1; i <= 4; ++i) {
    const double t = i / 4.0;
    prof.push_back({(1.0 - taper) + (neck / (W / 2) - (1.0 - taper)) * std::sin(t * M_PI / 2),
                    0.7 + 0.25 * std::sin(t * M_PI / 2)});
  }
  prof.push_back({0, 0.95});
  // Unit-radius profile scaled to an oval cross-section W × D and height H (mesh file-free).
  std::vector<std::array<double, 2>> scaled;
  for (auto& p : prof) scaled.push_back({p[0] * W / 2, p[1] * H});
  // Oval cross-section W × D: a circular revolve of radius W/2 squashed along y.
  Json body_part = part("body", "revolve", {{"profile", profileJ(scaled)}, {"segments", 40}}, body);
  body_part["scale"] = Json::array({1.0, D / W, 1.0});
  Json parts = Json::array({body_part});
  const Color cap = r.bernoulli(0.5) ? grey(r.uniform(0.1, 0.95)) : anyColor(r);
  parts.push_back(
      part("cap", "cylinder",
           {{"radius", neck * 1.3}, {"height", r.uniform(0.02, 0.035)}, {"segments", 24}},
           material(cap, 0.3, 40), transform(0, 0, 0.95 * H - 0.003)));
  if (r.bernoulli(0.8)) {
    const Color bg = r.bernoulli(0.5) ? grey(0.95) : mix(c, grey(1), 0.5);
    Json lab = material(bg, 0.2, 20);
    lab["texture"] = printedTexture(r, 128, 192, bg, 0.8);
    const double lw = W * 0.6, lh = H * r.uniform(0.3, 0.45);
    parts.push_back(
        part("label", "rect", {{"size", Json::array({lw, lh})}}, lab,
             transform(0, -(D / 2) * (1.0 - taper * 0.5) - 0.0015, H * 0.35, 90, 0, 0)));
  }
  return Json{{"parts", parts}};
}

Json drinkCartons(Rng& r) {
  const double w = r.uniform(0.055, 0.095), d = w * r.uniform(0.6, 1.0), h = r.uniform(0.12, 0.25);
  const bool gable = r.bernoulli(0.45);
  const Color bg = paletteColor(r, 0.3);
  Json printed = material(bg, 0.2, 30);
  printed["texture"] = printedTexture(r, 256, 384, bg, 1.3);
  Json side = material(bg, 0.2, 30);
  side["texture"] = printedTexture(r, 192, 384, bg, 0.7);
  Json plain = material(bg, 0.2, 30);
  Json body =
      part("body", "box", {{"size", Json::array({w, d, h})}}, plain, transform(0, 0, h / 2));
  body["face_materials"] = {{"-y", printed}, {"+y", printed}, {"+x", side}, {"-x", side}};
  Json parts = Json::array({body});
  if (gable) {
    const double gh = r.uniform(0.25, 0.45) * w;
    parts.push_back(
        part("gable", "extrude",
             {{"outline", profileJ({{-w / 2, 0}, {w / 2, 0}, {0.003, gh}, {-0.003, gh}})},
              {"height", d}},
             plain, transform(0, d / 2, h, 90, 0, 0)));
    parts.push_back(part("fin", "box", {{"size", Json::array({0.006, d, 0.012})}}, plain,
                         transform(0, 0, h + gh + 0.004)));
  }
  if (r.bernoulli(0.6)) {
    parts.push_back(
        part("cap", "cylinder", {{"radius", r.uniform(0.01, 0.015)}, {"height", 0.012}},
             material(anyColor(r), 0.3, 30),
             gable ? transform(w / 4, 0, h + 0.002, 0, -20, 0) : transform(w / 4, 0, h)));
  }
  return Json{{"parts", parts}};
}

// Silverware outlines in the xy plane: x along the length, handle end at x = 0.
Json handleOutline(double len, double w0, double w1) {
  return profileJ({{0, -w0 / 2}, {len, -w1 / 2}, {len, w1 / 2}, {0, w0 / 2}});
}

Json silverHandle(Rng& r, double len, Json& parts, const Color& metal_c) {
  const bool plastic = r.bernoulli(0.4);
  const double w = r.uniform(0.014, 0.024);
  Json mat = plastic ? material(paletteColor(r, 0.3), 0.3, 30) : metal(metal_c, 0.75);
  if (plastic)
    parts.push_back(
        part("handle", "extrude",
             {{"outline", profileJ({{0, -w / 2}, {len, -w * 0.35}, {len, w * 0.35}, {0, w / 2}})},
              {"height", r.uniform(0.006, 0.01)}},
             mat, transform(0, 0, -0.004)));
  else
    parts.push_back(part("handle", "flat",
                         {{"outline", handleOutline(len, w, w * 0.45)}, {"thickness", 0.0025}},
                         mat));
  return mat;
}

Json forks(Rng& r) {
  const double hl = r.uniform(0.09, 0.12), head = r.uniform(0.045, 0.06),
               hw = r.uniform(0.02, 0.028);
  const int tines = r.bernoulli(0.7) ? 4 : 3;
  const Color mc = grey(r.uniform(0.6, 0.85));
  Json parts = Json::array();
  silverHandle(r, hl, parts, mc);
  // neck + head with tines (concave outline)
  std::vector<std::array<double, 2>> o = {
      {hl - 0.002, -0.004}, {hl + 0.02, -hw / 2}, {hl + 0.02 + head, -hw / 2}};
  const double tw = hw / (2 * tines - 1);
  for (int i = 0; i < tines; ++i) {
    const double y0 = -hw / 2 + 2 * i * tw;
    if (i > 0) {
      o.push_back({hl + 0.02 + head * 0.45, y0});
      o.push_back({hl + 0.02 + head, y0});
    }
    o.push_back({hl + 0.02 + head, y0 + tw});
    if (i + 1 < tines) o.push_back({hl + 0.02 + head * 0.45, y0 + tw});
  }
  o.push_back({hl + 0.02, hw / 2});
  o.push_back({hl - 0.002, 0.004});
  parts.push_back(
      part("head", "flat", {{"outline", profileJ(o)}, {"thickness", 0.002}}, metal(mc, 0.75)));
  return Json{{"parts", parts}};
}

Json knives(Rng& r) {
  const double hl = r.uniform(0.09, 0.12), bl = r.uniform(0.1, 0.14), bw = r.uniform(0.015, 0.025);
  const Color mc = grey(r.uniform(0.65, 0.9));
  Json parts = Json::array();
  silverHandle(r, hl, parts, mc);
  const bool pointed = r.bernoulli(0.5);
  std::vector<std::array<double, 2>> o = {{hl - 0.003, -0.004},
                                          {hl + 0.01, -bw * 0.4},
                                          {hl + bl * 0.8, -bw * 0.45},
                                          {hl + bl, pointed ? 0.0 : -bw * 0.2},
                                          {hl + bl, pointed ? bw * 0.1 : bw * 0.3},
                                          {hl + 0.01, bw * 0.5},
                                          {hl - 0.003, 0.004}};
  parts.push_back(
      part("blade", "flat", {{"outline", profileJ(o)}, {"thickness", 0.0018}}, metal(mc, 0.85)));
  return Json{{"parts", parts}};
}

Json spoons(Rng& r) {
  const double hl = r.uniform(0.09, 0.13), bl = r.uniform(0.04, 0.065),
               bw = bl * r.uniform(0.55, 0.7);
  const Color mc = grey(r.uniform(0.6, 0.88));
  Json parts = Json::array();
  silverHandle(r, hl, parts, mc);
  parts.push_back(part("bowl", "ellipsoid",
                       {{"radii", Json::array({bl / 2, bw / 2, r.uniform(0.005, 0.009)})}},
                       metal(mc, 0.8), transform(hl + bl / 2, 0, 0.002)));
  return Json{{"parts", parts}};
}

Json pens(Rng& r) {
  const double L = r.uniform(0.125, 0.15), R = r.uniform(0.004, 0.0065);
  const Color c = paletteColor(r, 0.3), c2 = r.bernoulli(0.5) ? c : anyColor(r);
  // Lying on the turntable, long axis along x; centre height = radius.
  Json parts = Json::array();
  const double cap_l = L * r.uniform(0.3, 0.4);
  parts.push_back(part(
      "barrel", "tube",
      {{"path", Json::array({Json::array({-L / 2, 0, R}), Json::array({L / 2 - cap_l, 0, R})})},
       {"radius", R},
       {"segments", 16}},
      material(c, 0.4, 50)));
  parts.push_back(
      part("cap", "tube",
           {{"path", Json::array({Json::array({L / 2 - cap_l, 0, R}), Json::array({L / 2, 0, R})})},
            {"radius", R * 1.1},
            {"segments", 16}},
           material(c2, 0.4, 50)));
  parts.push_back(part(
      "tip", "tube",
      {{"path", Json::array({Json::array({-L / 2 - 0.012, 0, R}), Json::array({-L / 2, 0, R})})},
       {"radius", R * 0.6},
       {"segments", 12}},
      r.bernoulli(0.5) ? metal(grey(0.7), 0.6) : material(grey(0.1), 0.3, 30)));
  parts.push_back(part("clip", "box", {{"size", Json::array({cap_l * 0.8, 0.003, 0.0015})}},
                       metal(grey(0.75), 0.7), transform(L / 2 - cap_l * 0.5, 0, 2 * R + 0.0015)));
  return Json{{"parts", parts}};
}

Json perforators(Rng& r) {
  const double L = r.uniform(0.11, 0.14), W = r.uniform(0.07, 0.1), Hb = 0.012,
               H = r.uniform(0.05, 0.075);
  const Color c = paletteColor(r, 0.4);
  Json parts = Json::array();
  parts.push_back(part("base", "box", {{"size", Json::array({L, W, Hb})}},
                       material(grey(r.uniform(0.05, 0.4)), 0.2, 20), transform(0, 0, Hb / 2)));
  // lever: side profile extruded across the width
  const std::vector<std::array<double, 2>> side = {{-L / 2, Hb},        {L * 0.3, Hb},
                                                   {L * 0.45, H * 0.6}, {L * 0.2, H},
                                                   {-L * 0.3, H * 0.9}, {-L / 2, H * 0.5}};
  parts.push_back(part("lever", "extrude", {{"outline", profileJ(side)}, {"height", W * 0.85}},
                       material(c, 0.4, 40), transform(0, W * 0.425, 0, 90, 0, 0)));
  parts.push_back(part("guide", "box", {{"size", Json::array({0.004, W * 0.7, 0.01})}},
                       metal(grey(0.6), 0.5), transform(L * 0.4, 0, Hb + 0.005)));
  return Json{{"parts", parts}};
}

Json phones(Rng& r) {
  const double L = r.uniform(0.1, 0.13), W = r.uniform(0.045, 0.065), T = r.uniform(0.009, 0.02);
  const Color c = r.bernoulli(0.6) ? grey(r.uniform(0.05, 0.8)) : anyColor(r, 0.3, 0.8, 0.2, 0.8);
  Json parts = Json::array();
  Json outline = Json::array();
  const double rr = std::min(W, L) * r.uniform(0.1, 0.25);
  for (int c4 = 0; c4 < 4; ++c4)
    for (int k = 0; k <= 4; ++k) {
      const double a = -M_PI / 2 + c4 * M_PI / 2 + (M_PI / 2) * k / 4.0;
      const double cx = (c4 == 0 || c4 == 1) ? L / 2 - rr : -L / 2 + rr,
                   cy = (c4 == 1 || c4 == 2) ? W / 2 - rr : -W / 2 + rr;
      outline.push_back(Json::array({cx + rr * std::cos(a), cy + rr * std::sin(a)}));
    }
  parts.push_back(
      part("body", "extrude", {{"outline", outline}, {"height", T}}, material(c, 0.4, 50)));
  Json screen = material(grey(0.04), 0.8, 120);
  screen["tof_specularity"] = 0.5;
  parts.push_back(part("screen", "rect", {{"size", Json::array({L * 0.4, W * 0.75})}}, screen,
                       transform(L * 0.22, 0, T + 0.0005)));
  Json keys = material(grey(0.7), 0.2, 20);
  keys["texture"] = {
      {"width", 96},
      {"height", 128},
      {"background", cj(c)},
      {"layers", Json::array({{{"type", "checker"},
                               {"count", Json::array({3, 4})},
                               {"colors", Json::array({cj(grey(r.uniform(0.1, 0.9))), cj(c)})}}})}};
  parts.push_back(part("keypad", "rect", {{"size", Json::array({L * 0.4, W * 0.7})}}, keys,
                       transform(-L * 0.22, 0, T + 0.0005, 0, 0, 90)));
  return Json{{"parts", parts}};
}

Json scissors(Rng& r) {
  const double bl = r.uniform(0.07, 0.11), rl = r.uniform(0.035, 0.05), ang = r.uniform(8, 25);
  const Color hc = anyColor(r, 0.5, 1.0, 0.2, 0.9);
  const Color mc = grey(r.uniform(0.65, 0.85));
  Json parts = Json::array();
  for (int s = -1; s <= 1; s += 2) {
    const double a = s * ang / 2;
    const std::vector<std::array<double, 2>> blade = {
        {0, -0.004}, {bl, -0.001}, {bl, 0.002}, {0, 0.009}};
    parts.push_back(part(s < 0 ? "blade_a" : "blade_b", "flat",
                         {{"outline", profileJ(blade)}, {"thickness", 0.0018}}, metal(mc, 0.8),
                         transform(0, 0, s * 0.001, 0, 0, a)));
    // handle ring: tube loop behind the pivot
    Json loop = Json::array();
    const double lr = rl / 2;
    for (int i = 0; i <= 16; ++i) {
      const double t = 2 * M_PI * i / 16;
      loop.push_back(Json::array({-lr - 0.01 + lr * std::cos(t),
                                  s * (0.012 + lr * 0.6) + lr * 0.6 * std::sin(t), s * 0.001}));
    }
    parts.push_back(part(s < 0 ? "ring_a" : "ring_b", "tube",
                         {{"path", loop}, {"radius", 0.0035}, {"segments", 10}, {"caps", false}},
                         material(hc, 0.3, 30)));
  }
  parts.push_back(part("pivot", "cylinder", {{"radius", 0.004}, {"height", 0.006}},
                       metal(grey(0.6), 0.6), transform(0, 0, -0.003)));
  return Json{{"parts", parts}};
}

Json screens(Rng& r) {
  const double W = r.uniform(0.3, 0.48), Hs = W * r.uniform(0.58, 0.8), D = r.uniform(0.015, 0.05);
  const double lift = r.uniform(0.06, 0.12);
  const Color frame = r.bernoulli(0.6) ? grey(r.uniform(0.03, 0.15)) : grey(r.uniform(0.6, 0.85));
  Json parts = Json::array();
  parts.push_back(
      part("foot", "box",
           {{"size", Json::array({W * r.uniform(0.35, 0.55), r.uniform(0.12, 0.2), 0.012})}},
           material(frame, 0.3, 30), transform(0, 0, 0.006)));
  parts.push_back(part("neck", "box", {{"size", Json::array({0.05, 0.02, lift + Hs * 0.3})}},
                       material(frame, 0.3, 30), transform(0, 0.03, (lift + Hs * 0.3) / 2)));
  parts.push_back(part("panel", "box", {{"size", Json::array({W, D, Hs})}},
                       material(frame, 0.4, 40), transform(0, 0, lift + Hs / 2)));
  Json glass = material(grey(r.uniform(0.02, 0.08)), 0.9, 150);
  glass["tof_specularity"] = 0.3;
  if (r.bernoulli(0.3)) glass["texture"] = printedTexture(r, 256, 160, grey(0.3), 0.8);
  const double bezel = r.uniform(0.01, 0.025);
  parts.push_back(part("screen", "rect", {{"size", Json::array({W - 2 * bezel, Hs - 2 * bezel})}},
                       glass, transform(0, -D / 2 - 0.0008, lift + Hs / 2, 90, 0, 0)));
  return Json{{"parts", parts}};
}

Json mice(Rng& r) {
  const double L = r.uniform(0.09, 0.125), W = r.uniform(0.055, 0.068), H = r.uniform(0.03, 0.042);
  const Color c = r.bernoulli(0.6) ? grey(r.uniform(0.05, 0.9)) : anyColor(r, 0.3, 0.9, 0.3, 0.9);
  Json parts = Json::array();
  // Body: a flattened ellipsoid half-sunk into a base plate; only the top half shows.
  parts.push_back(part("shell", "ellipsoid",
                       {{"radii", Json::array({L / 2, W / 2, H})}, {"segments", 40}, {"rings", 20}},
                       material(c, 0.5, 60)));
  parts.push_back(
      part("base", "extrude",
           {{"outline",
             [&] {
               Json o = Json::array();
               for (int i = 0; i < 32; ++i) {
                 const double t = 2 * M_PI * i / 32;
                 o.push_back(Json::array({L / 2 * 0.98 * std::cos(t), W / 2 * 0.98 * std::sin(t)}));
               }
               return o;
             }()},
            {"height", 0.004}},
           material(grey(0.1), 0.2, 20)));
  parts.push_back(part("wheel", "cylinder",
                       {{"radius", 0.006}, {"height", 0.004}, {"segments", 16}},
                       material(grey(r.uniform(0.05, 0.5)), 0.2, 20),
                       transform(L * 0.28, 0.002, H * 0.78, 90, 0, 0)));
  // Button seam as a dark tape marker along the top.
  Json obj{{"parts", parts}};
  obj["markers"] = Json::array({{{"shape", "tape"},
                                 {"position", Json::array({L * 0.3, 0.0, H * 0.8})},
                                 {"normal", Json::array({0.5, 0.0, 0.87})},
                                 {"direction", Json::array({-0.87, 0.0, 0.5})},
                                 {"length", L * 0.25},
                                 {"width", 0.0012},
                                 {"color", cj(grey(0.02))}}});
  if (r.bernoulli(0.5)) {
    Json cable = Json::array();
    for (int i = 0; i <= 8; ++i) {
      const double t = i / 8.0;
      cable.push_back(
          Json::array({L / 2 + t * 0.08, 0.02 * std::sin(t * 3), 0.004 + 0.002 * std::sin(t * 5)}));
    }
    obj["parts"].push_back(part("cable", "tube",
                                {{"path", cable}, {"radius", 0.0018}, {"segments", 8}},
                                material(grey(r.uniform(0.05, 0.8)), 0.2, 20)));
  }
  return obj;
}

struct Generator {
  HouseholdCategory category;
  std::function<Json(Rng&)> make;
};

std::vector<Generator> generators() {
  return {
      {{"books", "Books", 11, false}, books},
      {{"bottles", "Bottles", 10, false}, bottles},
      {{"binders", "Binders", 10, false}, binders},
      {{"cans", "Cans", 10, false}, cans},
      {{"coffee_pots", "Coffee pots", 10, false}, coffeePots},
      {{"cups", "Cups", 14, false}, cups},
      {{"plates", "Plates", 10, false}, plates},
      {{"dish_liquids", "Dish liquids", 9, false}, dishLiquids},
      {{"drink_cartons", "Drink cartons", 9, false}, drinkCartons},
      {{"forks", "Forks", 9, true}, forks},
      {{"knives", "Knives", 10, true}, knives},
      {{"pens", "Pens", 11, false}, pens},
      {{"perforators", "Perforators", 4, false}, perforators},
      {{"phones", "Phones", 3, false}, phones},
      {{"scissors", "Scissors", 5, true}, scissors},
      {{"screens", "Screens", 10, false}, screens},
      {{"spoons", "Spoons", 10, true}, spoons},
      {{"mice", "Mice", 8, false}, mice},
  };
}

std::uint64_t nameHash(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

}  // namespace

std::vector<HouseholdCategory> mpiIpaCategories() {
  std::vector<HouseholdCategory> out;
  for (const auto& g : generators()) out.push_back(g.category);
  return out;
}

Json householdObject(const std::string& category, int instance, std::uint64_t seed) {
  for (const auto& g : generators()) {
    if (g.category.name != category) continue;
    if (instance < 0)
      throw InvalidArgument("householdObject: instance = " + std::to_string(instance) +
                            ": must be >= 0");
    Rng rng(deriveSeed(seed, nameHash(category) + static_cast<std::uint64_t>(instance)));
    Json obj = g.make(rng);
    char name[160];
    std::snprintf(name, sizeof name, "%s_%02d", category.c_str(), instance + 1);
    Json out{{"name", name}, {"category", category}};
    if (g.category.on_stand) out["support"] = "stand";
    for (auto it = obj.begin(); it != obj.end(); ++it) out[it.key()] = it.value();
    return out;
  }
  std::string names;
  for (const auto& g : generators()) names += (names.empty() ? "" : ", ") + g.category.name;
  throw InvalidArgument("householdObject: category = '" + category + "': not one of " + names);
}

Json mpiIpaObjectSet(int max_instances, std::uint64_t seed) {
  Json objects = Json::array();
  for (const auto& c : mpiIpaCategories()) {
    const int n = max_instances > 0 ? std::min(max_instances, c.count) : c.count;
    for (int i = 0; i < n; ++i) objects.push_back(householdObject(c.name, i, seed));
  }
  return Json{{"format", kObjectSetFormatName},
              {"version", kObjectSetFormatVersion},
              {"name", "mpi-ipa"},
              {"description",
               "Procedural household objects of the 18 classes of Table 1 (sec. 2.3), seed " +
                   std::to_string(seed)},
              {"objects", objects}};
}

}  // namespace mop::sim
