// End to end: the real `marchlab render` refuses every file of the bad-input corpus
// (tests/data/bad_scenes/) with a nonzero exit status and exactly one line of error output
// that carries the file's `// expect:` message, and writes, creates or touches no output.
//
// Each run gets a fresh temporary directory; the runs are started a few at a time, since each
// start of the binary costs about half a second.
#include "tests/support/scene_files.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

const fs::path kSourceDir = test::kSourceDir;
const std::string kBinary = test::kMarchlabBinary;

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file(const fs::path& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary);
    out << bytes;
}

std::vector<fs::path> bad_scene_files() {
    return test::json_files_in(kSourceDir / "tests/data/bad_scenes");
}

// Under the sanitizers, where a process start costs about a second, the CLI is run on one file
// of each kind of refusal (the loader test reads every file in-process in both builds).
const std::vector<std::string> kRepresentative = {
    "syntax_unclosed_brace.json", "duplicate_key.json",       "type_string_radius.json",
    "missing_sphere_radius.json", "unknown_key_surface.json", "nesting_too_deep.json",
    "number_overflow_float.json", "camera_vup_parallel.json", "unknown_material_name.json",
    "image_width_zero.json"};

std::vector<fs::path> cli_scene_files() {
    std::vector<fs::path> files = bad_scene_files();
#ifdef MARCHLAB_CLI_REPRESENTATIVE_ONLY
    std::erase_if(files, [](const fs::path& f) {
        return std::find(kRepresentative.begin(), kRepresentative.end(), f.filename().string()) ==
               kRepresentative.end();
    });
    REQUIRE(files.size() == kRepresentative.size()); // every one of them still exists
#else
    REQUIRE(files.size() >= 30);
#endif
    return files;
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

// One `marchlab render SCENE -o DIR/out/out.png -o DIR/out/out.exr` in its own temporary
// directory DIR; stdout and stderr go to DIR/stdout.txt and DIR/stderr.txt, so that the
// output directory DIR/out holds only what the command itself writes there.
class CliRun {
public:
    explicit CliRun(fs::path scene) : scene_(std::move(scene)) { fs::create_directory(out_dir()); }

    fs::path out_dir() const { return dir_.path() / "out"; }
    fs::path png() const { return out_dir() / "out.png"; }
    fs::path exr() const { return out_dir() / "out.exr"; }
    const fs::path& scene() const { return scene_; }

    void start() {
        const std::string scene = scene_.string(), png_s = png().string(), exr_s = exr().string();
        const std::string out_s = (dir_.path() / "stdout.txt").string();
        const std::string err_s = (dir_.path() / "stderr.txt").string();
        std::vector<std::string> args = {kBinary, "render", scene, "-o", png_s, "-o", exr_s};
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);

        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
        posix_spawn_file_actions_addopen(&fa, 1, out_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_addopen(&fa, 2, err_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int rc = posix_spawn(&pid_, kBinary.c_str(), &fa, nullptr, argv.data(), environ);
        posix_spawn_file_actions_destroy(&fa);
        if (rc != 0) throw std::runtime_error("cannot start " + kBinary + ": " + std::strerror(rc));
    }

    void wait() {
        while (::waitpid(pid_, &status_, 0) < 0)
            if (errno != EINTR)
                throw std::runtime_error("waitpid: " + std::string(std::strerror(errno)));
        stdout_ = read_file(dir_.path() / "stdout.txt");
        stderr_ = read_file(dir_.path() / "stderr.txt");
    }

    bool exited() const { return WIFEXITED(status_); }
    int exit_code() const { return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1; }
    const std::string& out() const { return stdout_; }
    const std::string& err() const { return stderr_; }

    // Names of everything in the output directory.
    std::vector<std::string> outputs() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(out_dir()))
            names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }

private:
    fs::path scene_;
    test::TempDir dir_;
    pid_t pid_ = -1;
    int status_ = 0;
    std::string stdout_, stderr_;
};

// Runs all of `runs`, a few at a time.
void run_all(std::deque<CliRun>& runs) {
    const size_t width = std::max(4u, 2 * std::thread::hardware_concurrency());
    for (size_t begin = 0; begin < runs.size(); begin += width) {
        const size_t end = std::min(runs.size(), begin + width);
        for (size_t i = begin; i < end; ++i) runs[i].start();
        for (size_t i = begin; i < end; ++i) runs[i].wait();
    }
}

