#include "ImageInputs.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace microsteer::cli {

namespace {

std::vector<std::string> imagesInFolder(const std::string& folder) {
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(folder)) {
        if (!e.is_regular_file())
            continue;
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
        if (ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".jpg" || ext == ".jpeg" ||
            ext == ".bmp" || ext == ".pgm") {
            files.push_back(e.path().string());
        }
    }
    std::sort(files.begin(), files.end());
    if (files.empty())
        throw std::runtime_error("no images (png, tif, jpg, bmp, pgm) in folder '" + folder + "'");
    return files;
}

// printf-style pattern: frames from index 0 (or 1) until the first missing file.
std::vector<std::string> imagesOfPattern(const std::string& pattern) {
    std::vector<std::string> files;
    for (int start : {0, 1}) {
        for (int i = start;; ++i) {
            char name[4096];
            std::snprintf(name, sizeof name, pattern.c_str(), i);
            if (!std::filesystem::exists(name))
                break;
            files.emplace_back(name);
        }
        if (!files.empty())
            return files;
    }
    throw std::runtime_error("no file matches the pattern '" + pattern + "'");
}

}  // namespace

std::optional<std::vector<std::string>> imageFilesNamedBy(
    const std::vector<std::string>& inputs,
    const std::function<bool(const std::string&)>& is_image_file) {
    if (inputs.size() > 1)
        return inputs;
    if (std::filesystem::is_directory(inputs[0]))
        return imagesInFolder(inputs[0]);
    if (inputs[0].find('%') != std::string::npos)
        return imagesOfPattern(inputs[0]);
    if (std::filesystem::is_regular_file(inputs[0]) && is_image_file(inputs[0]))
        return inputs;
    return std::nullopt;
}

}  // namespace microsteer::cli
