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
    return j;
}

void write_report(const Run& run, const std::string& dir) {
    std::ostringstream md;
    md << "# Validation: " << run.a << " against " << run.b << "\n\n"
       << "Pixel-centre rays (1 sample per pixel); depths and normals compared where both "
          "renderers hit. "
       << "|dZ| is in scene units and relative to the scene's extent (the diagonal of its bounded "
          "primitives' bounding box). PSNR is OpenImageIO's, over the colour of all pixels.\n\n"
       << "- command: `" << run.command << "`\n"
       << "- build: `" << run.build << "`\n"
       << "- host: " << run.host << "\n"
       << "- parameters: `" << run.parameters.dump() << "`\n"
       << "- thresholds: `" << run.thresholds.to_json().dump() << "`\n\n"
       << "| scene | size | only " << run.a << " | only " << run.b
       << " | mask % | \\|dZ\\| median | p99 | max | p99 / extent "
       << "| normal ° median | p99 | max | PSNR dB | verdict |\n"
       << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    nlohmann::json scenes = nlohmann::json::array();
    for (const auto& s : run.scenes) {
        const Comparison& c = s.cmp;
        md << "| " << s.name << " | " << s.width << "x" << s.height << " | " << c.only_a << " | "
           << c.only_b << " | " << fmt("%.4f", c.mask_disagreement_percent()) << " | "
           << fmt("%.2e", c.dz.median) << " | " << fmt("%.2e", c.dz.p99) << " | "
           << fmt("%.2e", c.dz.max) << " | " << fmt("%.2e", c.dz_relative.p99) << " | "
           << fmt("%.4f", c.normal_deg.median) << " | " << fmt("%.3f", c.normal_deg.p99) << " | "
           << fmt("%.2f", c.normal_deg.max) << " | " << fmt("%.1f", c.psnr) << " | "
           << (s.failures.empty() ? "pass" : "**fail**") << " |\n";
        nlohmann::json j = c.to_json();
        j["scene"] = s.scene, j["width"] = s.width, j["height"] = s.height;
        j["seconds"] = {{run.a, s.seconds_a}, {run.b, s.seconds_b}};
        j["mean_steps"] = s.mean_steps_a;
        j["failures"] = s.failures;
        scenes.push_back(j);
    }
    md << "\n";
    for (const auto& s : run.scenes) {
        for (const auto& f : s.failures) md << "- " << s.name << ": " << f << "\n";
        md << "\n### " << s.name << "\n\n![" << s.name << "](" << s.name << "_sheet.png)\n\n"
           << "Mask disagreement (red: only " << run.a << " hits, blue: only " << run.b
           << "): ![mask](" << s.name << "_mask.png)\n";
    }
    const nlohmann::json summary = {{"command", run.command},
                                    {"build", run.build},
                                    {"host", run.host},
                                    {"a", run.a},
                                    {"b", run.b},
                                    {"parameters", run.parameters},
                                    {"thresholds", run.thresholds.to_json()},
                                    {"scenes", scenes}};
    text_file::write_atomically(dir + "/summary.md", md.str());
    text_file::write_atomically(dir + "/summary.json", summary.dump(2) + "\n");
}

} // namespace validate
