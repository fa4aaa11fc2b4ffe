#include "experiments/validate/report.h"

#include "experiments/common/format.h"
#include "experiments/common/text_file.h"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace validate {
namespace {

using text_file::fmt;

} // namespace

std::vector<std::string> Thresholds::failures(const Comparison& c) const {
    std::vector<std::string> f;
    if (max_mask_percent && c.mask_disagreement_percent() > *max_mask_percent)
        f.push_back("mask disagreement " + fmt("%.4g", c.mask_disagreement_percent()) + "% > " +
                    fmt("%.4g", *max_mask_percent) + "%");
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
    if (max_mask_percent) j["max_mask_percent"] = *max_mask_percent;
    if (max_dz_p99_relative) j["max_dz_p99_relative"] = *max_dz_p99_relative;
    if (max_normal_p99_deg) j["max_normal_p99_deg"] = *max_normal_p99_deg;
    if (min_psnr_db) j["min_psnr_db"] = *min_psnr_db;
    if (min_within_bound_percent) j["min_within_bound_percent"] = *min_within_bound_percent;
    return j;
}

bool SceneResult::failed() const {
    for (const auto& p : pairs)
        if (!p.failures.empty()) return true;
    return false;
}

void write_report(const Run& run, const std::string& dir) {
    std::string names;
    for (size_t i = 1; i < run.renderers.size(); ++i)
        names += (i > 1 ? (i + 1 == run.renderers.size() ? " and " : ", ") : "") + run.renderers[i];
    std::ostringstream md;
    md << "# Validation: " << run.renderers.at(0) << " against " << names << "\n\n"
       << "Pixel-centre rays (1 sample per pixel); every pair of renderers compared: depths and "
          "normals where both hit. |dZ| is in scene units and relative to the scene's extent "
          "(the diagonal of its bounded primitives' bounding box). PSNR is OpenImageIO's, over "
          "the colour of all pixels. Where Blender is in the pair, \"in bound\" is the share of "
          "common hits whose |dZ| lies within the error that Blender's tessellation explains "
          "(reference/blender/render_blender.h), \"bound p99\" that bound's 99th percentile "
          "over the extent, and \"tess. p99\" the 99th percentile of its part that "
          "tessellation alone explains, next to the measured p99 / extent.\n\n"
       << "- command: `" << run.command << "`\n"
       << "- build: `" << run.build << "`\n"
       << "- host: " << run.host << "\n"
       << "- parameters: `" << run.parameters.dump() << "`\n"
       << "- thresholds: `" << run.thresholds.to_json().dump() << "`\n\n"
       << "| scene | size | pair | only a | only b | mask % | \\|dZ\\| median | p99 | max "
       << "| p99 / extent | tess. p99 | normal ° median | p99 | max | PSNR dB | in bound % "
       << "| bound p99 | verdict |\n"
       << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- "
       << "| --- | --- | --- | --- |\n";
    nlohmann::json scenes = nlohmann::json::array();
    for (const auto& s : run.scenes) {
        nlohmann::json pairs = nlohmann::json::array();
        for (const auto& p : s.pairs) {
            const Comparison& c = p.cmp;
            md << "| " << s.name << " | " << s.width << "x" << s.height << " | " << p.a << " / "
               << p.b << " | " << c.only_a << " | " << c.only_b << " | "
               << fmt("%.4f", c.mask_disagreement_percent()) << " | " << fmt("%.2e", c.dz.median)
               << " | " << fmt("%.2e", c.dz.p99) << " | " << fmt("%.2e", c.dz.max) << " | "
               << fmt("%.2e", c.dz_relative.p99) << " | "
               << (c.within_bound_percent ? fmt("%.2e", c.tessellation_relative.p99) : "") << " | "
               << fmt("%.4f", c.normal_deg.median) << " | " << fmt("%.3f", c.normal_deg.p99)
               << " | " << fmt("%.2f", c.normal_deg.max) << " | " << fmt("%.1f", c.psnr) << " | "
               << (c.within_bound_percent ? fmt("%.2f", *c.within_bound_percent) : "") << " | "
               << (c.within_bound_percent ? fmt("%.2e", c.bound_relative.p99) : "") << " | "
               << (p.failures.empty() ? "pass" : "**fail**") << " |\n";
            nlohmann::json j = c.to_json();
            j["a"] = p.a, j["b"] = p.b, j["failures"] = p.failures;
            pairs.push_back(j);
        }
        nlohmann::json seconds = nlohmann::json::object();
        for (size_t i = 0; i < s.seconds.size() && i < run.renderers.size(); ++i)
            seconds[run.renderers[i]] = s.seconds[i];
        scenes.push_back({{"scene", s.scene},
                          {"width", s.width},
                          {"height", s.height},
                          {"seconds", seconds},
                          {"mean_steps", s.mean_steps},
                          {"pairs", pairs}});
    }
    md << "\n";
    for (const auto& s : run.scenes) {
        md << "### " << s.name << "\n\n";
        for (const auto& p : s.pairs)
            for (const auto& f : p.failures) md << "- " << p.a << " / " << p.b << ": " << f << "\n";
        md << "Render time:";
        for (size_t i = 0; i < s.seconds.size() && i < run.renderers.size(); ++i)
            md << (i ? "," : "") << " " << run.renderers[i] << " " << fmt("%.2f", s.seconds[i])
               << " s";
        md << ".\n\n![" << s.name << "](" << s.name << "_sheet.png)\n\n";
        for (size_t i = 1; i < run.renderers.size(); ++i)
            md << "Mask, " << run.renderers[0] << " / " << run.renderers[i] << " (red: only "
               << run.renderers[0] << " hits, blue: only " << run.renderers[i] << "): ![mask]("
               << s.name << "_mask_" << run.renderers[i] << ".png)\n\n";
    }
    const nlohmann::json summary = {{"command", run.command},
                                    {"build", run.build},
                                    {"host", run.host},
                                    {"renderers", run.renderers},
                                    {"parameters", run.parameters},
                                    {"thresholds", run.thresholds.to_json()},
                                    {"scenes", scenes}};
    text_file::write_atomically(dir + "/summary.md", md.str());
    text_file::write_atomically(dir + "/summary.json", summary.dump(2) + "\n");
}

} // namespace validate
