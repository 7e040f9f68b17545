// The look of every smash tool's --help (CLI11, Debian's libcli11-dev): option descriptions, the
// program's description and its footer wrapped to 100 columns, descriptions indented under their
// column, so that help reads on a terminal without a pager.
#pragma once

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

}  // namespace smash::tools
