#include "PngTiffReader.h"

#include <png.h>
#include <tiffio.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

namespace microsteer::cli {

namespace {

enum class FileKind { Png, Tiff, Other };

FileKind kindBySignature(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    unsigned char signature[8]{};
    in.read(reinterpret_cast<char*>(signature), sizeof signature);
    const auto got = in.gcount();
    if (got == 8 && png_sig_cmp(signature, 0, 8) == 0)
        return FileKind::Png;
    // "II" or "MM", then 42 (classic TIFF) or 43 (BigTIFF) in the file's byte order.
    const bool little = signature[0] == 'I' && signature[1] == 'I' && signature[3] == 0 &&
                        (signature[2] == 42 || signature[2] == 43);
    const bool big = signature[0] == 'M' && signature[1] == 'M' && signature[2] == 0 &&
                     (signature[3] == 42 || signature[3] == 43);
    return got >= 4 && (little || big) ? FileKind::Tiff : FileKind::Other;
}

[[noreturn]] void throwUnreadable(const std::string& path, const std::string& why) {
    throw std::runtime_error("cannot read image '" + path + "'" + (why.empty() ? "" : ": " + why));
}

// ---------------------------------------------------------------- PNG

struct PngHeader {
    png_uint_32 width{0};
    png_uint_32 height{0};
    int bit_depth{0};
    int color_type{0};
    int interlace{0};
    bool has_transparency_chunk{false};
};

int pngChannels(int color_type) {
    switch (color_type) {
        case PNG_COLOR_TYPE_GRAY:
            return 1;
        case PNG_COLOR_TYPE_RGB:
            return 3;
        case PNG_COLOR_TYPE_RGB_ALPHA:
            return 4;
        default:
            return 0;  // palette, grey + alpha: OpenCV turns them into BGR(A)
    }
}

// What OpenCV's PNG decoder returns unchanged for IMREAD_UNCHANGED: 8/16-bit grey, RGB, RGBA
// without a tRNS chunk (OpenCV would add an alpha channel) and without interlacing.
bool pngAccepted(const PngHeader& h) {
    return (h.bit_depth == 8 || h.bit_depth == 16) && pngChannels(h.color_type) > 0 &&
           !h.has_transparency_chunk && h.interlace == PNG_INTERLACE_NONE && h.width > 0 &&
           h.height > 0 && h.width <= 1u << 20 && h.height <= 1u << 20;
}

// libpng reports errors by longjmp; the functions that call it (readHeader, readPixels) hold
// only trivially destructible locals, so the jump skips no destructor.
class PngFile {
  public:
    explicit PngFile(const std::string& path)
        : path_(path), file_(std::fopen(path.c_str(), "rb"), &std::fclose) {
        if (!file_)
            throwUnreadable(path, std::strerror(errno));
        reader_.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, this, &PngFile::onError,
                                             &PngFile::onWarning);
        if (reader_.png)
            reader_.info = png_create_info_struct(reader_.png);
        if (!reader_.png || !reader_.info)
            throwUnreadable(path, "libpng could not allocate its reader");
        png_init_io(reader_.png, file_.get());
    }
    PngFile(const PngFile&) = delete;
    PngFile& operator=(const PngFile&) = delete;

    PngHeader header() {
        PngHeader h;
        if (!readHeader(h))
            throwUnreadable(path_, error_);
        return h;
    }

    cv::Mat pixels(const PngHeader& h) {
        const int depth = h.bit_depth == 16 ? CV_16U : CV_8U;
        cv::Mat image(static_cast<int>(h.height), static_cast<int>(h.width),
                      CV_MAKETYPE(depth, pngChannels(h.color_type)));
        if (!readPixels(h, image))
            throwUnreadable(path_, error_);
        return image;
    }

  private:
    static void onError(png_structp png, png_const_charp message) {
        auto* self = static_cast<PngFile*>(png_get_error_ptr(png));
        std::snprintf(self->error_, sizeof self->error_, "%s", message);
        png_longjmp(png, 1);
    }
    static void onWarning(png_structp, png_const_charp) {}  // as OpenCV: warnings are not errors

    bool readHeader(PngHeader& h) noexcept {
        if (setjmp(png_jmpbuf(reader_.png)))
            return false;
        png_read_info(reader_.png, reader_.info);
        h.width = png_get_image_width(reader_.png, reader_.info);
        h.height = png_get_image_height(reader_.png, reader_.info);
        h.bit_depth = png_get_bit_depth(reader_.png, reader_.info);
        h.color_type = png_get_color_type(reader_.png, reader_.info);
        h.interlace = png_get_interlace_type(reader_.png, reader_.info);
        h.has_transparency_chunk = png_get_valid(reader_.png, reader_.info, PNG_INFO_tRNS) != 0;
        return true;
    }

