// experiments/speedup: the FP32 work count against hand counts and the renderer's own step
// statistic, the ncu CSV reader, the FP32 peak, and `marchlab speedup` end to end (CPU rows
// and the "GPU rows missing" note without a GPU; bad arguments refused with nothing written).
#include "experiments/speedup/gpu_device.h"
#include "experiments/speedup/ncu_profile.h"
#include "experiments/speedup/speedup_table.h"
#include "experiments/speedup/timings.h"
#include "experiments/speedup/work_count.h"
#include "marcher/preset.h"
#include "marcher/render_cpu.h"
#include "render/backend.h"
#include "tests/support/run_command.h"
#include "tests/support/scene_text.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace {

const std::string kBin = test::kMarchlabBinary;
const std::string kScene = std::string(test::kSourceDir) + "/scenes/spheres.json";

std::string read(const std::string& path) {
    std::ifstream f(path);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::stringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

// A rotated sphere: the general leaf path (the 3x3 product), whatever shortcuts marcher/ takes
// for pure translations.
const std::string kRotatedSphere =
    R"({"type": "sphere", "radius": 0.5, "material": "white",
        "transform": {"translate": [0, 0, -2], "rotate": [10, 20, 30]}})";

} // namespace

TEST_CASE("flops per evaluation of sphere programs are the hand counts", "[speedup]") {
    // Transform: p - origin 3, 3x3 times vector 9 mul + 6 add; |p| - r: 3 mul, 2 add, sqrt,
    // sub; rescale 1. 3 + 15 + 7 + 1 = 26.
    const auto one = test::compile_surfaces("[" + kRotatedSphere + "]");
    REQUIRE(one->count == 1);
    CHECK(speedup::flops_per_evaluation(*one) == 26);

    // Two of them and the union's min.
    const auto two = test::compile_surfaces("[" + kRotatedSphere + ", " + kRotatedSphere + "]");
    REQUIRE(two->count == 3);
    CHECK(speedup::flops_per_evaluation(*two) == 26 + 26 + 1);

    // Per-op entries on a default (identity, general-path) instruction.
    marcher::Instr in;
    in.op = marcher::Op::Box; // 18 + (3 + 3 + 6 + 2 + 1 + 1) + 1
    CHECK(speedup::flops_per_instruction(in) == 35);
    in.op = marcher::Op::Union;
    CHECK(speedup::flops_per_instruction(in) == 1);
    in.op = marcher::Op::SmoothUnion;
    CHECK(speedup::flops_per_instruction(in) == 10);

    // The Mandelbulb of an integer power (frame 18, rescale 1): r_set 1 + 2, |p| 6, the ball
    // test 2; per iteration the tests 2, rho 4, two complex powers with the divisions 2 between,
    // rho > 0 1, r^(n-1), the dr update 3, the vector 2, + p 3, |z| 6; then 1 + log 1 + 3.
    // z^8: three squarings of 5; z^5: two and one product of 6; r^7: 2 squarings and 2
    // products; r^4: 2 squarings. Either way 57 an iteration.
    in.op = marcher::Op::Mandelbulb;
    in.param = glm::vec4(8.0f, 10.0f, 2.0f, 0.0f);
    CHECK(speedup::flops_per_instruction(in) == 18 + (3 + 6 + 2 + 10 * 57 + 5) + 1);
    in.param = glm::vec4(5.0f, 7.0f, 2.0f, 0.0f);
    CHECK(speedup::flops_per_instruction(in) == 18 + (3 + 6 + 2 + 7 * 57 + 5) + 1);
}

