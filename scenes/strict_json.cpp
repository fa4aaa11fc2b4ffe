#include "scenes/strict_json.h"

#include "scenes/json_reader.h"
#include "scenes/loader.h"

#include <algorithm>
#include <set>
#include <vector>

namespace scene::detail {
namespace {

// "line:column" of byte `pos` (0-based) of text.
std::string line_column(const std::string& text, size_t pos) {
    pos = std::min(pos, text.size());
    const auto line = 1 + std::count(text.begin(), text.begin() + std::ptrdiff_t(pos), '\n');
    const auto bol = pos == 0 ? std::string::npos : text.rfind('\n', pos - 1);
    const auto col = pos - (bol == std::string::npos ? 0 : bol + 1) + 1;
    return std::to_string(line) + ":" + std::to_string(col);
}

// Builds the DOM like nlohmann's own SAX parser (sax_parse calls these members by name, so
// they hide the base's without being virtual), tracking the open containers for the paths.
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

json parse_strict_json(const std::string& text, const std::string& source) {
    json root;
    StrictDomParser sax(root, text, source);
    json::sax_parse(text, &sax, json::input_format_t::json, /*strict=*/true,
                    /*ignore_comments=*/true);
    return root;
}

} // namespace scene::detail
