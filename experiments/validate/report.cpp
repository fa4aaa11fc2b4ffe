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

// Every limit: its member, its name in summary.json, and how summary.md states it.
struct Limit {
    std::optional<double> Thresholds::*member;
    const char* key;
    const char* text; // followed by the value and the unit
    const char* unit;
};
const Limit kLimits[] = {
    {&Thresholds::max_mask_percent, "max_mask_percent", "mask disagreement <=", " %"},
    {&Thresholds::max_id_percent, "max_id_percent", "both hit, different surface <=", " %"},
    {&Thresholds::max_dz_p99_relative, "max_dz_p99_relative", "p99 |dZ| / extent <=", ""},
    {&Thresholds::max_normal_p99_deg, "max_normal_p99_deg", "p99 normal error <=", "°"},
    {&Thresholds::min_psnr_db, "min_psnr_db", "PSNR >=", " dB"},
    {&Thresholds::min_within_bound_percent, "min_within_bound_percent",
     "common hits within the tessellation bound >=", " %"},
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

std::string stated(const Limit& l, double value) {
    return std::string(l.text) + " " + number(value) + l.unit;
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

bool Thresholds::judges(const Comparison& c) const {
    if (max_mask_percent || max_id_percent) return true;
    if (c.within_bound_percent) return bool(min_within_bound_percent);
    return max_dz_p99_relative || max_normal_p99_deg || min_psnr_db;
}

std::vector<std::string> Thresholds::failures(const Comparison& c) const {
    std::vector<std::string> f;
    if (max_mask_percent && c.mask_disagreement_percent() > *max_mask_percent)
        f.push_back("mask disagreement " + fmt("%.4g", c.mask_disagreement_percent()) + "% > " +
                    fmt("%.4g", *max_mask_percent) + "%");
    if (max_id_percent && c.different_surface_percent() > *max_id_percent)
        f.push_back("both hit, different surface " + fmt("%.4g", c.different_surface_percent()) +
                    "% > " + fmt("%.4g", *max_id_percent) + "%");
    if (c.within_bound_percent) { // tessellated: its meshes, not the surfaces, set dZ
        if (min_within_bound_percent && *c.within_bound_percent < *min_within_bound_percent)
            f.push_back("common hits within the tessellation bound " +
                        fmt("%.4g", *c.within_bound_percent) + "% < " +
                        fmt("%.4g", *min_within_bound_percent) + "%");
        return f;
    }
    if (max_dz_p99_relative && c.dz_relative.p99 > *max_dz_p99_relative)
        f.push_back("p99 |dZ|/extent " + fmt("%.3g", c.dz_relative.p99) + " > " +
                    fmt("%.3g", *max_dz_p99_relative));
    if (max_normal_p99_deg && c.normal_deg.p99 > *max_normal_p99_deg)
        f.push_back("p99 normal error " + fmt("%.3g", c.normal_deg.p99) + " deg > " +
                    fmt("%.3g", *max_normal_p99_deg));
    if (min_psnr_db && c.psnr < *min_psnr_db)
        f.push_back("PSNR " + fmt("%.3g", c.psnr) + " dB < " + fmt("%.3g", *min_psnr_db));
    return f;
}

nlohmann::json Thresholds::to_json() const {
    nlohmann::json j = nlohmann::json::object();
    for (const Limit& l : kLimits)
        if (this->*l.member) j[l.key] = *(this->*l.member);
    return j;
}

std::string PairResult::verdict() const {
    return !judged ? "not judged" : failures.empty() ? "pass" : "fail";
}

std::string verdict_of(const std::vector<PairResult>& pairs) {
    size_t judged = 0;
    for (const auto& p : pairs) {
        if (!p.failures.empty()) return "fail";
        judged += p.judged;
    }
    if (judged == 0) return "not judged";
    if (judged == pairs.size()) return "pass";
    return "pass (" + std::to_string(judged) + " of " + std::to_string(pairs.size()) +
           " pairs judged)";
}

bool SceneResult::failed() const {
    for (const auto& p : pairs)
        if (!p.failures.empty()) return true;
    return false;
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

std::string Run::thresholds_text() const {
    const Thresholds t = applied();
    std::vector<std::string> parts;
    for (const Limit& l : kLimits)
        if (t.*l.member)
            parts.push_back(stated(l, *(t.*l.member)) + " (" +
                            (given.*l.member ? "given" : "floors") + ")");
    return parts.empty() ? "none" : text_file::join(parts);
}

std::string Run::verdict() const {
    std::vector<PairResult> all;
    for (const auto& s : scenes) all.insert(all.end(), s.pairs.begin(), s.pairs.end());
    return verdict_of(all);
}

void write_report(const Run& run, const std::string& dir) {
    std::string names;
    for (size_t i = 1; i < run.renderers.size(); ++i)
        names += (i > 1 ? (i + 1 == run.renderers.size() ? " and " : ", ") : "") + run.renderers[i];
    const Thresholds applied = run.applied();
    const std::string verdict = run.verdict();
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
          "tessellation alone explains, next to the measured p99 / extent.\n\n"
       << "A pair is judged when a threshold applies to it (pairs with Blender: the mask, "
          "different-surface and in-bound ones only), and \"not judged\" otherwise: no "
          "threshold, no verdict. `--floors` applies the floors for exact references ("
       << Thresholds::floors().text()
       << "); a threshold given on the command line replaces its floor.\n\n"
       << "- command: `" << run.command << "`\n"
       << "- build: `" << run.build << "`\n"
       << "- host: " << run.host << "\n"
       << "- parameters: `" << run.parameters.dump() << "`\n"
       << "- thresholds: " << run.thresholds_text() << "\n"
       << "- verdict: " << verdict
       << (applied.any() ? ""
                         : " (no thresholds given: `--floors` applies the floors for exact "
                           "references)")
       << "\n\n"
       << "| scene | size | pair | only a | only b | mask % | diff. surface | diff. % "
       << "| \\|dZ\\| median | p99 | max | p99 / extent | tess. p99 | normal ° median | p99 | max "
       << "| PSNR dB | in bound % | bound p99 | verdict |\n"
       << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- "
       << "| --- | --- | --- | --- | --- | --- |\n";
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
        for (const auto& p : s.pairs) {
            const Comparison& c = p.cmp;
            const std::string v = p.verdict();
            md << "| " << s.name << " | " << s.width << "x" << s.height << " | " << label(p.a)
               << " / " << label(p.b) << " | " << c.only_a << " | " << c.only_b << " | "
               << fmt("%.4f", c.mask_disagreement_percent()) << " | " << c.different_surface
               << " | " << fmt("%.4f", c.different_surface_percent()) << " | "
               << fmt("%.2e", c.dz.median) << " | " << fmt("%.2e", c.dz.p99) << " | "
               << fmt("%.2e", c.dz.max) << " | " << fmt("%.2e", c.dz_relative.p99) << " | "
               << (c.within_bound_percent ? fmt("%.2e", c.tessellation_relative.p99) : "") << " | "
               << fmt("%.4f", c.normal_deg.median) << " | " << fmt("%.3f", c.normal_deg.p99)
               << " | " << fmt("%.2f", c.normal_deg.max) << " | " << fmt("%.1f", c.psnr) << " | "
               << (c.within_bound_percent ? fmt("%.2f", *c.within_bound_percent) : "") << " | "
               << (c.within_bound_percent ? fmt("%.2e", c.bound_relative.p99) : "") << " | "
               << (v == "fail" ? "**fail**" : v) << " |\n";
            nlohmann::json j = c.to_json();
            j["a"] = p.a, j["b"] = p.b, j["a_method"] = method(p.a), j["b_method"] = method(p.b);
            j["judged"] = p.judged, j["verdict"] = v, j["failures"] = p.failures;
            pairs.push_back(j);
        }
        nlohmann::json seconds = nlohmann::json::object(), methods = nlohmann::json::object();
        for (size_t i = 0; i < s.seconds.size() && i < run.renderers.size(); ++i)
            seconds[run.renderers[i]] = s.seconds[i];
        for (size_t i = 0; i < s.methods.size() && i < run.renderers.size(); ++i)
            methods[run.renderers[i]] = s.methods[i];
        scenes.push_back({{"scene", s.scene},
                          {"width", s.width},
                          {"height", s.height},
                          {"extent", s.extent},
                          {"methods", methods},
                          {"povray_isosurfaces", s.isosurfaces},
                          {"seconds", seconds},
                          {"mean_steps", s.mean_steps},
                          {"verdict", s.verdict()},
                          {"pairs", pairs}});
    }
    md << "\n";
    for (const auto& s : run.scenes) {
        md << "### " << s.name << "\n\n";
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
                                    {"verdict", verdict},
                                    {"scenes", scenes}};
    text_file::write_atomically(dir + "/summary.md", md.str());
    text_file::write_atomically(dir + "/summary.json", summary.dump(2) + "\n");
}

} // namespace validate