TEST_CASE("the work count's march evaluations equal the CPU renderer's steps", "[speedup]") {
    scene::Scene s = scene::load_scene(kScene);
    s.image.width = 40, s.image.height = 30, s.image.spp = 2;
    const auto prog = marcher::compile(s);
    const marcher::MarchParams mp = marcher::precise_preset().march;
    std::vector<float> rgb(3 * 40 * 30);
    image::View v;
    v.width = 40, v.height = 30, v.rgb = rgb.data();
    const marcher::RenderStats st = marcher::render_cpu(*prog, mp, s.image, v);

    const speedup::Work w = speedup::count_work(*prog, mp, s.image);
    CAPTURE(w.march_evaluations, st.steps, w.hits);
    CHECK(w.rays == st.rays);
    CHECK(w.march_evaluations == st.steps);
    // The five spheres cover a good part of the frame, not all of it.
    CHECK(w.hits > w.rays / 10);
    CHECK(w.hits < w.rays);
    // The precise preset refines every hit and takes its normal from the gradient: at least one
    // gradient evaluation a hit, and, on spheres, Newton's few more (the refiner's caps allow up
    // to 76 on a hit's forward path); no central-difference probes.
    CHECK(w.gradient_evaluations >= w.hits);
    CHECK(w.gradient_evaluations <= 8 * w.hits);
    CHECK(w.probe_evaluations == 0);
    CHECK(w.evaluations() == w.march_evaluations + w.probe_evaluations +
                                 speedup::kGradientEvaluationCost * w.gradient_evaluations);

    // Central differences on the march's hits: six evaluations of d a hit, nothing else.
    marcher::MarchParams central = mp;
    central.refine = false, central.normals = marcher::Normals::Central;
    const speedup::Work c = speedup::count_work(*prog, central, s.image);
    CHECK(c.hits == w.hits);
    CHECK(c.gradient_evaluations == 0);
    CHECK(c.probe_evaluations == 6 * c.hits);
}

TEST_CASE("timings summarise by median, min and max", "[speedup]") {
    speedup::Timings t;
    CHECK(t.median() == 0.0);
    t.samples = {3.0, 1.0, 2.0};
    CHECK(t.median() == 2.0);
    t.samples.push_back(10.0);
    CHECK(t.median() == 2.5);
    CHECK(t.min() == 1.0);
    CHECK(t.max() == 10.0);
}

TEST_CASE("FP32 peak is SMs x lanes x 2 x clock", "[speedup]") {
    CHECK(speedup::fp32_lanes_per_sm(8, 0) == 64);  // A100
    CHECK(speedup::fp32_lanes_per_sm(8, 6) == 128); // RTX 30xx (the paper's 3070 Laptop)
    CHECK(speedup::fp32_lanes_per_sm(9, 0) == 128); // H100
    speedup::GpuDevice h100;
    h100.sm_count = 132, h100.clock_khz = 1980000, h100.cc_major = 9, h100.cc_minor = 0;
    CHECK_THAT(speedup::fp32_peak_gflops(h100), Catch::Matchers::WithinRel(66908.16, 1e-9));
    speedup::GpuDevice a100;
    a100.sm_count = 108, a100.clock_khz = 1410000, a100.cc_major = 8, a100.cc_minor = 0;
    CHECK_THAT(speedup::fp32_peak_gflops(a100), Catch::Matchers::WithinRel(19491.84, 1e-9));
}

