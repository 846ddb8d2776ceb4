#include "mop/sim/inhand_presets.hpp"

#include <cmath>
#include <filesystem>
#include <map>

#include "mop/core/error.hpp"
#include "mop/core/geometry.hpp"

namespace mop::sim {

namespace {

Json rgb(double r, double g, double b) { return Json::array({r, g, b}); }

// Saturated paint colours of the box set (linear-ish RGB in [0, 1]).
const std::map<char, std::pair<std::string, Json>>& boxPalette() {
  static const std::map<char, std::pair<std::string, Json>> p = {
      {'R', {"red", rgb(0.85, 0.08, 0.08)}},    {'G', {"green", rgb(0.10, 0.65, 0.15)}},
      {'B', {"blue", rgb(0.10, 0.20, 0.85)}},   {'Y', {"yellow", rgb(0.95, 0.85, 0.10)}},
      {'O', {"orange", rgb(0.95, 0.50, 0.08)}}, {'P', {"purple", rgb(0.55, 0.15, 0.65)}},
      {'C', {"cyan", rgb(0.10, 0.75, 0.85)}},   {'W', {"white", rgb(0.92, 0.92, 0.90)}}};
  return p;
}

Json paint(char c) {
  return {{"color", boxPalette().at(c).second}, {"specular", 0.08}, {"shininess", 15}};
}

// ---- boxes24 -------------------------------------------------------------------------------

Json boxes24() {
  // Box of 6 × 4.5 × 9 cm: the three face pairs have different shapes, so a side is identified
  // by (axis, colour). Coloured sides +x, +y, +z of 20 boxes (the opposite sides white); every
  // (axis, colour) pair occurs on at least two boxes, all 20 triples differ.
  static const char* kTriples[20] = {"RGB", "GBY", "BYO", "YOP", "OPC", "PCR", "CRG",
                                     "RBO", "GYP", "BOC", "YPR", "OCG", "PRB", "CGY",
                                     "RYC", "GOR", "BPG", "YCB", "ORY", "PGO"};
  const Json size = Json::array({0.06, 0.045, 0.09});
  auto box = [&](const std::string& name, const std::string& faces6, const std::string& desc) {
    // faces6: colours of +x -x +y -y +z -z.
    Json fm = Json::object();
    const char* keys[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
    for (int f = 0; f < 6; ++f) fm[keys[f]] = paint(faces6[static_cast<std::size_t>(f)]);
    // The box rests on its -z face: centre at half height.
    return Json{
        {"name", name},
        {"description", desc},
        {"parts", Json::array({{{"name", "box"},
                                {"box", {{"size", size}}},
                                {"transform", {{"translation", Json::array({0, 0, 0.045})}}},
                                {"material", paint('W')},
                                {"face_materials", fm}}})}};
  };
  Json objects = Json::array();
  for (const char* t : kTriples) {
    const std::string faces = {t[0], 'W', t[1], 'W', t[2], 'W'};
    std::string name = "box_";
    for (int i = 0; i < 3; ++i) name += static_cast<char>(std::tolower(t[i]));
    const auto& P = boxPalette();
    objects.push_back(box(name, faces,
                          "+x " + P.at(t[0]).first + ", +y " + P.at(t[1]).first + ", +z " +
                              P.at(t[2]).first + "; -x -y -z white"));
  }
  objects.push_back(box("box_yellow", "YYYYYY", "single colour: yellow on every side"));
  objects.push_back(box("box_red", "RRRRRR", "single colour: red on every side"));
  objects.push_back(box("box_blue", "BBBBBB", "single colour: blue on every side"));
  objects.push_back(box("box_w", "WWWWWW", "all white: no side tells it apart"));
  return {{"format", kObjectSetFormatName},
          {"version", kObjectSetFormatVersion},
          {"name", "boxes24"},
          {"description",
           "24 rectangular boxes with differently coloured sides (sec. 3.2.5, Fig. 31): every "
           "coloured side also appears on other boxes, so single views are ambiguous and "
           "combinations are not; single-colour yellow, red and blue boxes and an all-white box"},
          {"objects", objects}};
}

// ---- cups ------------------------------------------------------------------------------------

// Revolved cup wall with a floor: bottom radius rb, top radius rt, height h, wall t.
Json cupProfile(double rb, double rt, double h, double t) {
  const double rbi = rb - t * 1.2, rti = rt - t;
  return Json::array({Json::array({0.0, 0.0}), Json::array({rb, 0.0}), Json::array({rt, h}),
                      Json::array({rti, h}), Json::array({rbi, t}), Json::array({0.0, t})});
}

// Point on the outer wall at azimuth az [deg] and height z of a cup (rb, rt, h).
Json wallPoint(double rb, double rt, double h, double az_deg, double z, double inset = 0.0) {
  const double r = rb + (rt - rb) * z / h - inset;
  const double a = az_deg * kPi / 180.0;
  return Json::array({r * std::cos(a), r * std::sin(a), z});
}

Json radialNormal(double az_deg, double sign) {
  const double a = az_deg * kPi / 180.0;
  return Json::array({sign * std::cos(a), sign * std::sin(a), 0.0});
}

Json dot(const Json& pos, const Json& normal, const Json& color, double radius) {
  return {{"shape", "dot"},
          {"position", pos},
          {"normal", normal},
          {"radius", radius},
          {"color", color}};
}

Json tape(const Json& pos, const Json& normal, const Json& dir, const Json& color, double length,
          double width) {
  return {{"shape", "tape"}, {"position", pos},  {"normal", normal}, {"direction", dir},
          {"color", color},  {"length", length}, {"width", width}};
}

Json cupsDots() {
  // White ceramic mug: 8 cm high, 3.6 → 4 cm radius, 4 mm wall, handle at azimuth 0° (+x).
  const double rb = 0.036, rt = 0.040, h = 0.08, t = 0.004;
  const Json white = {{"color", rgb(0.93, 0.93, 0.91)}, {"specular", 0.35}, {"shininess", 60}};
  const Json blue = rgb(0.08, 0.18, 0.85), red = rgb(0.85, 0.08, 0.08);
  const double rdot = 0.008;
  auto mug = [&](const std::string& name, const std::string& desc, const Json& markers) {
    Json handle_path = Json::array();
    for (int i = 0; i <= 8; ++i) {
      const double a = -kPi / 2 + kPi * i / 8.0;
      handle_path.push_back(
          Json::array({rt - 0.002 + 0.022 * std::cos(a), 0.0, 0.045 + 0.022 * std::sin(a)}));
    }
    return Json{
        {"name", name},
        {"category", name},
        {"description", desc},
        {"parts",
         Json::array({{{"name", "body"},
                       {"revolve", {{"profile", cupProfile(rb, rt, h, t)}, {"segments", 48}}},
                       {"material", white}},
                      {{"name", "handle"},
                       {"tube", {{"path", handle_path}, {"radius", 0.005}, {"segments", 12}}},
                       {"material", white}}})},
        {"markers", markers}};
  };
  // Outside dots on the wall at mid height; inside dots on the inner bottom or inner wall.
  const Json out_b90 = dot(wallPoint(rb, rt, h, 90, 0.04), radialNormal(90, 1), blue, rdot);
  const Json out_r90 = dot(wallPoint(rb, rt, h, 90, 0.04), radialNormal(90, 1), red, rdot);
  const Json out_r180 = dot(wallPoint(rb, rt, h, 180, 0.04), radialNormal(180, 1), red, rdot);
  const Json in_bottom_r = dot(Json::array({0.0, 0.0, t}), Json::array({0, 0, 1}), red, rdot);
  const Json in_bottom_b = dot(Json::array({0.0, 0.0, t}), Json::array({0, 0, 1}), blue, rdot);
  const Json in_wall_b = dot(wallPoint(rb, rt, h, 270, 0.05, t), radialNormal(270, -1), blue, rdot);
  Json objects = Json::array();
  objects.push_back(
      mug("cup_blue_side", "blue dot outside (side, 90° from the handle)", Json::array({out_b90})));
  objects.push_back(mug("cup_blue_side_red_inside",
                        "blue dot outside as cup_blue_side, red dot on the inside bottom",
                        Json::array({out_b90, in_bottom_r})));
  objects.push_back(
      mug("cup_red_side", "red dot outside (side, 90° from the handle)", Json::array({out_r90})));
  objects.push_back(mug("cup_red_side_blue_inside",
                        "red dot outside as cup_red_side, blue dot on the inside bottom",
                        Json::array({out_r90, in_bottom_b})));
  objects.push_back(mug("cup_blue_red_side", "blue dot outside (90°) and red dot outside (180°)",
                        Json::array({out_b90, out_r180})));
  objects.push_back(mug("cup_blue_inside", "blue dot on the inner wall only; plain white outside",
                        Json::array({in_wall_b})));
  return {{"format", kObjectSetFormatName},
          {"version", kObjectSetFormatVersion},
          {"name", "cups-dots"},
          {"description",
           "six white mugs marked with blue and/or red dots at different places outside and inside "
           "(sec. 3.5.2, Fig. 41): some can only be told apart by looking inside"},
          {"objects", objects}};
}

Json brownCups() {
  // Thin brown plastic drinking cup: 8.5 cm high, 2.6 → 3.6 cm radius, 1.5 mm wall.
  const double rb = 0.026, rt = 0.036, h = 0.085, t = 0.0015;
  const Json brown = {{"color", rgb(0.42, 0.25, 0.13)}, {"specular", 0.25}, {"shininess", 40}};
  const Json blue = rgb(0.10, 0.25, 0.90), yellow_green = rgb(0.65, 0.85, 0.10);
  auto cup = [&](const std::string& name, const std::string& desc, const Json& markers) {
    Json o = {{"name", name},
              {"category", name},
              {"description", desc},
              {"parts",
               Json::array({{{"name", "body"},
                             {"revolve", {{"profile", cupProfile(rb, rt, h, t)}, {"segments", 48}}},
                             {"material", brown}}})}};
    if (!markers.empty()) o["markers"] = markers;
    return o;
  };
  const Json tangent90 = Json::array({-1.0, 0.0, 0.0});  // horizontal tangent at azimuth 90°
  // Rim: a strip folded over the rim, outside and inside just below the edge.
  const Json rim_out = tape(wallPoint(rb, rt, h, 90, h - 0.005), radialNormal(90, 1), tangent90,
                            yellow_green, 0.02, 0.008);
  const Json rim_in = tape(wallPoint(rb, rt, h, 90, h - 0.005, t), radialNormal(90, -1), tangent90,
                           yellow_green, 0.02, 0.008);
  const Json side_blue =
      tape(wallPoint(rb, rt, h, 90, 0.04), radialNormal(90, 1), tangent90, blue, 0.02, 0.012);
  const Json side_green = tape(wallPoint(rb, rt, h, 90, 0.04), radialNormal(90, 1), tangent90,
                               yellow_green, 0.02, 0.012);
  const Json in_blue = tape(Json::array({0.0, 0.0, t}), Json::array({0, 0, 1}),
                            Json::array({1, 0, 0}), blue, 0.02, 0.012);
  const Json in_green = tape(Json::array({0.0, 0.0, t}), Json::array({0, 0, 1}),
                             Json::array({1, 0, 0}), yellow_green, 0.02, 0.012);
  Json objects = Json::array();
  objects.push_back(
      cup("normcup", "unmarked: recognisable only by rejecting the alternatives", Json::array()));
  objects.push_back(
      cup("rimcup", "yellow-green tape folded over the rim", Json::array({rim_out, rim_in})));
  objects.push_back(cup("bluecup", "blue tape on the side", Json::array({side_blue})));
  objects.push_back(cup("greencup", "yellow-green tape on the side", Json::array({side_green})));
  objects.push_back(cup("inbluecup", "blue tape on the inside bottom", Json::array({in_blue})));
  objects.push_back(
      cup("ingreencup", "yellow-green tape on the inside bottom", Json::array({in_green})));
  return {
      {"format", kObjectSetFormatName},
      {"version", kObjectSetFormatVersion},
      {"name", "brown-cups"},
      {"description",
       "six identical brown plastic cups, five with a small coloured tape marker at one place "
       "(rim; side in two colours; inside bottom in two cups), one unmarked (sec. 3.2.6, 3.6.2.3)"},
      {"objects", objects}};
}

// ---- teaboxes --------------------------------------------------------------------------------

Json teaboxes() {
  // One brand, one form: 12 × 6.5 × 7 cm (x long). Front/back (±y) carry the illustration,
  // small sides (±x) the flavour label, top the brand band.
  const Json size = Json::array({0.12, 0.065, 0.07});
  const Json brand_bg = rgb(0.93, 0.90, 0.80), brand_band = rgb(0.45, 0.10, 0.12);
  struct Flavour {
    const char* name;
    const char* label;
    Json c1, c2;        // illustration colours
    double rotate_deg;  // rotation about the vertical axis
  };
  const std::vector<Flavour> flavours = {
      {"tea_berry", "BERRY", rgb(0.60, 0.05, 0.20), rgb(0.25, 0.05, 0.35), 0.0},
      {"tea_mint", "MINT", rgb(0.15, 0.55, 0.20), rgb(0.45, 0.75, 0.35), 0.0},
      {"tea_lemon", "LEMON", rgb(0.95, 0.80, 0.15), rgb(0.35, 0.60, 0.15), 90.0},
      {"tea_orange", "ORANGE", rgb(0.95, 0.50, 0.10), rgb(0.60, 0.30, 0.10), 90.0}};
  auto face = [&](const Flavour& f, bool illustration, int seed) {
    Json layers = Json::array();
    layers.push_back(
        {{"type", "rect"}, {"rect", Json::array({0.0, 0.0, 1.0, 0.16})}, {"color", brand_band}});
    layers.push_back(
        {{"type", "rect"}, {"rect", Json::array({0.0, 0.92, 1.0, 1.0})}, {"color", brand_band}});
    if (illustration) {
      layers.push_back({{"type", "ellipse"},
                        {"center", Json::array({0.35, 0.55})},
                        {"radii", Json::array({0.16, 0.22})},
                        {"color", f.c1}});
      layers.push_back({{"type", "ellipse"},
                        {"center", Json::array({0.58, 0.62})},
                        {"radii", Json::array({0.12, 0.16})},
                        {"color", f.c2}});
      layers.push_back({{"type", "ellipse"},
                        {"center", Json::array({0.72, 0.45})},
                        {"radii", Json::array({0.08, 0.1})},
                        {"color", f.c1}});
      layers.push_back({{"type", "text_blocks"},
                        {"rect", Json::array({0.08, 0.78, 0.92, 0.9})},
                        {"color", rgb(0.2, 0.2, 0.2)},
                        {"lines", 2},
                        {"seed", seed}});
    } else {
      layers.push_back(
          {{"type", "rect"}, {"rect", Json::array({0.1, 0.3, 0.9, 0.7})}, {"color", f.c1}});
      layers.push_back({{"type", "text_blocks"},
                        {"rect", Json::array({0.15, 0.75, 0.85, 0.9})},
                        {"color", rgb(0.2, 0.2, 0.2)},
                        {"lines", 2},
                        {"seed", seed + 100}});
    }
    layers.push_back({{"type", "text"},
                      {"text", f.label},
                      {"position", Json::array({0.1, 0.12})},
                      {"height", 0.08},
                      {"color", rgb(0.95, 0.92, 0.85)},
                      {"thickness", 2}});
    layers.push_back({{"type", "noise"}, {"amplitude", 0.05}, {"scale", 0.05}, {"seed", seed + 7}});
    return Json{{"color", rgb(1, 1, 1)},
                {"specular", 0.05},
                {"shininess", 10},
                {"texture",
                 {{"width", 256}, {"height", 256}, {"background", brand_bg}, {"layers", layers}}}};
  };
  Json top_layers = Json::array({{{"type", "stripes"},
                                  {"colors", Json::array({brand_bg, brand_band})},
                                  {"count", 8},
                                  {"angle_deg", 90}}});
  const Json top = {
      {"color", rgb(1, 1, 1)},
      {"specular", 0.05},
      {"texture",
       {{"width", 128}, {"height", 128}, {"background", brand_bg}, {"layers", top_layers}}}};
  Json objects = Json::array();
  int seed = 1;
  for (const Flavour& f : flavours) {
    Json fm = {{"+y", face(f, true, seed)},
               {"-y", face(f, true, seed + 1)},
               {"+x", face(f, false, seed + 2)},
               {"-x", face(f, false, seed + 3)},
               {"+z", top},
               {"-z", top}};
    seed += 10;
    objects.push_back(
        {{"name", f.name},
         {"description",
          f.rotate_deg != 0
              ? std::string("rotated 90° about the vertical axis: a small side faces where "
                            "the others show their front")
              : std::string("front and back show the illustration")},
         {"parts", Json::array({{{"name", "box"},
                                 {"box", {{"size", size}}},
                                 {"transform",
                                  {{"translation", Json::array({0, 0, 0.035})},
                                   {"rotation_deg", Json::array({0, 0, f.rotate_deg})}}},
                                 {"material", top},
                                 {"face_materials", fm}}})}});
  }
  return {{"format", kObjectSetFormatName},
          {"version", kObjectSetFormatVersion},
          {"name", "teaboxes"},
          {"description",
           "four tea boxes of one brand and form with different illustrations; two rotated so that "
           "a different small side faces out (sec. 3.2.6, Fig. 35a)"},
          {"objects", objects}};
}

// ---- office8 ---------------------------------------------------------------------------------

// The office8 set (sec. 3.6.2.1, Fig. 46), one colour subgroup per function.
struct Office8 {
  const Json red = rgb(0.80, 0.10, 0.08), red2 = rgb(0.75, 0.12, 0.15);
  const Json yellow = rgb(0.95, 0.82, 0.12), yellow2 = rgb(0.92, 0.78, 0.20);
  const Json blue = rgb(0.12, 0.25, 0.80), blue2 = rgb(0.15, 0.30, 0.70);
  const Json green = rgb(0.15, 0.60, 0.20), green2 = rgb(0.25, 0.55, 0.15);
  const Json black = rgb(0.08, 0.08, 0.08), white = rgb(0.9, 0.9, 0.9),
             orange = rgb(0.95, 0.5, 0.08);
  static Json mat(const Json& c, double spec = 0.15, double shin = 25) {
    return Json{{"color", c}, {"specular", spec}, {"shininess", shin}};
  }
  static Json tr(double x, double y, double z, double rx = 0, double ry = 0, double rz = 0) {
    return Json{{"translation", Json::array({x, y, z})},
                {"rotation_deg", Json::array({rx, ry, rz})}};
  }
  static Json obj(const std::string& name, const std::string& group, const Json& parts) {
    return Json{{"name", name}, {"description", "colour subgroup: " + group}, {"parts", parts}};
  }
  // Red group: a ball and a toy car.
  void redGroup(Json& objects) const {
    objects.push_back(
        obj("red_ball", "red",
            Json::array({{{"name", "ball"},
                          {"ellipsoid", {{"radii", Json::array({0.035, 0.035, 0.035})}}},
                          {"transform", tr(0, 0, 0.035)},
                          {"material", mat(red, 0.4, 60)}}})));
    {
      Json parts = Json::array({{{"name", "body"},
                                 {"box", {{"size", Json::array({0.10, 0.045, 0.03})}}},
                                 {"transform", tr(0, 0, 0.027)},
                                 {"material", mat(red2, 0.5, 80)}},
                                {{"name", "cabin"},
                                 {"box", {{"size", Json::array({0.05, 0.04, 0.025})}}},
                                 {"transform", tr(-0.005, 0, 0.054)},
                                 {"material", mat(red2, 0.5, 80)}}});
      for (int i = 0; i < 4; ++i) {
        const double x = i < 2 ? 0.032 : -0.032, y = (i % 2) ? 0.024 : -0.03;
        parts.push_back({{"name", "wheel" + std::to_string(i)},
                         {"cylinder", {{"radius", 0.012}, {"height", 0.006}, {"segments", 20}}},
                         {"transform", tr(x, y, 0.012, -90, 0, 0)},
                         {"material", mat(black, 0.1, 10)}});
      }
      objects.push_back(obj("toy_car", "red", parts));
    }
  }
  // Yellow group: a rubber duck and a banana.
  void yellowGroup(Json& objects) const {
    objects.push_back(
        obj("duck", "yellow",
            Json::array({{{"name", "body"},
                          {"ellipsoid", {{"radii", Json::array({0.045, 0.032, 0.028})}}},
                          {"transform", tr(0, 0, 0.028)},
                          {"material", mat(yellow, 0.3, 40)}},
                         {{"name", "head"},
                          {"ellipsoid", {{"radii", Json::array({0.02, 0.02, 0.02})}}},
                          {"transform", tr(0.025, 0, 0.068)},
                          {"material", mat(yellow, 0.3, 40)}},
                         {{"name", "beak"},
                          {"ellipsoid", {{"radii", Json::array({0.012, 0.008, 0.004})}}},
                          {"transform", tr(0.046, 0, 0.066)},
                          {"material", mat(orange)}}})));
    {
      Json path = Json::array();
      for (int i = 0; i <= 10; ++i) {
        const double a = -0.6 + 1.2 * i / 10.0;
        path.push_back(Json::array({0.09 * std::sin(a), 0.0, 0.017 + 0.09 * (1 - std::cos(a))}));
      }
      objects.push_back(
          obj("banana", "yellow",
              Json::array({{{"name", "fruit"},
                            {"tube", {{"path", path}, {"radius", 0.017}, {"segments", 12}}},
                            {"material", mat(yellow2, 0.1, 15)}},
                           {{"name", "stem"},
                            {"cylinder", {{"radius", 0.005}, {"height", 0.015}}},
                            {"transform", tr(0.06, 0, 0.035, 0, 60, 0)},
                            {"material", mat(rgb(0.35, 0.25, 0.1))}}})));
    }
  }
  // Blue group: a mug and a stapler.
  void blueGroup(Json& objects) const {
    {
      Json profile = cupProfile(0.035, 0.038, 0.09, 0.004);
      Json handle = Json::array();
      for (int i = 0; i <= 8; ++i) {
        const double a = -kPi / 2 + kPi * i / 8.0;
        handle.push_back(
            Json::array({0.036 + 0.022 * std::cos(a), 0.0, 0.045 + 0.022 * std::sin(a)}));
      }
      objects.push_back(obj("blue_mug", "blue",
                            Json::array({{{"name", "body"},
                                          {"revolve", {{"profile", profile}}},
                                          {"material", mat(blue, 0.4, 60)}},
                                         {{"name", "handle"},
                                          {"tube", {{"path", handle}, {"radius", 0.005}}},
                                          {"material", mat(blue, 0.4, 60)}}})));
    }
    objects.push_back(obj("stapler", "blue",
                          Json::array({{{"name", "base"},
                                        {"box", {{"size", Json::array({0.12, 0.035, 0.012})}}},
                                        {"transform", tr(0, 0, 0.006)},
                                        {"material", mat(black, 0.2, 20)}},
                                       {{"name", "arm"},
                                        {"box", {{"size", Json::array({0.115, 0.032, 0.02})}}},
                                        {"transform", tr(0.002, 0, 0.026, 0, -3, 0)},
                                        {"material", mat(blue2, 0.5, 60)}}})));
  }
  // Green group: a bottle and a toy frog.
  void greenGroup(Json& objects) const {
    objects.push_back(obj(
        "green_bottle", "green",
        Json::array({{{"name", "bottle"},
                      {"revolve",
                       {{"profile",
                         Json::array({Json::array({0.0, 0.0}), Json::array({0.03, 0.0}),
                                      Json::array({0.03, 0.08}), Json::array({0.012, 0.1}),
                                      Json::array({0.012, 0.115}), Json::array({0.0, 0.115})})}}},
                      {"material", mat(green, 0.6, 90)}},
                     {{"name", "cap"},
                      {"cylinder", {{"radius", 0.013}, {"height", 0.012}}},
                      {"transform", tr(0, 0, 0.113)},
                      {"material", mat(white)}}})));
    objects.push_back(
        obj("frog", "green",
            Json::array({{{"name", "body"},
                          {"ellipsoid", {{"radii", Json::array({0.04, 0.035, 0.025})}}},
                          {"transform", tr(0, 0, 0.025)},
                          {"material", mat(green2, 0.3, 30)}},
                         {{"name", "eye_l"},
                          {"ellipsoid", {{"radii", Json::array({0.01, 0.01, 0.01})}}},
                          {"transform", tr(0.025, 0.015, 0.047)},
                          {"material", mat(white)}},
                         {{"name", "eye_r"},
                          {"ellipsoid", {{"radii", Json::array({0.01, 0.01, 0.01})}}},
                          {"transform", tr(0.025, -0.015, 0.047)},
                          {"material", mat(white)}}})));
  }
};

Json office8() {
  const Office8 set;
  Json objects = Json::array();
  set.redGroup(objects);
  set.yellowGroup(objects);
  set.blueGroup(objects);
  set.greenGroup(objects);
  return {{"format", kObjectSetFormatName},
          {"version", kObjectSetFormatVersion},
          {"name", "office8"},
          {"description",
           "eight everyday objects and toys in four subgroups sharing similar colours: red (ball, "
           "toy car), yellow (rubber duck, banana), blue (mug, stapler), green (bottle, frog) "
           "(sec. 3.6.2.1, Fig. 46)"},
          {"objects", objects}};
}

}  // namespace

std::vector<std::string> inHandPresetNames() {
  return {"boxes24", "cups-dots", "brown-cups", "teaboxes", "office8"};
}

bool isInHandPreset(const std::string& name) {
  for (const auto& n : inHandPresetNames())
    if (n == name) return true;
  return false;
}

Json inHandPresetJson(const std::string& name) {
  if (name == "boxes24") return boxes24();
  if (name == "cups-dots") return cupsDots();
  if (name == "brown-cups") return brownCups();
  if (name == "teaboxes") return teaboxes();
  if (name == "office8") return office8();
  std::string names;
  for (const auto& n : inHandPresetNames()) names += (names.empty() ? "" : ", ") + n;
  throw InvalidArgument("in-hand object set '" + name + "' unknown (built-in: " + names + ")");
}

ObjectSet loadInHandPreset(const std::string& name) {
  return objectSetFromJson(inHandPresetJson(name), "preset " + name);
}

ObjectSet loadInHandSet(const std::string& name_or_path) {
  if (isInHandPreset(name_or_path)) return loadInHandPreset(name_or_path);
  if (std::filesystem::exists(name_or_path)) {
    ObjectSet s = loadObjectSet(name_or_path);  // IoError naming the file
    if (s.spec.is_null()) s.spec = readJsonFile(name_or_path);
    return s;
  }
  std::string names;
  for (const auto& n : inHandPresetNames()) names += (names.empty() ? "" : ", ") + n;
  throw InvalidArgument("object set '" + name_or_path + "': neither a built-in set (" + names +
                        ") nor an existing mop-object-set JSON file");
}

}  // namespace mop::sim
