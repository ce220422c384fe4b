#pragma once
// PNG and TIFF files read with libpng and libtiff directly, so that microsteer-cli can track an
// image sequence without loading OpenCV's codec libraries: imgcodecs and videoio bring over two
// hundred shared libraries (GDAL, HDF5, GStreamer, ...) whose loading was most of the CLI's
// start-up (docs/performance.md, "Start-up").
//
// For every file it accepts, the pages are exactly what cv::imreadmulti(path, pages,
// cv::IMREAD_UNCHANGED) gives (tests/unit/cli compares them): 8- or 16-bit grey, RGB or RGBA,
// colour in OpenCV's BGR(A) order. What it does not accept (palettes, transparency chunks,
// packed 1/2/4-bit pixels, tiled or planar TIFF, float samples, inverted grey, rotated
// orientation) it declines, and the caller hands the file to OpenCV, which reads every format.

#include <opencv2/core/mat.hpp>

#include <string>
#include <vector>

namespace microsteer::cli {

// True when `path` is a PNG or TIFF file (by its signature, not its name) whose every page
// this reader produces exactly as OpenCV would. Reads the headers only.
bool readableAsPngOrTiff(const std::string& path);

// Every page of a file for which readableAsPngOrTiff() is true (a PNG has one). Throws
// std::runtime_error naming the file and the codec's complaint for corrupt or truncated data.
std::vector<cv::Mat> readPngOrTiffPages(const std::string& path);

}  // namespace microsteer::cli
