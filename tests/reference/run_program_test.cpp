// Tests of reference/common/run_program.h: exit status, captured output, the time limit,
// working directory and PATH lookup, with /bin/sh as the program.
#include "reference/common/run_program.h"

#include "tests/support/temp_dir.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

using reference::find_program;
using reference::last_line;
using reference::run_program;

TEST_CASE("run_program captures stdout and stderr and the exit status", "[run_program]") {
    const auto r = run_program({"sh", "-c", "echo out; echo err >&2; exit 3"}, 10);
    CAPTURE(r.output);
    CHECK(r.status == 3);
    CHECK_FALSE(r.timed_out);
    CHECK(r.output.find("out") != std::string::npos);
    CHECK(r.output.find("err") != std::string::npos);
}

TEST_CASE("run_program passes arguments with spaces and quotes unchanged", "[run_program]") {
    const auto r = run_program({"sh", "-c", "printf '%s|' \"$@\"", "sh", "a b", "it's"}, 10);
    CHECK(r.status == 0);
    CHECK(r.output == "a b|it's|");
}

TEST_CASE("run_program runs in the given working directory", "[run_program]") {
    test::TempDir dir;
    const auto r = run_program({"sh", "-c", "echo x > made_here.txt"}, 10, dir.path().string());
    CHECK(r.status == 0);
    CHECK(std::ifstream(dir.file("made_here.txt")).good());
}

TEST_CASE("run_program stops a program at the time limit", "[run_program]") {
    // The child would leave a marker 3 s after it starts; the limit is 1 s. Whatever the
    // machine's load, a child that was stopped never writes it: wait until well after the
    // moment it would have (run_program's return plus 3.5 s, which is past its start plus 3 s)
    // and require that it is still absent.
    test::TempDir dir;
    const std::string marker = dir.file("still-running");
    const auto r = run_program({"sh", "-c", "sleep 3; touch \"$1\"", "sh", marker}, 1);
    CAPTURE(r.status, r.output);
    CHECK(r.timed_out);
    CHECK(r.status != 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(3500));
    CHECK_FALSE(std::filesystem::exists(marker));

    // The control: with room to finish, the same child does leave the marker.
    const auto done = run_program({"sh", "-c", "sleep 3; touch \"$1\"", "sh", marker}, 30);
    CHECK_FALSE(done.timed_out);
    CHECK(done.status == 0);
    CHECK(std::filesystem::exists(marker));
}

TEST_CASE("find_program looks names up on PATH and checks paths", "[run_program]") {
    CHECK(find_program("sh").find("/sh") != std::string::npos);
    CHECK(find_program("marchlab-no-such-program-xyz").empty());
    CHECK(find_program("/bin/sh") == "/bin/sh");
    CHECK(find_program("/nonexistent/sh").empty());
    CHECK(find_program("").empty());
}

TEST_CASE("last_line is the last non-empty line without trailing space", "[run_program]") {
    CHECK(last_line("one\ntwo  \n\n") == "two");
    CHECK(last_line("single") == "single");
    CHECK(last_line(" \n\n").empty());
}
