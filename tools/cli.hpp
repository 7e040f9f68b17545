// What smash's tools share about their command lines (CLI11, Debian's libcli11-dev): --help with
// option descriptions, the program's description and its footer wrapped to 100 columns, and the
// exits: 0 after --help or --version, 2 after a bad command line, with the tool's name.
#pragma once

#include <cstdio>
#include <optional>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

namespace smash::tools {

// `text` with a line break before any word that would pass `width` columns; breaks already in it
// stay, and a line that starts with a space (a table row) is kept as it is.
inline std::string wrap(const std::string& text, size_t width) {
    std::string out, line;
    std::istringstream paragraphs(text);
    for (std::string paragraph; std::getline(paragraphs, paragraph);) {
        if (!paragraph.empty() && paragraph[0] == ' ') {
            out += paragraph + "\n";
            continue;
        }
        std::istringstream words(paragraph);
        line.clear();
        for (std::string word; words >> word;) {
            if (!line.empty() && line.size() + 1 + word.size() > width) out += line + "\n", line.clear();
            line += (line.empty() ? "" : " ") + word;
        }
        out += line + "\n";
    }
    if (!out.empty() && (text.empty() || text.back() != '\n')) out.pop_back();
    return out;
}

// Wraps the app's texts; call once every option is added.
inline void format_help(CLI::App& app, size_t column = 30, size_t width = 100) {
    app.get_formatter()->column_width(column);
    for (CLI::Option* o : app.get_options()) o->description(wrap(o->get_description(), width - column));
    for (CLI::App* sub : app.get_subcommands({})) sub->description(wrap(sub->get_description(), width - column));
    app.description(wrap(app.get_description(), width));
    app.footer(wrap(app.get_footer(), width));
}

// Parses the command line: nullopt to go on, else the exit code, 0 once --help or --version
// (app.set_version_flag) is printed to stdout, 2 once a bad command line is reported on stderr.
inline std::optional<int> parse(CLI::App& app, int argc, char** argv) {
    try {
        app.parse(argc, argv);
        return std::nullopt;
    } catch (const CLI::CallForHelp&) {
        std::fputs(app.help().c_str(), stdout);
        return 0;
    } catch (const CLI::CallForVersion& e) {
        std::printf("%s %s\n", app.get_name().c_str(), e.what());
        return 0;
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "%s: %s\nRun with --help for the options.\n", app.get_name().c_str(), e.what());
        return 2;
    }
}

}  // namespace smash::tools