TEST_CASE("ncu's CSV details page gives the three metrics", "[speedup]") {
    const std::string out =
        "==PROF== Connected to process 123 (marchlab)\n"
        "==PROF== Profiling \"render_kernel\": 0%....50%....100% - 3 passes\n"
        "\"ID\",\"Process ID\",\"Process Name\",\"Host Name\",\"Kernel Name\",\"Context\","
        "\"Stream\",\"Block Size\",\"Grid Size\",\"Device\",\"CC\",\"Section Name\",\"Metric "
        "Name\",\"Metric Unit\",\"Metric Value\"\n"
        "\"0\",\"123\",\"marchlab\",\"127.0.0.1\",\"render_kernel(Frame, MarchParams, View, "
        "bool)\",\"1\",\"7\",\"(8, 8, 1)\",\"(128, 128, 1)\",\"0\",\"9.0\",\"Command line "
        "profiler metrics\",\"sm__maximum_warps_per_active_cycle_pct\",\"%\",\"87.50\"\n"
        "\"0\",\"123\",\"marchlab\",\"127.0.0.1\",\"render_kernel(Frame, MarchParams, View, "
        "bool)\",\"1\",\"7\",\"(8, 8, 1)\",\"(128, 128, 1)\",\"0\",\"9.0\",\"Command line "
        "profiler metrics\",\"sm__warps_active.avg.pct_of_peak_sustained_active\",\"%\","
        "\"83.42\"\n"
        "\"0\",\"123\",\"marchlab\",\"127.0.0.1\",\"render_kernel(Frame, MarchParams, View, "
        "bool)\",\"1\",\"7\",\"(8, 8, 1)\",\"(128, 128, 1)\",\"0\",\"9.0\",\"Command line "
        "profiler metrics\",\"smsp__sass_average_branch_targets_threads_uniform.pct\",\"%\","
        "\"99.27\"\n";
    const speedup::NcuMetrics m = speedup::parse_ncu_csv(out);
    CAPTURE(m.error);
    REQUIRE(m.ok);
    CHECK(m.branch_efficiency == Approx(99.27));
    CHECK(m.achieved_occupancy == Approx(83.42));
    CHECK(m.theoretical_occupancy == Approx(87.5));

    const speedup::NcuMetrics none =
        speedup::parse_ncu_csv("==ERROR== ERR_NVGPUCTRPERM - The user does not have permission\n");
    CHECK_FALSE(none.ok);
    CHECK_FALSE(none.error.empty());
}

TEST_CASE("ncu runs as a subprocess under a time limit", "[speedup]") {
    test::TempDir dir;
    // A stand-in for ncu: records its arguments, prints one metric table.
    const std::string fake = dir.file("ncu"), args = dir.file("args.txt");
    {
        std::ofstream f(fake);
        f << "#!/bin/sh\nprintf '%s\\n' \"$@\" > '" << args << "'\n"
          << "echo '\"ID\",\"Metric Name\",\"Metric Unit\",\"Metric Value\"'\n"
          << "echo "
             "'\"0\",\"smsp__sass_average_branch_targets_threads_uniform.pct\",\"%\",\"98.5\"'\n"
          << "echo '\"0\",\"sm__warps_active.avg.pct_of_peak_sustained_active\",\"%\",\"80\"'\n"
          << "echo '\"0\",\"sm__maximum_warps_per_active_cycle_pct\",\"%\",\"1,000\"'\n"
          << "[ \"$SLOW\" = 1 ] && sleep 30\nexit 0\n";
    }
    std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
    const auto m =
        speedup::profile_render(fake, "/path/marchlab", {"scene.json", "--eps", "1e-4"}, 20);
    CAPTURE(m.error);
    REQUIRE(m.ok);
    CHECK(m.branch_efficiency == Approx(98.5));
    CHECK(m.theoretical_occupancy == Approx(1000.0)); // thousands separators are read
    const auto argv = lines(read(args));
    const std::vector<std::string> tail = {"/path/marchlab", "render", "scene.json", "--eps",
                                           "1e-4"};
    REQUIRE(argv.size() > tail.size());
    CHECK(std::vector<std::string>(argv.end() - long(tail.size()), argv.end()) == tail);
    CHECK(std::find(argv.begin(), argv.end(), "regex:render_kernel") != argv.end());

    ::setenv("SLOW", "1", 1);
    const auto slow = speedup::profile_render(fake, "/path/marchlab", {}, 1);
    ::unsetenv("SLOW");
    CHECK_FALSE(slow.ok);
    CHECK(slow.error.find("timed out") != std::string::npos);
}

