// The front end's PNG/TIFF reader against OpenCV's: for every file it accepts, the pages are
// bit for bit what cv::imreadmulti(IMREAD_UNCHANGED) returns (depths 8 and 16, grey, colour,
// alpha, compressed and not, multi-page, and every real frame of ../shared/data); what it
// cannot reproduce it declines; corrupt data is an error that names the file.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "PngTiffReader.h"
#include "support/RealData.h"

namespace microsteer {
namespace {

namespace fs = std::filesystem;

fs::path freshFolder(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("microsteer_pngtiff_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// Noise over the whole range of the depth, so byte order and channel order both show.
cv::Mat randomImage(int type, int seed) {
    cv::Mat image(37, 53, type);  // odd sizes: no row happens to be aligned
    cv::RNG rng(seed);
    const double top = CV_MAT_DEPTH(type) == CV_16U ? 65535.0 : 255.0;
    rng.fill(image, cv::RNG::UNIFORM, 0.0, top + 1.0);
    return image;
}

void expectSameAsOpenCv(const fs::path& file) {
    SCOPED_TRACE(file.string());
    ASSERT_TRUE(cli::readableAsPngOrTiff(file.string()));
    std::vector<cv::Mat> expected;
    ASSERT_TRUE(cv::imreadmulti(file.string(), expected, cv::IMREAD_UNCHANGED));
    const std::vector<cv::Mat> got = cli::readPngOrTiffPages(file.string());
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
        ASSERT_EQ(got[i].type(), expected[i].type()) << "page " << i;
        ASSERT_EQ(got[i].size(), expected[i].size()) << "page " << i;
        EXPECT_EQ(cv::norm(got[i], expected[i], cv::NORM_INF), 0.0) << "page " << i;
    }
}

const int kTypes[] = {CV_8UC1, CV_16UC1, CV_8UC3, CV_16UC3, CV_8UC4, CV_16UC4};

TEST(PngTiffReader, PngOfEveryDepthAndChannelCountIsWhatOpenCvReads) {
    const fs::path dir = freshFolder("png");
    int seed = 1;
    for (int type : kTypes) {
        const fs::path file = dir / ("t" + std::to_string(type) + ".png");
        ASSERT_TRUE(cv::imwrite(file.string(), randomImage(type, seed++)));
        expectSameAsOpenCv(file);
    }
}

TEST(PngTiffReader, TiffGreyAndRgbCompressedOrNotIsWhatOpenCvReads) {
    const fs::path dir = freshFolder("tiff");
    int seed = 10;
    for (int type : {CV_8UC1, CV_16UC1, CV_8UC3, CV_16UC3}) {
        for (int compression : {1, 5, 32946}) {  // none, LZW, deflate
            const fs::path file =
                dir / ("t" + std::to_string(type) + "_" + std::to_string(compression) + ".tif");
            ASSERT_TRUE(cv::imwrite(file.string(), randomImage(type, seed++),
                                    {cv::IMWRITE_TIFF_COMPRESSION, compression}));
            expectSameAsOpenCv(file);
        }
    }
}

TEST(PngTiffReader, MultiPageTiffGivesEveryPageInOrder) {
    const fs::path dir = freshFolder("stack");
    std::vector<cv::Mat> pages;
    for (int i = 0; i < 4; ++i)
        pages.push_back(randomImage(CV_16UC1, 100 + i));
    const fs::path file = dir / "stack.tif";
    ASSERT_TRUE(cv::imwritemulti(file.string(), pages));
    expectSameAsOpenCv(file);
    const std::vector<cv::Mat> got = cli::readPngOrTiffPages(file.string());
    ASSERT_EQ(got.size(), 4u);
    EXPECT_EQ(cv::norm(got[3], pages[3], cv::NORM_INF), 0.0);
}

TEST(PngTiffReader, EveryRealFrameIsWhatOpenCvReads) {
    MICROSTEER_REQUIRE_REAL_DATA(data);
    int files = 0;
    for (const auto& e : fs::recursive_directory_iterator(data)) {
        const std::string ext = e.path().extension().string();
        if (ext != ".png" && ext != ".tif" && ext != ".tiff")
            continue;
        expectSameAsOpenCv(e.path());
        ++files;
    }
    EXPECT_GT(files, 0) << "no PNG or TIFF under " << data;
}

TEST(PngTiffReader, DeclinesWhatItCannotReproduce) {
    const fs::path dir = freshFolder("declined");
    // A 1-bit PNG (OpenCV expands the packed pixels), a float TIFF, a 4-channel TIFF, a JPEG
    // named .png, and a file that is not an image at all.
    cv::Mat grey = randomImage(CV_8UC1, 7);
    ASSERT_TRUE(cv::imwrite((dir / "bilevel.png").string(), grey, {cv::IMWRITE_PNG_BILEVEL, 1}));
    cv::Mat real;
    grey.convertTo(real, CV_32F, 1.0 / 255.0);
    ASSERT_TRUE(cv::imwrite((dir / "float.tif").string(), real));
    ASSERT_TRUE(cv::imwrite((dir / "bgra.tif").string(), randomImage(CV_8UC4, 8)));
    ASSERT_TRUE(cv::imwrite((dir / "photo.jpg").string(), grey));
    fs::copy_file(dir / "photo.jpg", dir / "photo-named.png");
    std::ofstream(dir / "notes.png") << "not an image\n";
    for (const char* name :
         {"bilevel.png", "float.tif", "bgra.tif", "photo-named.png", "notes.png", "absent.png"}) {
        EXPECT_FALSE(cli::readableAsPngOrTiff((dir / name).string())) << name;
    }
}

TEST(PngTiffReader, CorruptDataIsAnErrorNamingTheFile) {
    const fs::path dir = freshFolder("truncated");
    for (const char* name : {"cut.png", "cut.tif"}) {
        const fs::path file = dir / name;
        ASSERT_TRUE(cv::imwrite(file.string(), randomImage(CV_16UC1, 3),
                                {cv::IMWRITE_TIFF_COMPRESSION, 1}));
        // Keep the headers (the first 300 bytes of a PNG; a TIFF written by OpenCV keeps its
        // directory at the end, so cut its pixel data in the middle by zeroing the tail instead).
        const auto size = fs::file_size(file);
        if (std::string(name) == "cut.png") {
            fs::resize_file(file, 300);
        } else {
            std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
            f.seekp(8);
            const std::string zeros(static_cast<std::size_t>(size) - 8, '\0');
            f.write(zeros.data(), static_cast<std::streamsize>(zeros.size()));
        }
        SCOPED_TRACE(name);
        try {
            (void)cli::readPngOrTiffPages(file.string());
            ADD_FAILURE() << "no error for " << name;
        } catch (const std::runtime_error& e) {
            EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
        }
    }
}

}  // namespace
}  // namespace microsteer
