#include "scenes/loader.h"

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace scene {
namespace {

using nlohmann::json;

// Limits on sizes that a file may ask for; far beyond any research render, small enough that
// buffers for them can be allocated (hardening checks memory in detail later).
constexpr int kMaxImageSide = 32768;
constexpr int kMaxSpp = 1 << 16;

enum class Sign { Any, Positive, NonNegative };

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

// Cuts s to at most n bytes without splitting a UTF-8 sequence.
std::string clip(const std::string& s, size_t n) {
    if (s.size() <= n) return s;
    size_t cut = n - 3;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
    return s.substr(0, cut) + "...";
}

// A value as JSON text (control characters escaped), short enough for a one-line message.
std::string show(const json& v) {
    return clip(v.dump(-1, ' ', false, json::error_handler_t::replace), 40);
}

// A name from the file, quoted and escaped.
std::string quote(const std::string& name) {
    return show(json(name));
}

// parent.key, or parent["odd key"] for keys that are not plain identifiers.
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

class Context {
public:
    explicit Context(std::string source) : source_(std::move(source)) {}
    [[noreturn]] void fail(const std::string& path, const std::string& what) const {
        throw SceneError(source_ + ": " + (path.empty() ? "(top level)" : path) + ": " + what);
    }

    float number(const json& v, const std::string& path, Sign sign) const {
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

    int integer(const json& v, const std::string& path, int lo, int hi) const {
        const std::string want =
            "expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
        if (!v.is_number_integer()) fail(path, want + ", got " + show(v));
        const auto i = v.get<long long>();
        if (i < lo || i > hi) fail(path, want + ", got " + show(v));
        return static_cast<int>(i);
    }

    glm::vec3 vec3(const json& v, const std::string& path, Sign sign) const {
        if (!v.is_array() || v.size() != 3)
            fail(path, std::string("expected an array of 3 numbers, got ") + show(v));
        return {number(v[0], index_path(path, 0), sign), number(v[1], index_path(path, 1), sign),
                number(v[2], index_path(path, 2), sign)};
    }

    // A colour: [r, g, b] or one number for grey; components >= 0.
    glm::vec3 color(const json& v, const std::string& path) const {
        if (v.is_number()) return glm::vec3(number(v, path, Sign::NonNegative));
        if (!v.is_array())
            fail(path, "expected a colour ([r, g, b] or one number >= 0), got " + show(v));
        return vec3(v, path, Sign::NonNegative);
    }

    glm::vec3 direction(const json& v, const std::string& path) const {
        const glm::dvec3 d(vec3(v, path, Sign::Any)); // in double: no overflow for huge components
        const double len = glm::length(d);
        if (!(len > 1e-12)) fail(path, "expected a non-zero direction vector, got " + show(v));
        return glm::vec3(d / len);
    }

private:
    std::string source_;
};

// One JSON object being read. keys() declares what the object may hold and refuses anything
// else at once, before a missing field is reported: a misspelt key would otherwise be ignored
// silently (optional) or reported only as missing (required).
class ObjectReader {
public:
    ObjectReader(const Context& ctx, const json& j, std::string path, std::string what)
        : ctx_(ctx), j_(j), path_(std::move(path)), what_(std::move(what)) {
        if (!j.is_object())
            ctx.fail(path_, "expected " + what_ + " (a JSON object), got " + show(j));
    }

    const std::string& path() const { return path_; }
    std::string at(const char* key) const { return join_path(path_, key); }
    const Context& ctx() const { return ctx_; }

    void keys(const std::vector<std::string>& allowed) {
        for (const auto& [key, value] : j_.items()) {
            if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
            std::string list;
            for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
            ctx_.fail(join_path(path_, key),
                      "unknown key in " + what_ + " (expected one of: " + list + ")");
        }
    }

    const json* find(const char* key) {
        const auto it = j_.find(key);
        return it == j_.end() ? nullptr : &*it;
    }
    const json& require(const char* key, const std::string& expected) {
        const json* v = find(key);
        if (!v) {
            std::string found;
            for (const auto& [k, value] : j_.items())
                found += (found.empty() ? "" : ", ") + quote(k);
            ctx_.fail(path_, "missing required field \"" + std::string(key) + "\" (" + expected +
                                 ")" + (found.empty() ? "" : "; found " + clip(found, 80)));
        }
        return *v;
    }

    float number(const char* key, Sign sign) {
        return ctx_.number(require(key, expectation(sign)), at(key), sign);
    }
    float number(const char* key, Sign sign, float fallback) {
        const json* v = find(key);
        return v ? ctx_.number(*v, at(key), sign) : fallback;
    }
    int integer(const char* key, int lo, int hi, int fallback) {
        const json* v = find(key);
        return v ? ctx_.integer(*v, at(key), lo, hi) : fallback;
    }
    glm::vec3 vec3(const char* key, Sign sign) {
        return ctx_.vec3(require(key, "an array of 3 numbers"), at(key), sign);
    }
    glm::vec3 vec3(const char* key, Sign sign, glm::vec3 fallback) {
        const json* v = find(key);
        return v ? ctx_.vec3(*v, at(key), sign) : fallback;
    }
    glm::vec3 color(const char* key, glm::vec3 fallback) {
        const json* v = find(key);
        return v ? ctx_.color(*v, at(key)) : fallback;
    }
    std::string string(const char* key) {
        const json& v = require(key, "a string");
        if (!v.is_string()) ctx_.fail(at(key), "expected a string, got " + show(v));
        return v.get<std::string>();
    }

private:
    const Context& ctx_;
    const json& j_;
    std::string path_;
    std::string what_;
};

Camera read_camera(ObjectReader r) {
    r.keys({"lookfrom", "lookat", "vup", "vfov"});
    Camera c;
    c.lookfrom = r.vec3("lookfrom", Sign::Any);
    c.lookat = r.vec3("lookat", Sign::Any);
    c.vup = r.vec3("vup", Sign::Any, c.vup);
    c.vfov_deg = r.number("vfov", Sign::Positive);
    if (!(c.vfov_deg < 180.0f))
        r.ctx().fail(r.at("vfov"),
                     "expected a field of view below 180 degrees, got " + show(*r.find("vfov")));
    const glm::vec3 view = c.lookat - c.lookfrom;
    if (!std::isfinite(glm::length(view)))
        r.ctx().fail(r.at("lookat"),
                     "expected lookat - lookfrom to fit a float (the points are too far apart)");
    if (!(glm::length(view) > 1e-6f))
        r.ctx().fail(r.at("lookat"), "expected a point different from lookfrom");
    if (!(glm::length(c.vup) > 1e-12f)) r.ctx().fail(r.at("vup"), "expected a non-zero vector");
    const float sine = glm::length(glm::cross(glm::normalize(view), glm::normalize(c.vup)));
    if (!(sine > 1e-4f))
        r.ctx().fail(r.at("vup"), "expected a vector not parallel to the view direction "
                                  "(lookat - lookfrom)");
    return c;
}

ImageSettings read_image(ObjectReader r) {
    r.keys({"width", "height", "spp", "seed"});
    ImageSettings s;
    s.width = r.ctx().integer(r.require("width", "an integer"), r.at("width"), 1, kMaxImageSide);
    s.height = r.ctx().integer(r.require("height", "an integer"), r.at("height"), 1, kMaxImageSide);
    if (const json* v = r.find("spp")) s.spp = r.ctx().integer(*v, r.at("spp"), 1, kMaxSpp);
    if (const json* v = r.find("seed")) {
        if (!v->is_number_unsigned() || v->get<std::uint64_t>() > 0xffffffffull)
            r.ctx().fail(r.at("seed"), "expected an integer from 0 to 4294967295, got " + show(*v));
        s.seed = static_cast<std::uint32_t>(v->get<std::uint64_t>());
    }
    return s;
}

Background read_background(ObjectReader r) {
    const std::string type = r.string("type");
    Background b;
    if (type == "sky") {
        r.keys({"type", "horizon", "zenith"});
        SkyBackground sky;
        sky.horizon = r.color("horizon", sky.horizon);
        sky.zenith = r.color("zenith", sky.zenith);
        b = sky;
    } else if (type == "constant") {
        r.keys({"type", "color"});
        ConstantBackground c;
        c.color = r.ctx().color(r.require("color", "a colour"), r.at("color"));
        b = c;
    } else {
        r.ctx().fail(r.at("type"), "expected \"sky\" or \"constant\", got " + quote(type));
    }
    return b;
}

DirectionalLight read_light(ObjectReader r) {
    r.keys({"type", "direction", "color", "intensity"});
    const std::string type = r.string("type");
    if (type != "directional")
        r.ctx().fail(r.at("type"), "expected \"directional\", got " + quote(type));
    DirectionalLight l;
    l.direction =
        r.ctx().direction(r.require("direction", "an array of 3 numbers"), r.at("direction"));
    l.color = r.color("color", l.color);
    l.intensity = r.number("intensity", Sign::NonNegative, l.intensity);
    return l;
}

// The depth-march settings of a "3d" cloud material.
CloudMarch read_cloud_march(ObjectReader& r, bool marched) {
    CloudMarch m;
    m.marched = marched;
    if (!marched) return m;
    m.depth = r.number("depth", Sign::Positive, m.depth);
    m.steps = r.integer("steps", 1, 4096, m.steps);
    m.cutoff = r.number("cutoff", Sign::NonNegative, m.cutoff);
    if (m.cutoff > 1.0f)
        r.ctx().fail(r.at("cutoff"), "expected a number from 0 to 1 (a texture value), got " +
                                         show(*r.find("cutoff")));
    return m;
}

Material read_material(ObjectReader r, const std::string& name) {
    const std::string type = r.string("type");
    Material m{name, FlatMaterial{}};
    if (type == "flat") {
        r.keys({"type", "color"});
        FlatMaterial f;
        f.color = r.ctx().color(r.require("color", "a colour"), r.at("color"));
        m.model = f;
    } else if (type == "normals") {
        r.keys({"type"});
        m.model = NormalsMaterial{};
    } else if (type == "diffuse") {
        r.keys({"type", "ka", "kd", "ks", "la", "shininess"});
        DiffuseMaterial d;
        d.ka = r.color("ka", d.ka);
        d.kd = r.color("kd", d.kd);
        d.ks = r.color("ks", d.ks);
        d.la = r.number("la", Sign::NonNegative, d.la);
        d.shininess = r.number("shininess", Sign::Positive, d.shininess);
        m.model = d;
    } else if (type == "perlin_cloud_2d" || type == "perlin_cloud_3d") {
        const bool marched = type == "perlin_cloud_3d";
        std::vector<std::string> keys = {"type", "color", "scale", "octaves"};
        if (marched) keys.insert(keys.end(), {"depth", "steps", "cutoff"});
        r.keys(keys);
        PerlinCloud c;
        c.color = r.color("color", c.color);
        c.scale = r.number("scale", Sign::Positive, c.scale);
        c.octaves = r.integer("octaves", 1, 12, c.octaves);
        c.march = read_cloud_march(r, marched);
        m.model = c;
    } else if (type == "gardner_cloud_2d" || type == "gardner_cloud_3d") {
        const bool marched = type == "gardner_cloud_3d";
        std::vector<std::string> keys = {"type", "color", "scale", "terms", "fx", "fy", "c", "t0"};
        if (marched) keys.insert(keys.end(), {"depth", "steps", "cutoff"});
        r.keys(keys);
        GardnerCloud g;
        g.color = r.color("color", g.color);
        g.scale = r.number("scale", Sign::Positive, g.scale);
        g.terms = r.integer("terms", 4, 7, g.terms);
        g.fx = r.number("fx", Sign::Positive, g.fx);
        g.fy = r.number("fy", Sign::Positive, g.fy);
        g.c = r.number("c", Sign::Positive, g.c);
        g.t0 = r.number("t0", Sign::NonNegative, g.t0);
        g.march = read_cloud_march(r, marched);
        m.model = g;
    } else {
        r.ctx().fail(r.at("type"),
                     "expected \"flat\", \"normals\", \"diffuse\", \"perlin_cloud_2d\", "
                     "\"perlin_cloud_3d\", \"gardner_cloud_2d\" or \"gardner_cloud_3d\", got " +
                         quote(type));
    }
    return m;
}

Transform read_transform(ObjectReader r) {
    r.keys({"translate", "rotate", "scale"});
    Transform t;
    t.translate = r.vec3("translate", Sign::Any, t.translate);
    t.rotate_deg = r.vec3("rotate", Sign::Any, t.rotate_deg);
    t.scale = r.number("scale", Sign::Positive, t.scale);
    return t;
}

class NodeReader {
public:
    NodeReader(const Context& ctx, const std::map<std::string, int>& materials)
        : ctx_(ctx), materials_(materials) {}

    // `inherited`: whether an enclosing CSG node names a material for this subtree.
    Node read(const json& j, const std::string& path, bool inherited, int depth) {
        if (depth > kMaxDepth)
            ctx_.fail(path, "CSG nesting deeper than " + std::to_string(kMaxDepth) + " levels");
        ObjectReader r(ctx_, j, path, "a surface");
        const std::string type = r.string("type");
        const auto fields = kFields.find(type);
        if (fields == kFields.end())
            ctx_.fail(r.at("type"), "unknown surface type " + quote(type) +
                                        " (expected sphere, box, triangular_prism, "
                                        "capped_cylinder, pyramid, infinite_cylinder, plane, "
                                        "perturbed_sphere, perlin_sphere, mandelbulb, "
                                        "union, intersection, difference, smooth_union, "
                                        "smooth_intersection or smooth_difference)");
        std::vector<std::string> allowed = {"type", "material", "transform"};
        allowed.insert(allowed.end(), fields->second.begin(), fields->second.end());
        r.keys(allowed);
        Node n;
        n.path = path;
        if (const json* m = r.find("material")) {
            if (!m->is_string())
                ctx_.fail(r.at("material"), "expected a material name, got " + show(*m));
            const auto it = materials_.find(m->get<std::string>());
            if (it == materials_.end())
                ctx_.fail(r.at("material"), "unknown material " + quote(m->get<std::string>()) +
                                                " (not defined under \"materials\")");
            n.material = it->second;
        }
        if (const json* t = r.find("transform"))
            n.transform = read_transform(ObjectReader(ctx_, *t, r.at("transform"), "a transform"));
        n.shape = read_shape(r, type, inherited || n.material.has_value(), depth);
        if (!std::holds_alternative<Csg>(n.shape) && !n.material && !inherited)
            ctx_.fail(path, "no material: give \"material\" here or on an enclosing CSG node");
        return n;
    }

private:
    static constexpr int kMaxDepth = 64;
    // The fields of each surface type besides type, material and transform.
    inline static const std::map<std::string, std::vector<std::string>> kFields = {
        {"sphere", {"radius"}},
        {"box", {"half_extents"}},
        {"triangular_prism", {"height", "length"}},
        {"capped_cylinder", {"radius", "height"}},
        {"pyramid", {"base", "height"}},
        {"infinite_cylinder", {"radius"}},
        {"plane", {"normal", "offset"}},
        {"perturbed_sphere", {"radius", "amplitude", "frequency", "phase"}},
        {"perlin_sphere", {"radius", "amplitude", "frequency", "octaves"}},
        {"mandelbulb", {"power", "iterations", "bailout"}},
        {"union", {"children"}},
        {"intersection", {"children"}},
        {"difference", {"children"}},
        {"smooth_union", {"k", "children"}},
        {"smooth_intersection", {"k", "children"}},
        {"smooth_difference", {"k", "children"}},
    };

    Shape read_shape(ObjectReader& r, const std::string& type, bool has_material, int depth) {
        if (type == "sphere") return Sphere{r.number("radius", Sign::Positive)};
        if (type == "box") return Box{r.vec3("half_extents", Sign::Positive)};
        if (type == "triangular_prism")
            return TriangularPrism{r.number("height", Sign::Positive),
                                   r.number("length", Sign::Positive)};
        if (type == "capped_cylinder")
            return CappedCylinder{r.number("radius", Sign::Positive),
                                  r.number("height", Sign::Positive)};
        if (type == "pyramid") {
            Pyramid p;
            p.base = r.number("base", Sign::Positive, p.base);
            p.height = r.number("height", Sign::Positive);
            return p;
        }
        if (type == "infinite_cylinder")
            return InfiniteCylinder{r.number("radius", Sign::Positive)};
        if (type == "plane") {
            Plane p;
            if (const json* v = r.find("normal")) p.normal = ctx_.direction(*v, r.at("normal"));
            p.offset = r.number("offset", Sign::Any, p.offset);
            return p;
        }
        if (type == "perturbed_sphere") {
            PerturbedSphere p;
            p.radius = r.number("radius", Sign::Positive);
            p.amplitude = r.number("amplitude", Sign::Any, p.amplitude);
            p.frequency = r.number("frequency", Sign::Positive, p.frequency);
            p.phase = r.number("phase", Sign::Any, p.phase);
            return p;
        }
        if (type == "perlin_sphere") {
            PerlinSphere p;
            p.radius = r.number("radius", Sign::Positive);
            p.amplitude = r.number("amplitude", Sign::Any, p.amplitude);
            p.frequency = r.number("frequency", Sign::Positive, p.frequency);
            p.octaves = r.integer("octaves", 1, 12, p.octaves);
            return p;
        }
        if (type == "mandelbulb") {
            Mandelbulb m;
            m.power = r.number("power", Sign::Positive, m.power);
            if (m.power < 2.0f || m.power > 16.0f)
                ctx_.fail(r.at("power"),
                          "expected a power from 2 to 16, got " + show(*r.find("power")));
            m.iterations = r.integer("iterations", 1, 64, m.iterations);
            m.bailout = r.number("bailout", Sign::Positive, m.bailout);
            if (m.bailout < 1.5f)
                ctx_.fail(r.at("bailout"), "expected a bailout radius of at least 1.5, got " +
                                               show(*r.find("bailout")));
            return m;
        }
        static const std::map<std::string, std::pair<CsgOp, bool>> csg_ops = {
            {"union", {CsgOp::Union, false}},
            {"intersection", {CsgOp::Intersection, false}},
            {"difference", {CsgOp::Difference, false}},
            {"smooth_union", {CsgOp::Union, true}},
            {"smooth_intersection", {CsgOp::Intersection, true}},
            {"smooth_difference", {CsgOp::Difference, true}},
        };
        const auto op = csg_ops.find(type); // read() checked the type
        Csg c;
        c.op = op->second.first;
        c.smooth = op->second.second;
        if (c.smooth) c.k = r.number("k", Sign::NonNegative);
        const json& kids = r.require("children", "a non-empty array of surfaces");
        if (!kids.is_array() || kids.empty())
            ctx_.fail(r.at("children"),
                      "expected a non-empty array of surfaces, got " + show(kids));
        for (size_t i = 0; i < kids.size(); ++i)
            c.children.push_back(
                read(kids[i], index_path(r.at("children"), i), has_material, depth + 1));
        return c;
    }

    const Context& ctx_;
    const std::map<std::string, int>& materials_;
};

// "line:column" of byte `pos` (0-based) of text.
std::string line_column(const std::string& text, size_t pos) {
    pos = std::min(pos, text.size());
    const auto line = 1 + std::count(text.begin(), text.begin() + std::ptrdiff_t(pos), '\n');
    const auto bol = pos == 0 ? std::string::npos : text.rfind('\n', pos - 1);
    const auto col = pos - (bol == std::string::npos ? 0 : bol + 1) + 1;
    return std::to_string(line) + ":" + std::to_string(col);
}

// Builds the DOM like nlohmann's own SAX parser, and adds what it lacks: duplicate keys are
// refused (with the JSON path of the object), and every parse error - a number overflowing a
// double included, which nlohmann reports without a position - names the line and column of
// the character where reading stopped.
class StrictDomParser : public nlohmann::detail::json_sax_dom_parser<json> {
    using Base = nlohmann::detail::json_sax_dom_parser<json>;

public:
    StrictDomParser(json& root, const std::string& text, const std::string& source)
        : Base(root, true), text_(text), source_(source) {}

    bool start_object(std::size_t n) {
        open(false);
        return Base::start_object(n);
    }
    bool end_object() {
        frames_.pop_back();
        return Base::end_object();
    }
    bool start_array(std::size_t n) {
        open(true);
        return Base::start_array(n);
    }
    bool end_array() {
        frames_.pop_back();
        return Base::end_array();
    }
    bool key(std::string& k) {
        Frame& f = frames_.back();
        if (!f.keys.insert(k).second)
            throw SceneError(source_ + ": " + join_path(path(), k) + ": duplicate key " + quote(k));
        f.key = k;
        return Base::key(k);
    }
    bool null() { return element(), Base::null(); }
    bool boolean(bool v) { return element(), Base::boolean(v); }
    bool number_integer(json::number_integer_t v) { return element(), Base::number_integer(v); }
    bool number_unsigned(json::number_unsigned_t v) { return element(), Base::number_unsigned(v); }
    bool number_float(json::number_float_t v, const std::string& s) {
        return element(), Base::number_float(v, s);
    }
    bool string(std::string& v) { return element(), Base::string(v); }

    template <class Exception>
    bool parse_error(std::size_t position, const std::string& token, const Exception& e) {
        std::string what = e.what();
        size_t at = position > 0 ? position - 1 : 0; // the last character read
        if (e.id == 406) { // out_of_range.406: a number literal beyond double; point at its start
            what = "expected a finite number, got " + clip(token, 40) + " (outside double range)";
            at = position >= token.size() ? position - token.size() : 0;
        } else if (const auto dash = what.find(" - "); dash != std::string::npos)
            what = "invalid JSON: " + clip(what.substr(dash + 3), 160);
        throw SceneError(source_ + ":" + line_column(text_, at) + ": " + what);
    }

private:
    // One open container. The path is rebuilt only for a message, so deep nesting costs
    // memory linear in the depth.
    struct Frame {
        bool array = false;
        size_t next = 0; // arrays: index of the next element
        std::string key; // objects: the key being read
        std::set<std::string> keys;
    };
    static constexpr size_t kMaxNesting = 256; // far beyond any scene; keeps parsing bounded

    // Path of the innermost open container.
    std::string path() const {
        std::string p;
        for (size_t i = 1; i < frames_.size(); ++i) {
            const Frame& parent = frames_[i - 1];
            p = parent.array ? index_path(p, parent.next - 1) : join_path(p, parent.key);
        }
        return p;
    }
    // An element starts inside the innermost container.
    void element() {
        if (!frames_.empty() && frames_.back().array) ++frames_.back().next;
    }
    void open(bool array) {
        element();
        if (frames_.size() >= kMaxNesting)
            throw SceneError(
                source_ + ": " + (frames_.empty() ? std::string("(top level)") : clip(path(), 60)) +
                ": JSON nested deeper than " + std::to_string(kMaxNesting) + " levels");
        Frame f;
        f.array = array;
        frames_.push_back(std::move(f));
    }

    const std::string& text_;
    const std::string& source_;
    std::vector<Frame> frames_;
};

} // namespace

Scene parse_scene(const std::string& text, const std::string& source) {
    json root;
    StrictDomParser sax(root, text, source);
    json::sax_parse(text, &sax, json::input_format_t::json, /*strict=*/true,
                    /*ignore_comments=*/true);

    const Context ctx(source);
    ObjectReader top(ctx, root, "", "a scene");
    top.keys(
        {"camera", "image", "background", "ambient", "noise", "lights", "materials", "surfaces"});
    Scene s;
    s.source = source;
    s.camera =
        read_camera(ObjectReader(ctx, top.require("camera", "an object"), "camera", "the camera"));
    s.image = read_image(
        ObjectReader(ctx, top.require("image", "an object"), "image", "the image settings"));
    if (const json* b = top.find("background"))
        s.background = read_background(ObjectReader(ctx, *b, "background", "a background"));
    s.ambient = top.color("ambient", s.ambient);
    if (const json* n = top.find("noise")) {
        ObjectReader nr(ctx, *n, "noise", "the noise settings");
        nr.keys({"seed"});
        if (const json* v = nr.find("seed")) {
            if (!v->is_number_unsigned() || v->get<std::uint64_t>() > 0xffffffffull)
                ctx.fail("noise.seed", "expected an integer from 0 to 4294967295, got " + show(*v));
            s.noise_seed = static_cast<std::uint32_t>(v->get<std::uint64_t>());
        }
    }

    if (const json* lights = top.find("lights")) {
        if (!lights->is_array())
            ctx.fail("lights", "expected an array of lights, got " + show(*lights));
        for (size_t i = 0; i < lights->size(); ++i) {
            const std::string path = index_path("lights", i);
            s.lights.push_back(read_light(ObjectReader(ctx, (*lights)[i], path, "a light")));
        }
    }

    std::map<std::string, int> material_index;
    const json& mats = top.require("materials", "an object mapping names to materials");
    if (!mats.is_object())
        ctx.fail("materials", "expected an object mapping names to materials, got " + show(mats));
    for (const auto& [name, value] : mats.items()) {
        const std::string path = join_path("materials", name);
        if (name.empty()) ctx.fail(path, "expected a non-empty material name");
        material_index[name] = static_cast<int>(s.materials.size());
        s.materials.push_back(read_material(ObjectReader(ctx, value, path, "a material"), name));
    }

    const json& surfaces = top.require("surfaces", "an array of surfaces");
    if (!surfaces.is_array())
        ctx.fail("surfaces", "expected an array of surfaces, got " + show(surfaces));
    NodeReader nodes(ctx, material_index);
    for (size_t i = 0; i < surfaces.size(); ++i)
        s.surfaces.push_back(nodes.read(surfaces[i], index_path("surfaces", i), false, 0));

    return s;
}

Scene load_scene(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw SceneError(path + ": cannot open the scene file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw SceneError(path + ": cannot read the scene file");
    return parse_scene(text.str(), path);
}

} // namespace scene
