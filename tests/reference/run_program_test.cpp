// Tests of reference/common/run_program.h: exit status, captured output, the time limit,
// working directory and PATH lookup, with /bin/sh as the program.
#include "reference/common/run_program.h"

#include "tests/support/temp_dir.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <fstream>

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
    const auto start = std::chrono::steady_clock::now();
    const auto r = run_program({"sleep", "30"}, 1);
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CHECK(r.timed_out);
    CHECK(s < 10.0);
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