TEST_CASE("a GPU row's derived columns are worked out from its timings", "[speedup]") {
    // The GPU half of the table never runs in CI; this row is built by hand so the arithmetic
    // and formatting of those columns are checked here, against figures worked out by hand.
    speedup::Report r;
    r.spp = 8, r.threads = 2, r.flops_per_evaluation = 50, r.fp32_peak_gflops = 1000.0;
    speedup::SizeResult s;
    s.size = 64;
    s.serial_s.samples = {0.8, 0.9, 0.7}; // median 0.8 s
    s.parallel_s.samples = {0.4};
    s.work.rays = 1000, s.work.march_evaluations = 3'000'000, s.work.hits = 500'000;
    s.work.gradient_evaluations = 500'000, s.work.probe_evaluations = 1'000'000; // 4 x 0.5 M + 1 M
    speedup::GpuRow g;
    g.block_x = 16, g.block_y = 4;
    g.kernel_ms.samples = {3.0, 1.0, 2.0}; // median 2 ms
    speedup::NcuMetrics m;
    m.ok = true, m.branch_efficiency = 97.5, m.achieved_occupancy = 30.25,
    m.theoretical_occupancy = 43.75;
    g.ncu = m;
    g.occupancy = speedup::KernelOccupancy{72, 352, 896, 14, 43.75};
    s.gpu.push_back(g);
    speedup::GpuRow fast;
    fast.block_x = 16, fast.block_y = 4, fast.build = cuda_backend::Build::Fast;
    fast.kernel_ms.samples = {1.0};
    s.gpu.push_back(fast);
    s.agreement.push_back({cuda_backend::Build::Exact, {1e-6, 2e-8, 0.0}, ""});
    s.agreement.push_back({cuda_backend::Build::Fast, {0.25, 1e-3, 0.015}, ""});
    r.sizes.push_back(s);

    // 3 M march + 1 M central probes + 4 x 0.5 M gradient = 6,000,000 evaluations x 50 flops = 0.3
    // GFLOP in 2 ms = 150 GFLOP/s, 15 % of the peak; 800 ms / 2 ms = 400x the serial CPU, 400 / 2 =
    // 200x the parallel one.
    const std::string md = speedup::to_markdown(r);
    CAPTURE(md);
    CHECK(md.find("| 64x64 | 16x4 | exact | 8 | 2.0000 [1.0000, 3.0000] | 0.800 | 0.400 | 400.0 "
                  "| 200.0 | 97.50 | 30.25/43.75 | 72, 43.75 | 0.300 | 150.0 | 15.00 |") !=
          std::string::npos);
    // the fast build's row of the same block, 1 ms: twice the rate
    CHECK(md.find("| 64x64 | 16x4 | fast | 8 | 1.0000 [1.0000, 1.0000] | 0.800 | 0.400 | 800.0 "
                  "| 400.0 | - | - | - | 0.300 | 300.0 | 30.00 |") != std::string::npos);
    // and both builds' images against the CPU's
    CHECK(md.find("| 64x64 | exact | 1e-06 | 2e-08 | 0.0000 % |") != std::string::npos);
    CHECK(md.find("| 64x64 | fast | 0.25 | 0.001 | 1.5000 % |") != std::string::npos);
    const auto csv = lines(speedup::to_csv(r));
    REQUIRE(csv.size() == 3);
    CHECK(csv[1] == "64x64,16x4,exact,8,2.0000,1.0000,3.0000,0.8000,0.4000,2,400.0,200.0,97.50,"
                    "30.25,43.75,72,352,43.75,6000000,0.300,150.0,15.00,");
    CHECK(csv[2].rfind("64x64,16x4,fast,8,1.0000,", 0) == 0);
    // Every CSV row has the header's column count.
    CHECK(std::count(csv[0].begin(), csv[0].end(), ',') ==
          std::count(csv[1].begin(), csv[1].end(), ','));
    const nlohmann::json j = speedup::to_json(r);
    CHECK(j["gpu_rows"] == true);
    CHECK(j["sizes"][0]["gpu"][0]["kernel"]["blocks_per_sm"] == 14);
    CHECK(j["sizes"][0]["gpu"][0]["kernel_ms_median"] == 2.0);
    CHECK(j["sizes"][0]["gpu"][0]["build"] == "exact");
    CHECK(j["sizes"][0]["gpu"][1]["build"] == "fast");
    CHECK(j["sizes"][0]["agreement"][1]["share_over_1_255"] == 0.015);
}

