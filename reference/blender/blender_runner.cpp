#include "reference/blender/blender_runner.h"

#include <sstream>
#include <vector>

namespace reference::blender {
namespace {

// build_scene.py reports its own failures on a "marchlab-blender:" line; Blender's own start
// with "Error" (a Python traceback ends with one too).
std::string reason(const std::string& output) {
    std::istringstream lines(output);
    std::string error;
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("marchlab-blender: ", 0) == 0 && line.find("note:") == std::string::npos)
            return last_line(line.substr(18));
        if (error.empty() && line.find("Error") != std::string::npos) error = last_line(line);
    }
    return error.empty() ? last_line(output) : error;
}

} // namespace

std::string run_blender(const RunRequest& req, const RunnerOptions& opt) {
    const Tool blender("blender", opt.binary);
    const std::vector<std::string> argv = {blender.find(),
                                           "-b",
                                           "--factory-startup",
                                           "--python-exit-code",
                                           "2",
                                           "-P",
                                           req.script,
                                           "--",
                                           req.scene_file,
                                           req.image_file,
                                           std::to_string(opt.threads)};
    return blender.run(argv, opt.timeout_s, req.workdir, reason);
}

} // namespace reference::blender
