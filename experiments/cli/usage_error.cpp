#include "experiments/cli/usage_error.h"

#include "experiments/cli/did_you_mean.h"
#include "experiments/common/format.h"

#include <cctype>
#include <cstdio>
#include <string>
#include <vector>

namespace cli {
namespace {

// The deepest subcommand the parse reached (the one the error belongs to), or the app.
CLI::App* active_command(CLI::App& app) {
    CLI::App* cmd = &app;
    for (auto subs = cmd->get_subcommands(); !subs.empty(); subs = cmd->get_subcommands())
        cmd = subs.front();
    return cmd;
}

std::vector<std::string> option_spellings(const CLI::App& cmd) {
    std::vector<std::string> names;
    for (const CLI::Option* o : cmd.get_options()) {
        for (const auto& l : o->get_lnames()) names.push_back("--" + l);
        for (const auto& s : o->get_snames()) names.push_back("-" + s);
    }
    return names;
}

std::vector<std::string> subcommand_names(const CLI::App& app) {
    std::vector<std::string> names;
    for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; }))
        names.push_back(s->get_name());
    return names;
}

std::string upper(std::string s) {
    for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
    const std::string near = closest_match(word, candidates);
    return near.empty() ? std::string() : " (did you mean " + near + "?)";
}

// What was not expected: the first unknown option, else the first stray argument.
std::string extras_message(CLI::App& app, CLI::App& cmd) {
    const std::vector<std::string> extras = cmd.remaining();
    const std::string where = &cmd == &app ? "" : cmd.get_name() + ": ";
    const std::string help =
        &cmd == &app ? "marchlab --help" : "marchlab " + cmd.get_name() + " --help";
    if (&cmd == &app && !extras.empty() && extras.front().rfind("-", 0) != 0)
        return "unknown command '" + extras.front() + "'" +
               suggestion(extras.front(), subcommand_names(app)) + "; the commands are " +
               text_file::join(subcommand_names(app));
    for (const auto& x : extras)
        if (x.size() > 1 && x[0] == '-') {
            const std::string name = x.substr(0, x.find('='));
            return where + "unknown option '" + name + "'" +
                   suggestion(name, option_spellings(cmd)) + "; " + help + " lists the options";
        }
    return where + "unexpected argument '" + (extras.empty() ? std::string("?") : extras.front()) +
           "'; " + help + " says what it takes";
}

// "--output is required" -> "missing --output: <its description>".
std::string required_message(CLI::App& app, CLI::App& cmd, const std::string& what) {
    if (what == "A subcommand is required")
        return "no command given; the commands are " + text_file::join(subcommand_names(app)) +
               " (marchlab --help says what each does)";
    const std::string where = &cmd == &app ? "" : cmd.get_name() + ": ";
    const std::string suffix = " is required";
    if (what.size() > suffix.size() &&
        what.compare(what.size() - suffix.size(), suffix.size(), suffix) == 0) {
        const std::string name = what.substr(0, what.size() - suffix.size());
        const CLI::Option* o = cmd.get_option_no_throw(name);
        const std::string shown = o && o->get_positional() && o->get_lnames().empty()
                                      ? "argument " + upper(o->get_name())
                                      : name;
        return where + "missing " + shown + (o ? " (" + o->get_description() + ")" : "");
    }
    return where + what;
}

} // namespace

int report_parse_error(CLI::App& app, const CLI::ParseError& e) {
    if (dynamic_cast<const CLI::CallForHelp*>(&e) || dynamic_cast<const CLI::CallForAllHelp*>(&e) ||
        dynamic_cast<const CLI::CallForVersion*>(&e))
        return app.exit(e);
    CLI::App& cmd = *active_command(app);
    const std::string where = &cmd == &app ? "" : cmd.get_name() + ": ";
    std::string msg;
    const bool stray_word = &cmd == &app && !app.remaining().empty();
    if (dynamic_cast<const CLI::ExtrasError*>(&e) || stray_word)
        msg = extras_message(app, cmd);
    else if (dynamic_cast<const CLI::RequiredError*>(&e))
        msg = required_message(app, cmd, e.what());
    else if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
        // CLI11: "--width: 1 required INT missing" or "Expected exactly 1 arguments to ...".
        const std::string what = e.what();
        const size_t colon = what.find(':');
        const std::string name = what.substr(0, colon);
        const CLI::Option* o = colon == std::string::npos ? nullptr : cmd.get_option_no_throw(name);
        const int n = o ? o->get_items_expected_min() : 1;
        if (o && o->count() > 1 && o->get_items_expected_max() == n && n >= 1 &&
            o->results().size() > size_t(n))
            msg = where + name + ": given more than once; give it once";
        else
            msg = where + (o ? name + ": expected " +
                                   (n > 1 ? std::to_string(n) + " values, " + o->get_type_name()
                                          : std::string("a value after it"))
                             : what);
    } else
        msg = where + e.what();
    std::fflush(stdout);
    std::fprintf(stderr, "marchlab: error: %s\n", msg.c_str());
    return kUsageExit;
}

} // namespace cli