TEST_CASE("colour differences: the largest, the mean and the share over 1/255", "[speedup]") {
    const std::vector<float> a = {0.0f, 0.5f, 1.0f, 0.25f};
    const std::vector<float> b = {0.0f, 0.5f + 1.0f / 256.0f, 0.75f, 0.25f};
    const speedup::ColourDifference d = speedup::colour_difference(a, b);
    CHECK(d.max_abs == Approx(0.25));
    CHECK(d.mean_abs == Approx((1.0 / 256.0 + 0.25) / 4.0));
    CHECK(d.share_over_1_255 == Approx(0.25)); // 1/256 is under 1/255; 0.25 is over
    CHECK(speedup::colour_difference(a, a).max_abs == 0.0);
}

TEST_CASE("speedup on a tiny configuration writes the table, plot and metadata", "[speedup][cli]") {
    test::TempDir dir;
    const std::string out = dir.file("speedup");
    const auto r = test::run_command(kBin + " speedup " + kScene +
                                     " --sizes 32 --blocks 8x8 --spp 1 --cpu-runs 1 --runs 2 "
                                     "--no-ncu --preset paper --omega 1.2 --no-bounds --out " +
                                     out);
    CAPTURE(r.output);
    REQUIRE(r.status == 0);
    for (const char* f : {"table.md", "table.csv", "speedup.png", "meta.json"})
        CHECK(std::filesystem::is_regular_file(out + "/" + f));

    const auto csv = lines(read(out + "/table.csv"));
    REQUIRE(csv.size() >= 2);
    CHECK(csv[0].rfind("resolution,block,build,spp,gpu_kernel_ms_median", 0) == 0);
    const nlohmann::json meta = nlohmann::json::parse(read(out + "/meta.json"));
    CHECK(meta["parameters"]["sizes"] == nlohmann::json::array({32}));
    CHECK(meta["sizes"][0]["work"]["evaluations"].get<long long>() > 32 * 32);
    const std::string md = read(out + "/table.md");
    CHECK(md.find("commit:") != std::string::npos);
    CHECK(md.find("host:") != std::string::npos);

    // The march options as typed, kept for the run ncu profiles: this command on one
    // configuration, GPU only, as speedup_command.cpp's profile_args() builds it.
    CHECK(meta["parameters"]["march_options"] ==
          nlohmann::json::array({"--preset", "paper", "--omega", "1.2", "--no-bounds"}));
    const std::string scratch = dir.file("profiled");
    const auto profiled = test::run_command(
        kBin + " speedup " + kScene +
        " --sizes 16 --blocks 8x8 --spp 1 --runs 1 --cpu-runs 0 --no-ncu --no-plot -q --out " +
        scratch + " --preset paper --omega 1.2 --no-bounds");
    CAPTURE(profiled.output);
    CHECK(profiled.status == 0);
    CHECK_FALSE(std::filesystem::exists(scratch + "/speedup.png"));
    const auto profiled_csv = lines(read(scratch + "/table.csv"));
    REQUIRE(profiled_csv.size() == 2);
    // No CPU timings: the serial and parallel columns (8th and 9th) are empty, not zero.
    std::vector<std::string> cols;
    std::stringstream row(profiled_csv[1]);
    for (std::string c; std::getline(row, c, ',');) cols.push_back(c);
    REQUIRE(cols.size() > 9);
    CHECK(cols[7].empty());
    CHECK(cols[8].empty());

    if (render::cuda_available()) {
        // the exact build, and the fast one where the GPU has code for it (compute 9.0 on)
        const bool fast = speedup::probe_gpu().cc_major >= 9;
        REQUIRE(csv.size() == (fast ? 3u : 2u));
        CHECK(csv[1].rfind("32x32,8x8,exact,1,", 0) == 0);
        if (fast) CHECK(csv[2].rfind("32x32,8x8,fast,1,", 0) == 0);
        CHECK(md.find("## GPU images against the CPU's") != std::string::npos);
    } else {
        // One CPU row, its GPU columns empty, and the reason stated in every output.
        REQUIRE(csv.size() == 2);
        CHECK(csv[1].rfind("32x32,,,1,,,,", 0) == 0);
        CHECK(csv[1].find("GPU rows missing") != std::string::npos);
        CHECK(md.find("GPU rows missing") != std::string::npos);
        CHECK(meta["gpu_rows"] == false);
        CHECK(r.output.find("GPU rows missing") != std::string::npos);
    }
}

