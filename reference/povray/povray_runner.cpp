#include "reference/povray/povray_runner.h"

#include "reference/common/run_program.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <vector>

namespace reference::povray {
namespace {

// POV-Ray ends a failed run with "Render failed"; the line that says why comes earlier.
std::string reason(const std::string& output) {
    std::istringstream lines(output);
    for (std::string line; std::getline(lines, line);) {
        std::string lower = line;
        std::transform(lower.begin(), lower.end(), lower.begin(),
                       [](unsigned char c) { return char(std::tolower(c)); });
        if (lower.find("error") != std::string::npos) return last_line(line);
    }
    return last_line(output);
}

} // namespace

std::string run_povray(const RunRequest& req, const RunnerOptions& opt) {
    const Tool povray("povray", opt.binary);
    std::vector<std::string> argv = {povray.find(),
                                     "+I" + req.scene_file,
                                     "+O" + req.image_file,
                                     "+FN16",
                                     "+W" + std::to_string(req.width),
                                     "+H" + std::to_string(req.height),
                                     "-D",
                                     "-P",
                                     "File_Gamma=1.0"};
    if (req.spp <= 1) {
        argv.push_back("-A");
    } else {
        const int n = std::max(2, int(std::lround(std::sqrt(double(req.spp)))));
        argv.insert(argv.end(), {"+A0.0", "+AM1", "+R" + std::to_string(n)});
    }
    if (opt.threads > 0) argv.push_back("+WT" + std::to_string(opt.threads));
    return povray.run(argv, opt.timeout_s, req.workdir, reason);
}

} // namespace reference::povray
