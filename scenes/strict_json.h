// Strict JSON parsing of a scene file's text (internal to the loader).
//
// nlohmann's own parser keeps the last of two duplicate keys silently, reports a number
// literal beyond double range (out_of_range.406) with no position, and reports other syntax
// errors in its own format. parse_strict_json builds the same DOM (comments allowed) and
// refuses a duplicate key with the JSON path of its object (`<file>: <path>: duplicate key
// "k"`), gives every syntax error as `<file>:<line>:<column>: invalid JSON: ...` at the
// character where reading stopped (a literal beyond double range: at its start), and bounds
// nesting at 256 levels.
//
// Fragile dependency: it derives from nlohmann::detail::json_sax_dom_parser, which is not
// nlohmann's public API, and reads the text of its exception messages (the part after " - ").
// It was written against nlohmann-json 3.11.2 (Debian 12). 3.12.0 gave json_sax_dom_parser a
// second template parameter (the input adapter), so it will not compile there as it stands;
// tests/scenes/ and tests/data/bad_scenes/ check its messages.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace scene::detail {

// Parses `text`; `source` names it in messages. Throws SceneError.
nlohmann::json parse_strict_json(const std::string& text, const std::string& source);

} // namespace scene::detail
