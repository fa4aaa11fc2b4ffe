// Reading a scene file's tree of surfaces, by the table of surface types (internal to the
// loader).
//
// Each surface type is one row of the table in surface_reader.cpp: its name in files, the
// Shape it reads into (for CSG, with its operation), the keys it allows besides type, material
// and transform (in the order the unknown-key message lists them), and for a leaf the function
// that reads those keys. Everything else that lists the types derives from that table: the
// lookup by name, the allowed keys, the "unknown surface type" message, the split into leaves
// (which need a material, their own or an enclosing CSG node's) and CSG nodes (which read
// `children`), and scene::shape_type_name, which is defined there for that reason. A new type
// needs a Shape alternative (scenes/scene_desc.h), a row, and its section in scenes/README.md.
#pragma once

#include "scenes/json_reader.h"
#include "scenes/scene_desc.h"

#include <map>
#include <string>

namespace scene::detail {

// Reads the surface `j` at `path` (an entry of the top-level "surfaces"), with its CSG subtree
// and transforms. `materials` maps each material's name to its index in Scene::materials.
Node read_surface(const Context& ctx, const std::map<std::string, int>& materials, const json& j,
                  const std::string& path);

} // namespace scene::detail