TEST_CASE("speedup defaults to the shipped timing scene and writes marchlab-out/speedup",
          "[speedup][cli]") {
    // Run from a folder with no scenes/ or results/: the scene is found from the program
    // (this build tree's checkout, experiments/common/locations.h), the output goes below the
    // current folder, and the plot script is found the same way.
    test::TempDir dir;
    const auto r =
        test::run_command("cd '" + dir.path().string() + "' && env -u MARCHLAB_DATA_DIR " + kBin +
                          " speedup --sizes 8 --blocks 8x8 --spp 1 --cpu-runs 1 "
                          "--runs 1 --no-ncu -q");
    CAPTURE(r.output);
    REQUIRE(r.status == 0);
    const std::string out = dir.file("marchlab-out/speedup");
    for (const char* f : {"table.md", "table.csv", "meta.json"})
        CHECK(std::filesystem::is_regular_file(out + "/" + f));
    const nlohmann::json meta = nlohmann::json::parse(read(out + "/meta.json"));
    CHECK(meta["parameters"]["scene"] == kScene);
    const std::string notes = meta["notes"].dump();
    CAPTURE(notes);
    CHECK(notes.find("cannot find the shipped plot script") == std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir.file("results")));
}

TEST_CASE("speedup refuses bad arguments with one message and writes nothing", "[speedup][cli]") {
    test::TempDir dir;
    const std::string out = dir.file("never");
    // Each command line, and what its message must name.
    const std::pair<std::string, std::string> cases[] = {
        {" speedup SCENE --sizes 16 --spp 1 --blocks 0x8", "0x8"},
        {" speedup SCENE --sizes 16 --spp 1 --blocks 2000x1", "2000x1"},
        {" speedup SCENE --sizes 16 --spp 1 --blocks 64x32", "64x32"},
        {" speedup SCENE --sizes 16 --spp 1 --blocks 8x8,big", "big"},
        {" speedup /nonexistent.json --sizes 16 --spp 1", "nonexistent.json"},
        {" speedup SCENE --sizes 0 --spp 1", "--sizes"},
        {" speedup SCENE --sizes 16 --spp 0", "--spp"},
        {" speedup SCENE --sizes 16 --spp 1 --preset fast", "--preset"},
        {" speedup SCENE --sizes 16 --spp 1 --builds exact,quick", "quick"},
    };
    for (const auto& [c, names] : cases) {
        std::string cmd = c;
        if (const auto pos = cmd.find("SCENE"); pos != std::string::npos)
            cmd.replace(pos, 5, kScene);
        const auto r = test::run_command(kBin + cmd + " --cpu-runs 1 --out " + out);
        CAPTURE(cmd, r.output);
        CHECK(r.status != 0);
        CHECK(r.output.find(names) != std::string::npos);
        CHECK(lines(r.output).size() <= 2); // the message (and CLI11's "Run with --help")
        CHECK_FALSE(std::filesystem::exists(out));
    }
}
