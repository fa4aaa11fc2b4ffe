#include "experiments/validate/report.h"

#include "experiments/common/format.h"
#include "experiments/common/text_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace validate {
namespace {

using text_file::fmt;

// Every limit: its member, its name in summary.json and its option, how summary.md names the
// quantity, and which side it bounds.
struct Limit {
    std::optional<double> Thresholds::*member;
    const char* key;
    const char* option;
    const char* name; // followed by the comparison, the value and the unit
    const char* unit;
    bool is_max; // a maximum (<=), else a minimum (>=)
};
const Limit kLimits[] = {
    {&Thresholds::max_mask_percent, "max_mask_percent", "--max-mask-percent", "mask disagreement",
     " %", true},
    {&Thresholds::max_id_percent, "max_id_percent", "--max-id-percent", "different-surface hits",
     " %", true},
    {&Thresholds::max_dz_p99_relative, "max_dz_p99_relative", "--max-dz-p99", "p99 |dZ| / extent",
     "", true},
    {&Thresholds::max_dz_ulps_p99, "max_dz_ulps_p99", "--max-dz-ulps-p99", "p99 |dZ - ray shift|",
     " ulps", true},
    {&Thresholds::max_normal_p99_deg, "max_normal_p99_deg", "--max-normal-p99", "p99 normal error",
     "°", true},
    {&Thresholds::min_psnr_db, "min_psnr_db", "--min-psnr", "PSNR", " dB", false},
    {&Thresholds::min_within_bound_percent, "min_within_bound_percent", "--min-within-bound",
     "same-surface hits within the tessellation bound", " %", false},
};

// As a person writes a limit: 0.1, 40, 1e-4, 2.5e-12 (not %g's 0.0001).
std::string number(double v) {
    if (v == 0.0 || std::abs(v) >= 1e-3) return fmt("%g", v);
    std::string s = fmt("%.5e", v); // "1.00000e-04"
    const size_t e = s.find('e');
    std::string mantissa = s.substr(0, e), exponent = s.substr(e + 2); // "1.00000", "04"
    mantissa.erase(mantissa.find_last_not_of('0') + 1);
    if (mantissa.back() == '.') mantissa.pop_back();
    exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
    return mantissa + "e-" + exponent;
}

// "mask disagreement <= 0.1 %"; "no mask disagreement" (a zero maximum of a share), "all
// same-surface hits within the tessellation bound" (a 100 % minimum).
std::string stated(const Limit& l, double value) {
    const bool share = std::string(l.unit) == " %";
    if (share && l.is_max && value == 0.0) return std::string("no ") + l.name;
    if (share && !l.is_max && value == 100.0) return std::string("all ") + l.name;
    return std::string(l.name) + (l.is_max ? " <= " : " >= ") + number(value) + l.unit;
}

// "p99 |dZ| / extent 3.2e-08 > 1e-12": what failed, measured against its limit.
std::string failed(const Limit& l, double measured, double limit, const char* format) {
    return std::string(l.name) + " " + fmt(format, measured) + l.unit + (l.is_max ? " > " : " < ") +
           number(limit) + l.unit;
}

const Limit& limit(const char* key) {
    for (const Limit& l : kLimits)
        if (std::string(l.key) == key) return l;
    throw std::logic_error(std::string("no limit ") + key);
}

// Whether a set limit applies to c (before the no-common-hits rule).
bool applies(const Limit& l, const Comparison& c) {
    const std::string k = l.key;
    if (k == "max_mask_percent") return true;
    if (k == "max_id_percent") return c.both > 0;
    if (k == "min_within_bound_percent") return c.tessellated && c.measured();
    if (k == "min_psnr_db") return !c.tessellated;
    if (k == "max_dz_ulps_p99") return !c.tessellated && c.ray_measured();
    return !c.tessellated && c.measured(); // depth and normal
}

} // namespace