// What the CLI must do with a bad scene: fail, say so once, write nothing.
void check_refused(const CliRun& run, const std::string& expect) {
    CAPTURE(run.exit_code(), run.out(), run.err());
    CHECK(run.exited());
    CHECK(run.exit_code() != 0);
    CHECK(run.out().empty());
    const std::vector<std::string> lines = lines_of(run.err());
    CHECK(lines.size() == 1);
    CHECK((!run.err().empty() && run.err().back() == '\n'));
    CHECK_THAT(run.err(), StartsWith("marchlab: error: " + run.scene().string()));
    CHECK_THAT(run.err(), Contains(expect));
}

} // namespace

TEST_CASE("cli: every bad scene is refused with one error line and no output",
          "[scenes][cli][bad_scenes]") {
    const std::vector<fs::path> files = cli_scene_files();
    std::deque<CliRun> runs; // CliRun owns its directory, so it stays in place
    for (const auto& f : files) runs.emplace_back(f);
    run_all(runs);
    for (const CliRun& run : runs) {
        const std::string name = run.scene().filename().string();
        CAPTURE(name);
        const std::string expect = test::expected_message(run.scene());
        CAPTURE(expect);
        CHECK_FALSE(expect.empty()); // the first line must be "// expect: <message part>"
        check_refused(run, expect);
        CHECK_FALSE(fs::exists(run.png()));
        CHECK_FALSE(fs::exists(run.exr()));
        CHECK(run.outputs().empty()); // no temporary or partial files either
    }
}

TEST_CASE("cli: a bad scene leaves existing outputs byte for byte as they were",
          "[scenes][cli][bad_scenes]") {
    const fs::path scene = kSourceDir / "tests/data/bad_scenes/sphere_radius_zero.json";
    REQUIRE(fs::is_regular_file(scene));
    std::deque<CliRun> runs;
    runs.emplace_back(scene);
    CliRun& run = runs.front();
    std::string png_bytes = "\x89PNG\r\n\x1a\n not really a PNG, and must stay so\n";
    std::string exr_bytes("v/1\x01\x00\x00\x00 an old EXR\xff\n", 20);
    write_file(run.png(), png_bytes);
    write_file(run.exr(), exr_bytes);
    const auto png_time = fs::last_write_time(run.png());
    const auto exr_time = fs::last_write_time(run.exr());

    run_all(runs);
    check_refused(run, "surfaces[0].radius: expected a positive number");
    CHECK(read_file(run.png()) == png_bytes);
    CHECK(read_file(run.exr()) == exr_bytes);
    CHECK(fs::last_write_time(run.png()) == png_time);
    CHECK(fs::last_write_time(run.exr()) == exr_time);
    CHECK(run.outputs() == std::vector<std::string>{"out.exr", "out.png"});
}

TEST_CASE("cli: the harness sees the outputs of a good scene", "[scenes][cli][bad_scenes]") {
    // The control for the tests above: the same command on a valid scene (a tiny one, so that
    // this stays quick) writes both files, so their absence above means something.
    test::TempDir dir;
    const fs::path scene = dir.path() / "good.json";
    write_file(scene, R"json({
  "camera": { "lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 60 },
  "image": { "width": 8, "height": 6 },
  "materials": { "red": { "type": "flat", "color": [1, 0, 0] } },
  "surfaces": [ { "type": "sphere", "radius": 0.5, "material": "red",
                  "transform": { "translate": [0, 0, -2] } } ]
})json");
    std::deque<CliRun> runs;
    runs.emplace_back(scene);
    run_all(runs);
    const CliRun& run = runs.front();
    CAPTURE(run.exit_code(), run.out(), run.err());
    CHECK(run.exit_code() == 0);
    CHECK(run.err().find("marchlab: error:") == std::string::npos);
    CHECK(fs::is_regular_file(run.png()));
    CHECK(fs::is_regular_file(run.exr()));
    CHECK(run.outputs() == std::vector<std::string>{"out.exr", "out.png"});
}
