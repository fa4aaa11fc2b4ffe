// The working folder of an external renderer run (POV-Ray, Blender): a fresh folder under the
// system's temporary directory, removed with everything in it when the run ends, or a folder
// the user named (--keep), created if needed and kept for inspection.
#pragma once

#include <filesystem>
#include <string>

namespace reference {

class WorkDir {
public:
    // `program` names the folder ("marchlab-<program>-XXXXXX") and starts the error message
    // (ToolError, run_program.h) when it cannot be created.
    WorkDir(const std::string& program, const std::string& keep);
    ~WorkDir();
    WorkDir(const WorkDir&) = delete;
    WorkDir& operator=(const WorkDir&) = delete;

    const std::filesystem::path& path() const { return path_; }

    // Writes `text` to the file `name` in the folder. Throws ToolError.
    void write(const std::string& name, const std::string& text) const;

private:
    std::string program_;
    std::filesystem::path path_;
    bool keep_;
};

} // namespace reference