Thresholds Thresholds::floors() {
    Thresholds t;
    t.max_mask_percent = 0.1;
    t.max_id_percent = 0.1;
    t.max_dz_p99_relative = 1e-4;
    t.max_normal_p99_deg = 0.5;
    return t;
}

Thresholds Thresholds::or_else(const Thresholds& o) const {
    Thresholds t = *this;
    for (const Limit& l : kLimits)
        if (!(t.*l.member)) t.*l.member = o.*l.member;
    return t;
}

bool Thresholds::any() const {
    for (const Limit& l : kLimits)
        if (this->*l.member) return true;
    return false;
}

std::string Thresholds::text() const {
    std::vector<std::string> parts;
    for (const Limit& l : kLimits)
        if (this->*l.member) parts.push_back(stated(l, *(this->*l.member)));
    return parts.empty() ? "none" : text_file::join(parts);
}

std::vector<std::string> Thresholds::judging(const Comparison& c) const {
    std::vector<std::string> keys;
    const std::vector<std::string> failing = failures(c);
    for (const Limit& l : kLimits) {
        if (!(this->*l.member) || !applies(l, c)) continue;
        // No common hits: only a limit that fails judges (one renderer hits, the other not).
        if (c.both == 0 && std::none_of(failing.begin(), failing.end(), [&](const std::string& f) {
                return f.rfind(std::string(l.name) + " ", 0) == 0;
            }))
            continue;
        keys.push_back(l.key);
    }
    return keys;
}

std::vector<std::string> Thresholds::failures(const Comparison& c) const {
    std::vector<std::string> f;
    const auto check = [&](const char* key, double measured, const char* format) {
        const Limit& l = limit(key);
        const std::optional<double>& v = this->*l.member;
        if (!v || !applies(l, c)) return;
        if (l.is_max ? measured > *v : measured < *v) f.push_back(failed(l, measured, *v, format));
    };
    check("max_mask_percent", c.mask_disagreement_percent(), "%.4g");
    check("max_id_percent", c.different_surface_percent(), "%.4g");
    if (c.tessellated) { // its meshes, not the surfaces, set dZ
        if (c.within_bound_percent)
            check("min_within_bound_percent", *c.within_bound_percent, "%.4g");
        return f;
    }
    check("max_dz_p99_relative", c.dz_relative.p99, "%.3g");
    check("max_dz_ulps_p99", c.dz_ulps.p99, "%.3g");
    check("max_normal_p99_deg", c.normal_deg.p99, "%.3g");
    check("min_psnr_db", c.psnr, "%.3g");
    return f;
}

nlohmann::json Thresholds::to_json() const {
    nlohmann::json j = nlohmann::json::object();
    for (const Limit& l : kLimits)
        if (this->*l.member) j[l.key] = *(this->*l.member);
    return j;
}

PairResult judge_pair(std::string a, std::string b, const Comparison& c, const Thresholds& limits) {
    PairResult p;
    p.a = std::move(a), p.b = std::move(b), p.cmp = c;
    p.judged_by = limits.judging(c);
    p.judged = !p.judged_by.empty();
    p.failures = limits.failures(c);
    return p;
}

std::string PairResult::verdict() const {
    if (!failures.empty()) return "fail";
    if (judged) return "pass";
    return cmp.both == 0 ? "not judged (no common hits)" : "not judged";
}

namespace {

struct Tally {
    size_t pairs = 0, judged = 0, failed = 0, without_hits = 0;
    void add(const PairResult& p) {
        ++pairs;
        judged += p.judged;
        failed += !p.failures.empty();
        without_hits += p.cmp.both == 0;
    }
};

} // namespace

std::string verdict_of(const std::vector<PairResult>& pairs) {
    Tally t;
    for (const auto& p : pairs) t.add(p);
    if (t.failed) return "fail";
    if (t.judged == 0)
        return t.pairs && t.without_hits == t.pairs ? "not judged (no common hits)" : "not judged";
    if (t.judged == t.pairs) return "pass";
    return "pass (" + std::to_string(t.judged) + " of " + std::to_string(t.pairs) +
           " pairs judged)";
}

