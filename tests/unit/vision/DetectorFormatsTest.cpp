// Frame types, regions at the border and the detect command on written images.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../../../src/cli/Commands.h"
#include "microsteer/core/GroundTruth.h"
#include "microsteer/sim/BrightFieldRenderer.h"
#include "microsteer/sim/SimulationSettings.h"
#include "microsteer/vision/BlobDetector.h"

namespace microsteer::vision {
namespace {

// One simulated bead at `p` on a 320×240 frame.
cv::Mat frameWithBead(PixelVec p) {
    sim::SimulationSettings s;
    s.width_px = 320;
    s.height_px = 240;
    sim::BrightFieldRenderer renderer(s);
    GroundTruth truth;
    ParticleTruth t;
    t.position_um = s.imageToLab().toLab(p);
    t.radius_um = 2.35;
    truth.particles.push_back(t);
    cv::Mat image;
    renderer.render(truth, image);
    return image;
}

TEST(DetectorFormats, SixteenBitAndColourGiveTheSamePosition) {
    const PixelVec truth{150.3, 110.7};
    const cv::Mat grey = frameWithBead(truth);
    cv::Mat grey16, bgr, bgra;
    grey.convertTo(grey16, CV_16U, 257.0);
    cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
    cv::cvtColor(grey, bgra, cv::COLOR_GRAY2BGRA);
    for (const cv::Mat* m : std::vector<const cv::Mat*>{&grey, &grey16, &bgr, &bgra}) {
        BlobDetector detector(DetectorSettings{});
        std::vector<Detection> dets;
        ASSERT_TRUE(detector.detect(*m, dets)) << cv::typeToString(m->type());
        ASSERT_EQ(dets.size(), 1u) << cv::typeToString(m->type());
        EXPECT_LT((dets[0].position_px - truth).norm(), 0.2) << cv::typeToString(m->type());
    }
}

TEST(DetectorFormats, ChannelChoicePicksThePlane) {
    const cv::Mat grey = frameWithBead({160.0, 120.0});
    cv::Mat flat(grey.size(), CV_8U, cv::Scalar(160));
    cv::Mat bgr;
    cv::merge(std::vector<cv::Mat>{flat, grey, flat}, bgr);  // the bead only in green
    for (Channel c : {Channel::Green, Channel::Red}) {
        DetectorSettings s;
        s.channel = c;
        BlobDetector detector(s);
        std::vector<Detection> dets;
        ASSERT_TRUE(detector.detect(bgr, dets));
        EXPECT_EQ(dets.size(), c == Channel::Green ? 1u : 0u);
    }
}

TEST(DetectorFormats, RejectsOtherTypesNamingThem) {
    BlobDetector detector(DetectorSettings{});
    std::vector<Detection> dets;
    const cv::Mat f32(100, 100, CV_32F, cv::Scalar(0.5));
    const auto r = detector.detect(f32, dets);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().category, ErrorCategory::InvalidArgument);
    EXPECT_NE(r.error().message.find("32FC1"), std::string::npos) << r.error().message;
    const cv::Mat two(100, 100, CV_8UC2, cv::Scalar(1, 2));
    EXPECT_FALSE(detector.detect(two, dets));
}

TEST(DetectorFormats, RegionAtTheBorderWorks) {
    const PixelVec truth{9.4, 230.2};  // the bead touches the left and bottom edges
    const cv::Mat image = frameWithBead(truth);
    BlobDetector detector(DetectorSettings{});
    std::vector<Detection> dets;
    ASSERT_TRUE(detector.detectInRegion(image, cv::Rect(-30, 200, 70, 70), dets));
    ASSERT_EQ(dets.size(), 1u);
    // Part of the halo is cut off, so allow more than in the open field.
    EXPECT_LT((dets[0].position_px - truth).norm(), 0.5);
}

TEST(DetectCommand, WritesCsvForWrittenImages) {
    const auto dir = std::filesystem::temp_directory_path() / "microsteer_detect_cli_test";
    std::filesystem::create_directories(dir);
    const std::vector<PixelVec> truth{{100.2, 80.6}, {101.1, 81.0}};
    for (int i = 0; i < 2; ++i) {
        const cv::Mat img = frameWithBead(truth[static_cast<std::size_t>(i)]);
        ASSERT_TRUE(cv::imwrite((dir / ("f_" + std::to_string(i) + ".png")).string(), img));
    }
    const std::string csv = (dir / "tracks.csv").string();
    std::ostringstream out, err;
    const int rc = cli::detectCommand({(dir / "f_%d.png").string(), "--polarity", "dark",
                                       "--diameter-px", "13.6", "--link", "--out", csv},
                                      out, err);
    ASSERT_EQ(rc, 0) << err.str();
    EXPECT_NE(out.str().find("2 frames"), std::string::npos) << out.str();
    std::ifstream in(csv);
    std::string header, row0, row1, extra;
    std::getline(in, header);
    std::getline(in, row0);
    std::getline(in, row1);
    EXPECT_EQ(header, "frame,particle,x,y,mass,size,ecc");
    EXPECT_EQ(row0.rfind("0,0,", 0), 0u) << row0;
    EXPECT_EQ(row1.rfind("1,0,", 0), 0u) << row1;  // the same particle, linked
    EXPECT_FALSE(std::getline(in, extra));
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace microsteer::vision
