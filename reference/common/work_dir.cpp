#include "reference/common/work_dir.h"

#include "reference/common/run_program.h"

#include <cstdlib>
#include <fstream>

namespace reference {

namespace fs = std::filesystem;

WorkDir::WorkDir(const std::string& program, const std::string& keep)
    : program_(program), keep_(!keep.empty()) {
    std::error_code ec;
    if (keep_) {
        path_ = keep;
        fs::create_directories(path_, ec);
        if (!fs::is_directory(path_))
            throw ToolError(program + ": cannot create the folder " + keep);
        return;
    }
    const fs::path tmp = fs::temp_directory_path(ec);
    std::string tmpl = (tmp / ("marchlab-" + program + "-XXXXXX")).string();
    if (ec || !::mkdtemp(tmpl.data()))
        throw ToolError(program + ": cannot create a temporary folder in " + tmp.string());
    path_ = tmpl;
}

WorkDir::~WorkDir() {
    std::error_code ec;
    if (!keep_) fs::remove_all(path_, ec);
}

void WorkDir::write(const std::string& name, const std::string& text) const {
    std::ofstream f(path_ / name);
    f << text;
    if (!f) throw ToolError(program_ + ": cannot write " + (path_ / name).string());
}

} // namespace reference