bool SceneResult::failed() const {
    for (const auto& p : pairs)
        if (!p.failures.empty()) return true;
    return false;
}

std::string SceneResult::verdict() const {
    return skipped.empty() ? verdict_of(pairs) : "not judged: " + skipped;
}

Thresholds Run::applied() const {
    return floors ? given.or_else(Thresholds::floors()) : given;
}

nlohmann::json Run::sources() const {
    nlohmann::json j = nlohmann::json::object();
    const Thresholds t = applied();
    for (const Limit& l : kLimits)
        if (t.*l.member) j[l.key] = given.*l.member ? "given" : "floors";
    return j;
}

namespace {

// Whether the limit judged any pair of the run.
bool judged_any(const Run& run, const Limit& l) {
    for (const auto& s : run.scenes)
        for (const auto& p : s.pairs)
            if (std::find(p.judged_by.begin(), p.judged_by.end(), l.key) != p.judged_by.end())
                return true;
    return false;
}

} // namespace

std::string Run::thresholds_text() const {
    const Thresholds t = applied();
    std::vector<std::string> parts;
    for (const Limit& l : kLimits)
        if (t.*l.member && judged_any(*this, l))
            parts.push_back(stated(l, *(t.*l.member)) + " (" +
                            (given.*l.member ? "given" : "floors") + ")");
    return parts.empty() ? "none" : text_file::join(parts);
}

std::string Run::unapplied_text() const {
    size_t exact = 0, meshes = 0, rounded = 0;
    for (const auto& s : scenes)
        for (const auto& p : s.pairs) {
            (p.cmp.tessellated ? meshes : exact) += 1;
            rounded += !p.cmp.tessellated && p.cmp.ray_rounding;
        }
    // Each given limit that judged nothing, grouped by why: the first of each group's words
    // follow its options.
    std::vector<std::pair<std::string, std::vector<std::string>>> groups;
    const auto add = [&](const std::string& why, const char* option) {
        for (auto& [w, options] : groups)
            if (w == why) return options.push_back(option);
        groups.push_back({why, {option}});
    };
    for (const Limit& l : kLimits) {
        if (!(given.*l.member) || judged_any(*this, l)) continue;
        const std::string k = l.key;
        if (exact + meshes == 0)
            add("judged no pair: no pair was rendered", l.option);
        else if (k == "min_within_bound_percent" && meshes == 0)
            add("applies only to pairs with Blender (meshes), and none was rendered", l.option);
        else if (k != "min_within_bound_percent" && k != "max_mask_percent" &&
                 k != "max_id_percent" && exact == 0)
            add("not apply to pairs with Blender (meshes); --min-within-bound does", l.option);
        else if (k == "max_dz_ulps_p99" && rounded == 0)
            add("applies only to pairs of the marcher and an exact reference, and none was "
                "rendered",
                l.option);
        else
            add(k == "max_mask_percent" || k == "min_psnr_db"
                    ? "judged no pair: no pair has common hits"
                    : "judged no pair: no pair it applies to has common hits on the same surface",
                l.option);
    }
    std::vector<std::string> lines;
    for (const auto& [why, options] : groups) {
        std::string who =
            options.size() == 1
                ? options[0]
                : text_file::join({options.begin(), options.end() - 1}) + " and " + options.back();
        if (why.rfind("not apply", 0) == 0)
            lines.push_back(who + (options.size() == 1 ? " does " : " do ") + why);
        else if (why.rfind("applies", 0) == 0)
            lines.push_back(who + (options.size() == 1 ? " applies" : " apply") + why.substr(7));
        else
            lines.push_back(who + " " + why);
    }
    return text_file::join(lines, "; ");
}

