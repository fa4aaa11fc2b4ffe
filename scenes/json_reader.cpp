#include "scenes/json_reader.h"

#include "scenes/loader.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

namespace scene::detail {

const char* expectation(Sign sign) {
    switch (sign) {
    case Sign::Positive:
        return "a positive number";
    case Sign::NonNegative:
        return "a number >= 0";
    default:
        return "a number";
    }
}

std::string clip(const std::string& s, size_t n) {
    if (s.size() <= n) return s;
    size_t cut = n - 3;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
    return s.substr(0, cut) + "...";
}

std::string show(const json& v) {
    return clip(v.dump(-1, ' ', false, json::error_handler_t::replace), 40);
}

std::string quote(const std::string& name) {
    return show(json(name));
}

std::string join_path(const std::string& parent, const std::string& key) {
    const bool plain = !key.empty() && std::all_of(key.begin(), key.end(), [](unsigned char c) {
        return std::isalnum(c) || c == '_' || c == '-';
    });
    if (!plain) return parent + "[" + quote(key) + "]";
    return parent.empty() ? key : parent + "." + key;
}

std::string index_path(const std::string& parent, size_t i) {
    return parent + "[" + std::to_string(i) + "]";
}

void Context::fail(const std::string& path, const std::string& what) const {
    throw SceneError(source_ + ": " + (path.empty() ? "(top level)" : path) + ": " + what);
}

float Context::number(const json& v, const std::string& path, Sign sign) const {
    if (!v.is_number())
        fail(path, std::string("expected ") + expectation(sign) + ", got " + show(v));
    const double d = v.get<double>();
    if (!std::isfinite(d) || std::abs(d) > double(std::numeric_limits<float>::max()))
        fail(path, "expected a finite number, got " + show(v) + " (outside float range)");
    const float f = static_cast<float>(d);
    if ((sign == Sign::Positive && !(f > 0.0f)) || (sign == Sign::NonNegative && f < 0.0f))
        fail(path, std::string("expected ") + expectation(sign) + ", got " + show(v));
    return f;
}

int Context::integer(const json& v, const std::string& path, int lo, int hi) const {
    const std::string want =
        "expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
    if (!v.is_number_integer()) fail(path, want + ", got " + show(v));
    const auto i = v.get<long long>();
    if (i < lo || i > hi) fail(path, want + ", got " + show(v));
    return static_cast<int>(i);
}

glm::vec3 Context::vec3(const json& v, const std::string& path, Sign sign) const {
    if (!v.is_array() || v.size() != 3)
        fail(path, std::string("expected an array of 3 numbers, got ") + show(v));
    return {number(v[0], index_path(path, 0), sign), number(v[1], index_path(path, 1), sign),
            number(v[2], index_path(path, 2), sign)};
}

glm::vec3 Context::color(const json& v, const std::string& path) const {
    if (v.is_number()) return glm::vec3(number(v, path, Sign::NonNegative));
    if (!v.is_array())
        fail(path, "expected a colour ([r, g, b] or one number >= 0), got " + show(v));
    return vec3(v, path, Sign::NonNegative);
}

glm::vec3 Context::direction(const json& v, const std::string& path) const {
    const glm::dvec3 d(vec3(v, path, Sign::Any)); // in double: no overflow for huge components
    const double len = glm::length(d);
    if (!(len > 1e-12)) fail(path, "expected a non-zero direction vector, got " + show(v));
    return glm::vec3(d / len);
}

ObjectReader::ObjectReader(const Context& ctx, const json& j, std::string path, std::string what)
    : ctx_(ctx), j_(j), path_(std::move(path)), what_(std::move(what)) {
    if (!j.is_object()) ctx.fail(path_, "expected " + what_ + " (a JSON object), got " + show(j));
}

void ObjectReader::keys(const std::vector<std::string>& allowed) {
    for (const auto& [key, value] : j_.items()) {
        if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
        std::string list;
        for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
        ctx_.fail(join_path(path_, key),
                  "unknown key in " + what_ + " (expected one of: " + list + ")");
    }
}

const json* ObjectReader::find(const char* key) {
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
}

const json& ObjectReader::require(const char* key, const std::string& expected) {
    const json* v = find(key);
    if (!v) {
        std::string found;
        for (const auto& [k, value] : j_.items()) found += (found.empty() ? "" : ", ") + quote(k);
        ctx_.fail(path_, "missing required field \"" + std::string(key) + "\" (" + expected + ")" +
                             (found.empty() ? "" : "; found " + clip(found, 80)));
    }
    return *v;
}

float ObjectReader::number(const char* key, Sign sign) {
    return ctx_.number(require(key, expectation(sign)), at(key), sign);
}
float ObjectReader::number(const char* key, Sign sign, float fallback) {
    const json* v = find(key);
    return v ? ctx_.number(*v, at(key), sign) : fallback;
}
int ObjectReader::integer(const char* key, int lo, int hi, int fallback) {
    const json* v = find(key);
    return v ? ctx_.integer(*v, at(key), lo, hi) : fallback;
}
glm::vec3 ObjectReader::vec3(const char* key, Sign sign) {
    return ctx_.vec3(require(key, "an array of 3 numbers"), at(key), sign);
}
glm::vec3 ObjectReader::vec3(const char* key, Sign sign, glm::vec3 fallback) {
    const json* v = find(key);
    return v ? ctx_.vec3(*v, at(key), sign) : fallback;
}
glm::vec3 ObjectReader::color(const char* key, glm::vec3 fallback) {
    const json* v = find(key);
    return v ? ctx_.color(*v, at(key)) : fallback;
}
std::string ObjectReader::string(const char* key) {
    const json& v = require(key, "a string");
    if (!v.is_string()) ctx_.fail(at(key), "expected a string, got " + show(v));
    return v.get<std::string>();
}

} // namespace scene::detail