    bool readPixels(const PngHeader& h, cv::Mat& image) noexcept {
        if (setjmp(png_jmpbuf(reader_.png)))
            return false;
        if (h.bit_depth == 16)
            png_set_swap(reader_.png);  // PNG stores 16-bit samples big-endian
        if (h.color_type != PNG_COLOR_TYPE_GRAY)
            png_set_bgr(reader_.png);  // OpenCV's channel order
        png_read_update_info(reader_.png, reader_.info);
        for (int y = 0; y < image.rows; ++y)
            png_read_row(reader_.png, image.ptr<png_byte>(y), nullptr);
        png_read_end(reader_.png, nullptr);
        return true;
    }

    // Destroyed even when the constructor throws half way.
    struct ReadStruct {
        png_structp png{nullptr};
        png_infop info{nullptr};
        ReadStruct() = default;
        ReadStruct(const ReadStruct&) = delete;
        ReadStruct& operator=(const ReadStruct&) = delete;
        ~ReadStruct() {
            if (png)
                png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
        }
    };

    std::string path_;
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
    ReadStruct reader_;
    char error_[256]{};
};

// ---------------------------------------------------------------- TIFF

// Collects libtiff's first error for this file only (no process-wide handler is touched).
struct TiffErrors {
    std::string first;
};

int onTiffError(TIFF*, void* user_data, const char* module, const char* format, va_list args) {
    auto* errors = static_cast<TiffErrors*>(user_data);
    if (errors->first.empty()) {
        char text[256];
        std::vsnprintf(text, sizeof text, format, args);
        errors->first = std::string(module ? module : "libtiff") + ": " + text;
    }
    return 1;  // handled: nothing on stderr
}

int onTiffWarning(TIFF*, void*, const char*, const char*, va_list) {
    return 1;  // unknown private tags of camera software are common, and not errors
}

struct TiffCloser {
    void operator()(TIFF* tiff) const { TIFFClose(tiff); }
};
using TiffHandle = std::unique_ptr<TIFF, TiffCloser>;

TiffHandle openTiff(const std::string& path, TiffErrors& errors) {
    std::unique_ptr<TIFFOpenOptions, decltype(&TIFFOpenOptionsFree)> options(TIFFOpenOptionsAlloc(),
                                                                             &TIFFOpenOptionsFree);
    TIFFOpenOptionsSetErrorHandlerExtR(options.get(), &onTiffError, &errors);
    TIFFOpenOptionsSetWarningHandlerExtR(options.get(), &onTiffWarning, nullptr);
    TiffHandle tiff(TIFFOpenExt(path.c_str(), "r", options.get()));
    if (!tiff)
        throwUnreadable(path, errors.first);
    return tiff;
}

struct TiffPage {
    std::uint32_t width{0};
    std::uint32_t height{0};
    std::uint16_t samples{1};
    std::uint16_t bits{1};
};

// The current directory, when OpenCV would return it as stored: 8/16-bit unsigned grey
// (black is zero) or RGB, in strips, interleaved, top-left origin, not JPEG-compressed (OpenCV
// reads 8-bit pages through libtiff's RGBA converter, exact for these but not for JPEG's
// colour handling).
std::optional<TiffPage> acceptedTiffPage(TIFF* tiff) {
    TiffPage page;
    std::uint16_t photometric = 0, format = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG;
    std::uint16_t orientation = ORIENTATION_TOPLEFT, compression = COMPRESSION_NONE;
    if (!TIFFGetField(tiff, TIFFTAG_IMAGEWIDTH, &page.width) ||
        !TIFFGetField(tiff, TIFFTAG_IMAGELENGTH, &page.height) ||
        !TIFFGetField(tiff, TIFFTAG_PHOTOMETRIC, &photometric))
        return std::nullopt;
    TIFFGetFieldDefaulted(tiff, TIFFTAG_SAMPLESPERPIXEL, &page.samples);
    TIFFGetFieldDefaulted(tiff, TIFFTAG_BITSPERSAMPLE, &page.bits);
    TIFFGetFieldDefaulted(tiff, TIFFTAG_SAMPLEFORMAT, &format);
    TIFFGetFieldDefaulted(tiff, TIFFTAG_PLANARCONFIG, &planar);
    TIFFGetFieldDefaulted(tiff, TIFFTAG_ORIENTATION, &orientation);
    TIFFGetFieldDefaulted(tiff, TIFFTAG_COMPRESSION, &compression);
    const bool layout = !TIFFIsTiled(tiff) && planar == PLANARCONFIG_CONTIG &&
                        orientation == ORIENTATION_TOPLEFT && format == SAMPLEFORMAT_UINT;
    const bool pixels = (page.bits == 8 || page.bits == 16) &&
                        ((page.samples == 1 && photometric == PHOTOMETRIC_MINISBLACK) ||
                         (page.samples == 3 && photometric == PHOTOMETRIC_RGB));
    const bool codec = compression != COMPRESSION_JPEG && compression != COMPRESSION_OJPEG &&
                       TIFFIsCODECConfigured(compression);
    const bool size =
        page.width > 0 && page.height > 0 && page.width <= 1u << 20 && page.height <= 1u << 20;
    if (!(layout && pixels && codec && size))
        return std::nullopt;
    return page;
}

// The strips of the current directory into one image; RGB becomes OpenCV's BGR.
cv::Mat readTiffPage(TIFF* tiff, const TiffPage& page, const std::string& path,
                     const TiffErrors& errors) {
    const int depth = page.bits == 16 ? CV_16U : CV_8U;
    cv::Mat image(static_cast<int>(page.height), static_cast<int>(page.width),
                  CV_MAKETYPE(depth, page.samples));
    const std::size_t row_bytes = image.cols * image.elemSize();
    std::uint32_t rows_per_strip = page.height;
    TIFFGetFieldDefaulted(tiff, TIFFTAG_ROWSPERSTRIP, &rows_per_strip);
    rows_per_strip = std::min(std::max<std::uint32_t>(rows_per_strip, 1), page.height);
    std::vector<unsigned char> strip(static_cast<std::size_t>(TIFFStripSize(tiff)));
    for (std::uint32_t row = 0; row < page.height; row += rows_per_strip) {
        const std::uint32_t rows = std::min(rows_per_strip, page.height - row);
        const tmsize_t wanted = static_cast<tmsize_t>(rows * row_bytes);
        if (wanted > static_cast<tmsize_t>(strip.size()) ||
            TIFFReadEncodedStrip(tiff, TIFFComputeStrip(tiff, row, 0), strip.data(), wanted) <
                wanted)
            throwUnreadable(path, errors.first.empty() ? "a strip is truncated" : errors.first);
        for (std::uint32_t r = 0; r < rows; ++r)
            std::memcpy(image.ptr(static_cast<int>(row + r)), strip.data() + r * row_bytes,
                        row_bytes);
    }
    if (page.samples == 3) {
        // Swap R and B in place; the depth decides the element size.
        for (int y = 0; y < image.rows; ++y) {
            if (depth == CV_8U)
                for (auto& px : cv::Mat_<cv::Vec3b>(image.row(y)))
                    std::swap(px[0], px[2]);
            else
                for (auto& px : cv::Mat_<cv::Vec3w>(image.row(y)))
                    std::swap(px[0], px[2]);
        }
    }
    return image;
}

bool tiffReadable(const std::string& path) {
    TiffErrors errors;
    try {
        TiffHandle tiff = openTiff(path, errors);
        do {
            if (!acceptedTiffPage(tiff.get()))
                return false;
        } while (TIFFReadDirectory(tiff.get()));
        return errors.first.empty();
    } catch (const std::runtime_error&) {
        return false;  // let OpenCV try, and say what is wrong
    }
}

std::vector<cv::Mat> readTiffPages(const std::string& path) {
    TiffErrors errors;
    TiffHandle tiff = openTiff(path, errors);
    std::vector<cv::Mat> pages;
    do {
        const std::optional<TiffPage> page = acceptedTiffPage(tiff.get());
        if (!page)
            throwUnreadable(path, "a page in a layout this reader does not handle");
        pages.push_back(readTiffPage(tiff.get(), *page, path, errors));
    } while (TIFFReadDirectory(tiff.get()));
    if (!errors.first.empty())
        throwUnreadable(path, errors.first);
    return pages;
}

}  // namespace

bool readableAsPngOrTiff(const std::string& path) {
    switch (kindBySignature(path)) {
        case FileKind::Png:
            try {
                PngFile png(path);
                return pngAccepted(png.header());
            } catch (const std::runtime_error&) {
                return false;  // let OpenCV try, and say what is wrong
            }
        case FileKind::Tiff:
            return tiffReadable(path);
        case FileKind::Other:
            break;
    }
    return false;
}

std::vector<cv::Mat> readPngOrTiffPages(const std::string& path) {
    switch (kindBySignature(path)) {
        case FileKind::Png: {
            PngFile png(path);
            const PngHeader header = png.header();
            if (!pngAccepted(header))
                throwUnreadable(path, "a PNG layout this reader does not handle");
            std::vector<cv::Mat> pages;
            pages.push_back(png.pixels(header));
            return pages;
        }
        case FileKind::Tiff:
            return readTiffPages(path);
        case FileKind::Other:
            break;
    }
    throwUnreadable(path, "neither PNG nor TIFF");
}

}  // namespace microsteer::cli
