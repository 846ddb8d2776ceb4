#pragma once
//! \file inhand_presets.hpp
//! The dissertation's in-hand object sets as built-in presets, written in the object-set JSON
//! format (`mop-object-set`, docs/formats.md) so they can be dumped, edited and loaded back:
//!
//! - `boxes24` (sec. 3.2.5, 3.6.1, Fig. 31): 24 rectangular boxes; 20 with three coloured sides
//!   (+x, +y, +z; the opposite sides white) drawn so that every coloured side also occurs on other
//!   boxes while no two boxes share all sides; plus single-colour yellow, red and blue boxes and
//!   an all-white box (`box_w`).
//! - `cups-dots` (sec. 3.5.2, Fig. 41): six white mugs marked with blue and/or red dots at
//!   different places, outside and inside; pairs agree outside and differ only inside.
//! - `brown-cups` (sec. 3.2.6, 3.6.2.3-5, Fig. 35b): six identical brown plastic cups, five with a
//!   small tape marker at one place (rim; side in blue or yellow-green; inside bottom in blue or
//!   yellow-green), one unmarked (`normcup`).
//! - `teaboxes` (sec. 3.2.6, 3.6.2.2, Fig. 35a): four boxes of one brand and form with different
//!   illustrations; two of them rotated so that a different small side faces out.
//! - `office8` (sec. 3.6.2.1, Fig. 46): eight everyday objects and toys in four subgroups that
//!   share similar colours (red, yellow, blue, green).
//!
//! Sizes suit the iCub's hand (objects up to ~12 cm). Model frame as in the format: z up, the
//! object resting on z = 0.

#include <string>
#include <vector>

#include "mop/core/json.hpp"
#include "mop/sim/object_set.hpp"

namespace mop::sim {

//! Names of the built-in in-hand sets, in the order above.
std::vector<std::string> inHandPresetNames();
bool isInHandPreset(const std::string& name);
//! The object-set document of a preset; InvalidArgument listing the names for an unknown one.
Json inHandPresetJson(const std::string& name);
//! Builds a preset (objectSetFromJson of inHandPresetJson).
ObjectSet loadInHandPreset(const std::string& name);
//! A preset by name, or else a mop-object-set JSON file (loadObjectSet, spec filled in): what
//! every `--set NAME|FILE.json` option takes. InvalidArgument listing the presets when it is
//! neither; IoError naming the file for a broken file.
ObjectSet loadInHandSet(const std::string& name_or_path);

}  // namespace mop::sim
