// Reading checked values out of a parsed scene file (internal to the loader).
//
// Every refusal of the loader goes through Context::fail, so every message has one form:
// `<file>: <json path>: <what was expected, and what was found>` (scenes/README.md quotes
// it). The JSON path is built with join_path and index_path; values and names from the file
// are shown with show and quote, escaped and cut short so that a message stays on one line.
#pragma once

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace scene::detail {

using nlohmann::json;

enum class Sign { Any, Positive, NonNegative };

// What a number of that sign is called in messages: "a positive number", ...
const char* expectation(Sign sign);

// Cuts s to at most n bytes without splitting a UTF-8 sequence.
std::string clip(const std::string& s, std::size_t n);
// A value as JSON text (control characters escaped), short enough for a one-line message.
std::string show(const json& v);
// A name from the file, quoted and escaped.
std::string quote(const std::string& name);

// parent.key, or parent["odd key"] for keys that are not plain identifiers.
std::string join_path(const std::string& parent, const std::string& key);
// parent[i].
std::string index_path(const std::string& parent, std::size_t i);

// The file being read: raises its errors and checks single values. Numbers are stored as
// float: each must fit one, and "positive" is judged after rounding to float.
class Context {
public:
    explicit Context(std::string source) : source_(std::move(source)) {}
    // Throws SceneError("<source>: <path>: <what>"); the root is written "(top level)".
    [[noreturn]] void fail(const std::string& path, const std::string& what) const;

    float number(const json& v, const std::string& path, Sign sign) const;
    // An integer literal (no fraction, no exponent) from lo to hi.
    int integer(const json& v, const std::string& path, int lo, int hi) const;
    glm::vec3 vec3(const json& v, const std::string& path, Sign sign) const;
    // A colour: [r, g, b] or one number for grey; components >= 0.
    glm::vec3 color(const json& v, const std::string& path) const;
    // A non-zero vector, returned normalised.
    glm::vec3 direction(const json& v, const std::string& path) const;

private:
    std::string source_;
};

// One JSON object being read. keys() declares what the object may hold and refuses anything
// else at once, before a missing field is reported: a misspelt key would otherwise be ignored
// silently (optional) or reported only as missing (required). The overloads with a fallback
// read optional fields; those without one, required fields.
class ObjectReader {
public:
    // `what` names the object in messages ("a surface", "the camera").
    ObjectReader(const Context& ctx, const json& j, std::string path, std::string what);

    const std::string& path() const { return path_; }
    std::string at(const char* key) const { return join_path(path_, key); }
    const Context& ctx() const { return ctx_; }

    // Refuses the first key not in `allowed`, listing `allowed` in its order.
    void keys(const std::vector<std::string>& allowed);

    const json* find(const char* key);
    // `expected` says what the field holds, for the message when it is missing.
    const json& require(const char* key, const std::string& expected);

    float number(const char* key, Sign sign);
    float number(const char* key, Sign sign, float fallback);
    int integer(const char* key, int lo, int hi, int fallback);
    glm::vec3 vec3(const char* key, Sign sign);
    glm::vec3 vec3(const char* key, Sign sign, glm::vec3 fallback);
    glm::vec3 color(const char* key, glm::vec3 fallback);
    std::string string(const char* key);

private:
    const Context& ctx_;
    const json& j_;
    std::string path_;
    std::string what_;
};

} // namespace scene::detail
