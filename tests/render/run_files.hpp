#pragma once
// What the rendering CLI tests look at in the files a run leaves. Test code only.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>

#include "../command.hpp"
#include "frame_checks.hpp"
#include "sph/io/checkpoint_file.hpp"

namespace sph::testing {

namespace fs = std::filesystem;

inline std::size_t count_files(const fs::path& dir, const std::regex& pattern) {
    std::size_t n = 0;
    if (!fs::is_directory(dir)) return 0;
    for (const auto& entry : fs::directory_iterator(dir))
        n += std::regex_match(entry.path().filename().string(), pattern);
    return n;
}

// How many times `pattern` occurs in `text` (a .pvd's entries of one part).
inline std::ptrdiff_t count_matches(const std::string& text, const std::regex& pattern) {
    return std::distance(std::sregex_iterator(text.begin(), text.end(), pattern), std::sregex_iterator());
}

// Whether process `pid` still runs (a zombie has ended: only its parent has not collected it).
inline bool running(long pid) {
    const std::string stat = read_file("/proc/" + std::to_string(pid) + "/stat");
    const auto state = stat.find(") ");
    return state != std::string::npos && stat[state + 2] != 'Z';
}

// Why `file`, left by a run, is not whole; empty when it is.
inline std::string not_whole(const fs::path& file) {
    const std::string bytes = read_file(file);
    const std::string name = file.filename().string();
    const auto ends_with = [&bytes](std::string_view end) {
        return bytes.size() >= end.size() && bytes.compare(bytes.size() - end.size(), end.size(), end) == 0;
    };
    if (name.ends_with(".partial")) return "a partial file left behind";
    if (name.ends_with(".png")) return ends_with(std::string_view("IEND\xae\x42\x60\x82", 8)) ? "" : "PNG without its end";
    if (name.ends_with(".vtp") || name.ends_with(".pvd")) return ends_with("</VTKFile>\n") ? "" : "VTK file cut short";
    if (name == "run.json") return nlohmann::json::accept(bytes) ? "" : "not JSON";
    if (name == "state.ckpt") {
        try {
            sph::decode_checkpoint(bytes);
            return "";
        } catch (const std::exception& error) {
            return error.what();
        }
    }
    if (name == "energy.txt" || name == "output.txt") {
        if (!bytes.empty() && bytes.back() != '\n') return "a line cut short";
        const std::size_t columns = name == "energy.txt" ? 4 : 2;
        std::istringstream lines(bytes);
        for (std::string line; std::getline(lines, line);) {
            std::istringstream fields(line);
            std::size_t count = 0;
            for (double value; fields >> value;) ++count;
            if (count != columns || !fields.eof()) return "a malformed line: " + line;
        }
        if (name == "output.txt" && std::count(bytes.begin(), bytes.end(), '\n') != 651) return "not every particle";
        return "";
    }
    if (name == ".sph-vis.lock") return "";
    return "an unexpected file";
}

// How two runs' copies of `file` differ; empty when they hold the same bytes. For frames, how many
// pixels differ, where and by how much: what tells a changed picture from a changed encoding.
inline std::string difference(const fs::path& one, const fs::path& other, const fs::path& file) {
    if (read_file(one / file) == read_file(other / file)) return "";
    std::string note = file.string() + " differs";
    if (file.extension() != ".png") return note;
    const render::Image a = render::read_png(one / file), b = render::read_png(other / file);
    if (a.width != b.width || a.height != b.height) return note + " in size";
    long pixels = 0;
    int largest = 0, left = a.width, right = -1, top = a.height, bottom = -1;
    for (int row = 0; row < a.height; ++row) {
        for (int column = 0; column < a.width; ++column) {
            const int by = render::distance(a.at(column, row), b.at(column, row));
            if (by == 0) continue;
            ++pixels;
            largest = std::max(largest, by);
            left = std::min(left, column), right = std::max(right, column);
            top = std::min(top, row), bottom = std::max(bottom, row);
        }
    }
    if (pixels == 0) return note + " in its bytes, not in its pixels";
    return note + ": " + std::to_string(pixels) + " pixels, by up to " + std::to_string(largest) + " of 255, in columns " +
           std::to_string(left) + " to " + std::to_string(right) + " and rows " + std::to_string(top) + " to " +
           std::to_string(bottom);
}

/// The fixture of the rendering CLI tests (one class for the files that hold them).
class RenderCli : public CommandTest {};

}  // namespace sph::testing
