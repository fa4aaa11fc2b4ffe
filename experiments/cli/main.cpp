// marchlab: the command-line entry point. Each subcommand lives in its own file. The minimal
// build (MARCHLAB_MINIMAL in CMakeLists.txt, for GPU machines) has `speedup` alone.
#include "experiments/cli/command.h"
#include "experiments/cli/speedup_command.h"
#ifndef MARCHLAB_MINIMAL
#include "experiments/cli/figures_command.h"
#include "experiments/cli/regress_command.h"
#include "experiments/cli/render_command.h"
#include "experiments/cli/sdfcheck_command.h"
#include "experiments/cli/validate_command.h"
#endif

#include <CLI/CLI.hpp>

#include <cstdio>

int main(int argc, char** argv) {
    CLI::App app{
        "marchlab " MARCHLAB_VERSION
        " - sphere tracing of signed distance functions, checked against exact ray tracing"};
    app.set_version_flag("--version", "marchlab " MARCHLAB_VERSION);
    app.require_subcommand(1);
    const Invocation inv{argc, argv};
#ifndef MARCHLAB_MINIMAL
    add_render_command(app, inv);
    add_validate_command(app, inv);
    add_figures_command(app, inv);
    add_sdfcheck_command(app, inv);
    add_regress_command(app, inv);
#endif
    add_speedup_command(app, inv);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const CommandError& e) {
        std::fprintf(stderr, "marchlab: error: %s\n", e.what());
        return e.code;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "marchlab: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