std::string Run::verdict() const {
    Tally t;
    size_t skipped = 0;
    for (const auto& s : scenes) {
        skipped += !s.skipped.empty();
        for (const auto& p : s.pairs) t.add(p);
    }
    if (t.failed) return "fail";
    if (t.judged == 0)
        return t.pairs && t.without_hits == t.pairs && !skipped ? "not judged (no common hits)"
                                                                : "not judged";
    std::vector<std::string> notes;
    if (t.judged < t.pairs)
        notes.push_back(std::to_string(t.judged) + " of " + std::to_string(t.pairs) +
                        " pairs judged");
    if (skipped)
        notes.push_back(std::to_string(skipped) + " of " + std::to_string(scenes.size()) +
                        " scenes not judged");
    return notes.empty() ? "pass" : "pass (" + text_file::join(notes, "; ") + ")";
}

void write_report(const Run& run, const std::string& dir) {
    std::string names;
    for (size_t i = 1; i < run.renderers.size(); ++i)
        names += (i > 1 ? (i + 1 == run.renderers.size() ? " and " : ", ") : "") + run.renderers[i];
    const Thresholds applied = run.applied();
    const std::string verdict = run.verdict();
    const std::string unapplied = run.unapplied_text();
    std::ostringstream md;
    md << "# Validation: " << run.renderers.at(0) << " against " << names << "\n\n"
       << "Pixel-centre rays (1 sample per pixel); every pair of renderers compared per pixel. "
          "\"only a\" and \"only b\" count the pixels where one renderer hits and the other "
          "misses, \"mask %\" their share of all pixels. \"diff. surface\" counts the pixels "
          "where both hit but different top-level surfaces (the id AOV: one meets a table, the "
          "other the floor behind it), \"diff. %\" their share of all pixels; like a one-sided "
          "hit, such a pixel is a disagreement about what the ray meets, not a depth error, so "
          "it is left out of the |dZ|, normal and in-bound statistics, which are over the "
          "common hits on the same surface. |dZ| is in scene units and relative to the scene's "
          "extent: "
       << kExtentDefinition
       << " (each scene's below). PSNR is OpenImageIO's, over the colour of all pixels. A "
          "reference's method follows its name: exact (Embree, POV-Ray's own objects), "
          "isosurface (POV-Ray's root finder, for surfaces with no exact form: smooth blends, "
          "perturbed spheres; accurate to 1e-7 of the extent, not exact) or meshes (Blender). "
          "Where Blender is in the pair, \"in bound\" is the share of same-surface hits whose "
          "|dZ| lies within the error that Blender's tessellation explains "
          "(reference/blender/render_blender.h), \"bound p99\" that bound's 99th percentile "
          "over the extent, and \"tess. p99\" the 99th percentile of its part that "
          "tessellation alone explains, next to the measured p99 / extent. Where a pair has no "
          "common hits on the same surface, its depth, normal and in-bound statistics are "
          "\"n/a\": there is nothing to measure them over.\n\n"
       << "Where the pair is the marcher and a reference, the \"− ray\" columns take off what "
          "the marcher's camera ray explains. The marcher traces each pixel-centre ray in "
          "float (origin and direction rounded), the references the double ray; to first "
          "order, that difference alone moves a hit at depth t with unit normal n by shift = "
          "−(n·δo + t n·δdir) / (n·dir), where δo and δdir are the float ray less the double "
          "one and n, t and dir are the reference's. At grazing incidence (a ground plane "
          "toward the horizon) n·dir is small and the shift far exceeds the marcher's own "
          "error. \"p99 − ray / extent\" is the 99th percentile of |(Z_a − Z_b) − shift| over "
          "the extent, \"p99 − ray, ulps\" of the same in float spacings of the reference's "
          "Z (2^(floor(log2 |Z|) − 23)). Z is stored as a float, which cannot come closer than "
          "about half a spacing to the exact depth, and the reference's Z is its double depth "
          "so rounded: a marcher exact on its own ray still reads up to about 1 spacing. The "
          "cells are empty for pairs without the marcher; with Blender they keep its meshes' "
          "depth error, and no threshold judges them.\n\n"
       << "A pair is judged when a threshold applies to it (pairs with Blender: the mask, "
          "different-surface and in-bound ones only; the depth, normal and in-bound ones need "
          "common hits on the same surface), and \"not judged\" otherwise: no threshold, no "
          "verdict. A pair with no common hits is \"not judged (no common hits)\" unless it "
          "fails a threshold; it never passes. The thresholds line lists those that judged a "
          "pair. `--floors` applies the floors for exact references ("
       << Thresholds::floors().text()
       << "); a threshold given on the command line replaces its floor.\n\n"
       << "- command: `" << run.command << "`\n"
       << "- build: `" << run.build << "`\n"
       << "- host: " << run.host << "\n"
       << "- parameters: `" << run.parameters.dump() << "`\n"
       << "- thresholds: " << run.thresholds_text() << "\n"
       << (unapplied.empty() ? "" : "- not applied: " + unapplied + "\n")
       << "- verdict: " << verdict
       << (applied.any() ? ""
                         : " (no thresholds given: `--floors` applies the floors for exact "
                           "references)")
       << "\n\n"
       << "| scene | size | pair | only a | only b | mask % | diff. surface | diff. % "
       << "| \\|dZ\\| median | p99 | max | p99 / extent | p99 − ray / extent | p99 − ray, ulps "
       << "| tess. p99 | normal ° median | p99 | max "
       << "| PSNR dB | in bound % | bound p99 | verdict |\n"
       << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- "
       << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
    nlohmann::json scenes = nlohmann::json::array();
    for (const auto& s : run.scenes) {
        const auto method = [&](const std::string& renderer) {
            for (size_t i = 0; i < run.renderers.size() && i < s.methods.size(); ++i)
                if (run.renderers[i] == renderer) return s.methods[i];
            return std::string();
        };
        const auto label = [&](const std::string& renderer) {
            const std::string m = renderer == run.renderers.at(0) ? "" : method(renderer);
            return m.empty() ? renderer : renderer + " (" + m + ")";
        };
        nlohmann::json pairs = nlohmann::json::array();
        if (!s.skipped.empty()) { // its name, 20 empty cells and its verdict
            md << "| " << s.name << " |";
            for (int i = 0; i < 20; ++i) md << " |";
            md << " " << s.verdict() << " |\n";
        }
        for (const auto& p : s.pairs) {
            const Comparison& c = p.cmp;
            const std::string v = p.verdict();
            // Statistics over the same-surface hits: "n/a" where there are none.
            const auto stat = [&](const char* format, double x, bool shown = true) {
                return !shown ? std::string() : c.measured() ? fmt(format, x) : std::string("n/a");
            };
            // Less the ray's rounding: empty for pairs without it, "n/a" with it and no shift.
            const auto ray_stat = [&](const char* format, double x) {
                return !c.ray_rounding    ? std::string()
                       : c.ray_measured() ? fmt(format, x)
                                          : std::string("n/a");
            };
            md << "| " << s.name << " | " << s.width << "x" << s.height << " | " << label(p.a)
               << " / " << label(p.b) << " | " << c.only_a << " | " << c.only_b << " | "
               << fmt("%.4f", c.mask_disagreement_percent()) << " | " << c.different_surface
               << " | " << fmt("%.4f", c.different_surface_percent()) << " | "
               << stat("%.2e", c.dz.median) << " | " << stat("%.2e", c.dz.p99) << " | "
               << stat("%.2e", c.dz.max) << " | " << stat("%.2e", c.dz_relative.p99) << " | "
               << ray_stat("%.2e", c.dz_ray_relative.p99) << " | "
               << ray_stat("%.3g", c.dz_ulps.p99) << " | "
               << stat("%.2e", c.tessellation_relative.p99, c.tessellated) << " | "
               << stat("%.4f", c.normal_deg.median) << " | " << stat("%.3f", c.normal_deg.p99)
               << " | " << stat("%.2f", c.normal_deg.max) << " | " << fmt("%.1f", c.psnr) << " | "
               << stat("%.2f", c.within_bound_percent.value_or(0.0), c.tessellated) << " | "
               << stat("%.2e", c.bound_relative.p99, c.tessellated) << " | "
               << (v == "fail" ? "**fail**" : v) << " |\n";
            nlohmann::json j = c.to_json();
            j["a"] = p.a, j["b"] = p.b, j["a_method"] = method(p.a), j["b_method"] = method(p.b);
            j["judged"] = p.judged, j["judged_by"] = p.judged_by, j["verdict"] = v;
            j["failures"] = p.failures;
            pairs.push_back(j);
        }
        nlohmann::json seconds = nlohmann::json::object(), methods = nlohmann::json::object();
        for (size_t i = 0; i < s.seconds.size() && i < run.renderers.size(); ++i)
            seconds[run.renderers[i]] = s.seconds[i];
        for (size_t i = 0; i < s.methods.size() && i < run.renderers.size(); ++i)
            methods[run.renderers[i]] = s.methods[i];
        scenes.push_back(
            {{"scene", s.scene},
             {"width", s.width},
             {"height", s.height},
             {"extent", s.extent},
             {"methods", methods},
             {"povray_isosurfaces", s.isosurfaces},
             {"seconds", seconds},
             {"mean_steps", s.mean_steps},
             {"verdict", s.verdict()},
             {"skipped", s.skipped.empty() ? nlohmann::json() : nlohmann::json(s.skipped)},
             {"pairs", pairs}});
    }
    md << "\n";
    for (const auto& s : run.scenes) {
        md << "### " << s.name << "\n\n";
        if (!s.skipped.empty()) {
            md << "Verdict: " << s.verdict() << ". Nothing was rendered.\n\n";
            continue;
        }
        for (const auto& p : s.pairs)
            for (const auto& f : p.failures) md << "- " << p.a << " / " << p.b << ": " << f << "\n";
        if (s.failed()) md << "\n";
        md << "Verdict: " << s.verdict() << ". Extent " << fmt("%.6g", s.extent)
           << " (scene units).";
        if (!s.isosurfaces.empty() &&
            std::find(run.renderers.begin(), run.renderers.end(), "povray") != run.renderers.end())
            md << " POV-Ray renders " << s.isosurfaces
               << " as isosurfaces (its root finder), the rest exactly.";
        md << " Render time:";
        for (size_t i = 0; i < s.seconds.size() && i < run.renderers.size(); ++i)
            md << (i ? "," : "") << " " << run.renderers[i] << " " << fmt("%.2f", s.seconds[i])
               << " s";
        md << ".\n\n![" << s.name << "](" << s.name << "_sheet.png)\n\n";
        for (size_t i = 1; i < run.renderers.size(); ++i)
            md << "Mask, " << run.renderers[0] << " / " << run.renderers[i] << " (red: only "
               << run.renderers[0] << " hits, blue: only " << run.renderers[i]
               << " hits, yellow: both hit, different surfaces): ![mask](" << s.name << "_mask_"
               << run.renderers[i] << ".png)\n\n";
    }
    const nlohmann::json summary = {{"command", run.command},
                                    {"build", run.build},
                                    {"host", run.host},
                                    {"renderers", run.renderers},
                                    {"parameters", run.parameters},
                                    {"thresholds", applied.to_json()},
                                    {"threshold_sources", run.sources()},
                                    {"thresholds_not_applied", unapplied.empty()
                                                                   ? nlohmann::json()
                                                                   : nlohmann::json(unapplied)},
                                    {"verdict", verdict},
                                    {"scenes", scenes}};
    text_file::write_atomically(dir + "/summary.md", md.str());
    text_file::write_atomically(dir + "/summary.json", summary.dump(2) + "\n");
}

} // namespace validate
