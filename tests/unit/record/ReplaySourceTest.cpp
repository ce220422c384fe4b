#include "microsteer/record/ReplaySource.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <fstream>
#include <iomanip>

#include "RecordTestSupport.h"
#include "microsteer/record/Recorder.h"

namespace microsteer::record {
namespace {

void recordRaw(const std::filesystem::path& folder, int frames, VideoFormat format) {
    RecordingSettings s;
    s.folder = folder;
    s.session_name = "run";
    s.raw_video = true;
    s.annotated_video = false;
    s.format = format;
    s.backpressure = Backpressure::WaitForRecorder;
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    for (int i = 0; i < frames; ++i) {
        RecordItem item;
        auto frame = std::make_shared<camera::Frame>(*test::syntheticFrame(i));
        // Sequence numbers with a gap and source times as the camera gave them.
        frame->source_time_s = 0.5 + i * 0.04;
        item.frame = frame;
        item.telemetry.frame_sequence = static_cast<std::uint64_t>(100 + 2 * i);
        item.telemetry.t_s = frame->source_time_s;
        ASSERT_TRUE((*rec)->submit(std::move(item)));
    }
    ASSERT_TRUE((*rec)->stop());
}

class ReplayFormat : public ::testing::TestWithParam<VideoFormat> {};

TEST_P(ReplayFormat, ReplaysARawRecordingWithItsSequenceAndTimes) {
    test::TempFolder dir("replay");
    constexpr int kFrames = 20;
    recordRaw(dir.path(), kFrames, GetParam());
    const std::string video = "run-raw" + std::string(fileExtension(GetParam()));
    auto src = openReplaySource(dir.path() / video);
    ASSERT_TRUE(src) << src.error().message;
    EXPECT_NE((*src)->describe().find(video), std::string::npos);
    for (int i = 0; i < kFrames; ++i) {
        auto f = (*src)->grab(std::chrono::milliseconds(100));
        ASSERT_TRUE(f) << "frame " << i << ": " << f.error().message;
        const camera::Frame& frame = **f;
        EXPECT_EQ(frame.image.type(), CV_8UC1) << "a grey recording replays grey";
        EXPECT_EQ(frame.sequence, static_cast<std::uint64_t>(100 + 2 * i));
        EXPECT_NEAR(frame.source_time_s, 0.5 + i * 0.04, 1e-9);
        EXPECT_NEAR(test::barColumn(frame.image), test::barColumn(test::syntheticImage(i)), 1.0);
    }
    auto end = (*src)->grab(std::chrono::milliseconds(100));
    ASSERT_FALSE(end);
    EXPECT_EQ(end.error().category, ErrorCategory::EndOfStream);
}

INSTANTIATE_TEST_SUITE_P(AllFormats, ReplayFormat,
                         ::testing::Values(VideoFormat::Mjpeg, VideoFormat::Ffv1,
                                           VideoFormat::H264),
                         [](const auto& info) { return std::string(toString(info.param)); });

TEST(ReplaySource, OpensByStemOrSidecarAndNamesAMissingVideo) {
    test::TempFolder dir("replay-open");
    recordRaw(dir.path(), 3, VideoFormat::Mjpeg);
    EXPECT_TRUE(openReplaySource(dir.path() / "run"));
    EXPECT_TRUE(openReplaySource(dir.path() / "run.json"));
    auto missing = openReplaySource(dir.path() / "other");
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().message.find("other-raw"), std::string::npos);
}

TEST(ReplaySource, PastTheEndOfTheTelemetryTimesComeFromTheVideo) {
    // A crash can leave the telemetry a few rows behind the video.
    test::TempFolder dir("replay-cut");
    recordRaw(dir.path(), 10, VideoFormat::Ffv1);
    const auto csv = dir.path() / "run-telemetry.csv";
    std::ifstream in(csv);
    std::string text, line;
    for (int i = 0; i < 1 + 7 && std::getline(in, line); ++i)
        text += line + "\n";  // the header and 7 rows
    in.close();
    std::ofstream(csv, std::ios::trunc) << text;
    auto src = openReplaySource(dir.path() / "run");
    ASSERT_TRUE(src) << src.error().message;
    for (int i = 0; i < 10; ++i) {
        auto f = (*src)->grab(std::chrono::milliseconds(100));
        ASSERT_TRUE(f) << f.error().message;
        EXPECT_NEAR((**f).source_time_s, 0.5 + i * 0.04, 0.0011) << "frame " << i;
        if (i >= 7) {
            EXPECT_EQ((**f).sequence, 112u + (i - 6)) << "counted on from the last row";
        }
    }
}

// What recordings made before the Matroska writer look like: an AVI from OpenCV's Motion-JPEG
// writer (grey frames stored as BGR), no index after a crash, one telemetry row per video
// frame and no video_written column.
TEST(ReplaySource, ReadsTheAviRecordingsOfEarlierVersions) {
    test::TempFolder dir("replay-avi");
    {
        cv::VideoWriter w((dir.path() / "old-raw.avi").string(), cv::CAP_OPENCV_MJPEG,
                          cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0, {320, 240}, true);
        ASSERT_TRUE(w.isOpened());
        cv::Mat bgr;
        for (int i = 0; i < 12; ++i) {
            cv::cvtColor(test::syntheticImage(i), bgr, cv::COLOR_GRAY2BGR);
            w.write(bgr);
        }
    }
    std::ofstream csv(dir.path() / "old-telemetry.csv");
    csv << "frame,video_frame,t_s\n" << std::setprecision(12);
    for (int i = 0; i < 12; ++i)
        csv << 40 + i << "," << i << "," << 2.0 + i / 30.0 << "\n";
    csv.close();
    std::ofstream(dir.path() / "old.json") << R"({"video":{"raw_channels":1}})";
    auto src = openReplaySource(dir.path() / "old-raw.avi");
    ASSERT_TRUE(src) << src.error().message;
    for (int i = 0; i < 12; ++i) {
        auto f = (*src)->grab(std::chrono::milliseconds(100));
        ASSERT_TRUE(f) << f.error().message;
        EXPECT_EQ((**f).image.type(), CV_8UC1);
        EXPECT_EQ((**f).sequence, static_cast<std::uint64_t>(40 + i));
        EXPECT_NEAR((**f).source_time_s, 2.0 + i / 30.0, 1e-6);
        EXPECT_NEAR(test::barColumn((**f).image), test::barColumn(test::syntheticImage(i)), 1.0);
    }
    EXPECT_FALSE((*src)->grab(std::chrono::milliseconds(100)));
}

}  // namespace
}  // namespace microsteer::record
