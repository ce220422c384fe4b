#include "microsteer/record/Recorder.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <fstream>
#include <limits>
#include <thread>

#include "RecordTestSupport.h"
#include "microsteer/core/Version.h"
#include "microsteer/record/CsvTable.h"
#include "microsteer/record/Snapshot.h"

namespace microsteer::record {
namespace {

using test::syntheticFrame;
using test::TempFolder;

RecordItem itemFor(int i, cv::Size size = {320, 240}) {
    RecordItem item;
    item.frame = syntheticFrame(i, size);
    item.telemetry.frame_sequence = static_cast<std::uint64_t>(i);
    item.telemetry.t_s = i / 30.0;
    item.telemetry.track_state = RobotTrackState::Tracking;
    item.telemetry.robot_id = 3;
    item.telemetry.robot_um = {10.0 + i, 20.0};
    item.telemetry.robot_px = {29.0 + i, 100.0};
    item.telemetry.mode = "paper";
    item.telemetry.has_target = true;
    item.telemetry.target_um = {100.0, 20.0};
    item.telemetry.distance_to_goal_um = 90.0 - i;
    item.telemetry.has_truth = true;
    item.telemetry.truth_robot_um = {10.5 + i, 20.0};
    item.particles.push_back({static_cast<std::uint64_t>(i), 3, 29.0 + i, 100.0, 1200.0, 2.5, 0.1});
    item.particles.push_back({static_cast<std::uint64_t>(i), 7, 200.0, 50.0, 900.0, 2.4, 0.05});
    item.simulation = true;
    return item;
}

// Submits at a pace the recorder keeps up with, so nothing is dropped.
void submitPaced(Recorder& r, int n, cv::Size size = {320, 240}) {
    for (int i = 0; i < n; ++i) {
        ASSERT_TRUE(r.submit(itemFor(i, size))) << "frame " << i << " dropped";
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
}

int countFrames(const std::filesystem::path& video) {
    cv::VideoCapture cap(video.string(), cv::CAP_FFMPEG);
    int n = 0;
    cv::Mat f;
    while (cap.read(f))
        ++n;
    return n;
}

TEST(Recorder, RawVideoFrameCountAndContentMatchWhatWasSent) {
    TempFolder dir("content");
    RecordingSettings s;
    s.folder = dir.path();
    s.raw_video = true;
    s.annotated_video = true;
    s.session_name = "run";
    auto rec = Recorder::start(s, R"({"source":{"spec":"sim"}})");
    ASSERT_TRUE(rec) << rec.error().message;
    constexpr int kFrames = 40;
    submitPaced(**rec, kFrames);
    ASSERT_TRUE((*rec)->stop());
    EXPECT_EQ((*rec)->status().frames_written, static_cast<std::uint64_t>(kFrames));
    EXPECT_EQ((*rec)->status().frames_dropped, 0u);

    cv::VideoCapture cap((dir.path() / "run-raw.avi").string(), cv::CAP_FFMPEG);
    ASSERT_TRUE(cap.isOpened());
    cv::Mat decoded, grey, diff;
    int n = 0;
    while (cap.read(decoded)) {
        cv::cvtColor(decoded, grey, cv::COLOR_BGR2GRAY);
        const cv::Mat sent = test::syntheticImage(n);
        cv::absdiff(grey, sent, diff);
        // MJPEG is lossy: the mean error of FFmpeg's default quality on this texture is about
        // 1-2 grey levels; 6 still catches a wrong or shifted frame (the bar moves 6 px).
        EXPECT_LT(cv::mean(diff)[0], 6.0) << "frame " << n;
        EXPECT_NEAR(test::barColumn(grey), test::barColumn(sent), 1.0) << "frame " << n;
        ++n;
    }
    EXPECT_EQ(n, kFrames);
    EXPECT_EQ(countFrames(dir.path() / "run-annotated.avi"), kFrames);
}

TEST(Recorder, TelemetryRowsMatchFramesOneToOne) {
    TempFolder dir("telemetry");
    RecordingSettings s;
    s.folder = dir.path();
    s.session_name = "run";
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    constexpr int kFrames = 25;
    submitPaced(**rec, kFrames);
    ASSERT_TRUE((*rec)->stop());

    auto csv = CsvTable::read(dir.path() / "run-telemetry.csv");
    ASSERT_TRUE(csv) << csv.error().message;
    ASSERT_EQ(csv->rows(), static_cast<std::size_t>(kFrames));
    const auto frame = csv->column("frame");
    const auto video_frame = csv->column("video_frame");
    const auto x_um = csv->column("x_um");
    const auto truth = csv->column("truth_x_um");
    ASSERT_TRUE(frame && video_frame && x_um && truth);
    for (int i = 0; i < kFrames; ++i) {
        const auto row = static_cast<std::size_t>(i);
        EXPECT_EQ(csv->number(row, *frame), i);
        EXPECT_EQ(csv->number(row, *video_frame), i);
        EXPECT_DOUBLE_EQ(csv->number(row, *x_um), 10.0 + i);
        EXPECT_DOUBLE_EQ(csv->number(row, *truth), 10.5 + i);
    }
    for (const char* col : {"t_s", "bx_mT", "i1_cmd_A", "i6_meas_A", "target_x_um", "node_index",
                            "mode", "offset_deg", "offset_confidence", "latency_ms"}) {
        EXPECT_TRUE(csv->column(col)) << "missing column " << col;
    }
}

TEST(Recorder, TracksCsvUsesTrackpyColumnNames) {
    TempFolder dir("tracks");
    RecordingSettings s;
    s.folder = dir.path();
    s.annotated_video = false;
    s.session_name = "run";
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    submitPaced(**rec, 10);
    ASSERT_TRUE((*rec)->stop());
    std::ifstream in(dir.path() / "run-tracks.csv");
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header, "frame,particle,x,y,mass,size,ecc");
    auto csv = CsvTable::read(dir.path() / "run-tracks.csv");
    ASSERT_TRUE(csv) << csv.error().message;
    EXPECT_EQ(csv->rows(), 20u);  // two particles per frame
    EXPECT_EQ(csv->number(19, 1), 7);
}

TEST(Recorder, SidecarHoldsSettingsVersionAndEndStatistics) {
    TempFolder dir("sidecar");
    RecordingSettings s;
    s.folder = dir.path();
    s.session_name = "run";
    s.source_description = "simulated microscope";
    s.calibration_json = R"({"matrix":[[1,0],[0,1]]})";
    auto rec = Recorder::start(s, R"({"control":{"mode":"adaptive"}})");
    ASSERT_TRUE(rec) << rec.error().message;
    {
        // While recording the sidecar already exists and says it is incomplete.
        std::ifstream in(dir.path() / "run.json");
        const auto j = nlohmann::json::parse(in);
        EXPECT_FALSE(j.at("complete").get<bool>());
    }
    submitPaced(**rec, 12);
    ASSERT_TRUE((*rec)->stop());
    std::ifstream in(dir.path() / "run.json");
    const auto j = nlohmann::json::parse(in);
    EXPECT_TRUE(j.at("complete").get<bool>());
    EXPECT_EQ(j.at("software").at("version"), kVersion);
    EXPECT_EQ(j.at("settings").at("control").at("mode"), "adaptive");
    EXPECT_EQ(j.at("calibration").at("matrix").size(), 2u);
    EXPECT_EQ(j.at("source"), "simulated microscope");
    EXPECT_EQ(j.at("statistics").at("frames_written"), 12);
    EXPECT_EQ(j.at("statistics").at("frames_dropped"), 0);
    // Frames 1/30 s apart in source time.
    EXPECT_NEAR(j.at("statistics").at("source_fps_mean").get<double>(), 30.0, 0.01);
    EXPECT_TRUE(j.at("simulation").get<bool>());
}

TEST(Recorder, FullQueueDropsAndCountsInsteadOfBlocking) {
    TempFolder dir("drops");
    RecordingSettings s;
    s.folder = dir.path();
    s.session_name = "run";
    s.queue_capacity = 2;
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    // 100 large frames submitted back to back: encoding one takes milliseconds, a submit
    // microseconds, so a queue of two must overflow.
    int refused = 0;
    for (int i = 0; i < 100; ++i)
        refused += (*rec)->submit(itemFor(i, {1280, 1024})) ? 0 : 1;
    ASSERT_TRUE((*rec)->stop());
    const auto st = (*rec)->status();
    EXPECT_GT(st.frames_dropped, 0u);
    EXPECT_EQ(st.frames_dropped, static_cast<std::uint64_t>(refused));
    EXPECT_EQ(st.frames_written + st.frames_dropped, 100u);
    auto csv = CsvTable::read(dir.path() / "run-telemetry.csv");
    ASSERT_TRUE(csv);
    EXPECT_EQ(csv->rows(), st.frames_written);
    EXPECT_EQ(countFrames(dir.path() / "run-annotated.avi"), static_cast<int>(st.frames_written));
}

TEST(Recorder, UnwritableFolderIsAClearErrorNamingThePath) {
    TempFolder dir("unwritable");
    // Tests run as root, which may write anywhere: a folder below a regular file cannot exist.
    const auto file = dir.path() / "a-file";
    std::ofstream(file) << "x";
    RecordingSettings s;
    s.folder = file / "recordings";
    auto rec = Recorder::start(s, "{}");
    ASSERT_FALSE(rec);
    EXPECT_NE(rec.error().message.find(s.folder.string()), std::string::npos)
        << rec.error().message;
}

TEST(Recorder, NotEnoughFreeSpaceRefusesToStart) {
    TempFolder dir("nospace");
    RecordingSettings s;
    s.folder = dir.path();
    s.min_free_bytes = std::numeric_limits<std::uintmax_t>::max();
    auto rec = Recorder::start(s, "{}");
    ASSERT_FALSE(rec);
    EXPECT_NE(rec.error().message.find("disk full"), std::string::npos) << rec.error().message;
    EXPECT_NE(rec.error().message.find(dir.path().string()), std::string::npos);
}

TEST(Recorder, DiskFullWhileRecordingStopsTheRecordingAndTheCallerCarriesOn) {
    TempFolder dir("diskfull");
    // The telemetry file is /dev/full: every write that reaches the kernel fails with ENOSPC,
    // exactly as on a full disk.
    std::filesystem::create_symlink("/dev/full", dir.path() / "run-telemetry.csv");
    RecordingSettings s;
    s.folder = dir.path();
    s.session_name = "run";
    s.flush_interval = std::chrono::milliseconds(100);
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    const auto deadline = SteadyClock::now() + std::chrono::seconds(10);
    int i = 0;
    while ((*rec)->status().recording && SteadyClock::now() < deadline) {
        (void)(*rec)->submit(itemFor(i++));
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    const auto st = (*rec)->status();
    EXPECT_FALSE(st.recording);
    ASSERT_TRUE(st.last_error);
    EXPECT_NE(st.last_error->message.find("disk is full"), std::string::npos)
        << st.last_error->message;
    EXPECT_NE(st.last_error->message.find("run-telemetry.csv"), std::string::npos);
    EXPECT_FALSE((*rec)->submit(itemFor(i)));
    const auto stopped = (*rec)->stop();
    EXPECT_FALSE(stopped);
    std::ifstream in(dir.path() / "run.json");
    const auto j = nlohmann::json::parse(in);
    EXPECT_NE(j.at("error").get<std::string>().find("disk is full"), std::string::npos);
}

class RecorderFormat : public ::testing::TestWithParam<VideoFormat> {};

TEST_P(RecorderFormat, WritesADecodableVideo) {
    TempFolder dir("format");
    RecordingSettings s;
    s.folder = dir.path();
    s.format = GetParam();
    s.session_name = "run";
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    submitPaced(**rec, 15);
    ASSERT_TRUE((*rec)->stop());
    const auto video = dir.path() / ("run-annotated" + std::string(fileExtension(GetParam())));
    EXPECT_EQ(countFrames(video), 15);
}

INSTANTIATE_TEST_SUITE_P(AllFormats, RecorderFormat,
                         ::testing::Values(VideoFormat::MjpegAvi, VideoFormat::Ffv1Mkv,
                                           VideoFormat::H264Mp4));

TEST(Recorder, AutomaticFileNamesCarryTheStartTime) {
    TempFolder dir("names");
    RecordingSettings s;
    s.folder = dir.path();
    auto a = Recorder::start(s, "{}");
    auto b = Recorder::start(s, "{}");
    ASSERT_TRUE(a && b);
    const std::string name = (*a)->stem().filename().string();
    // microsteer-YYYYMMDD-HHMMSS
    ASSERT_GE(name.size(), 26u) << name;
    EXPECT_EQ(name.substr(0, 11), "microsteer-");
    EXPECT_NE((*a)->stem(), (*b)->stem()) << "two recordings in the same second must not collide";
}

TEST(VideoFormat, ParsesNamesAndRejectsUnknownOnes) {
    EXPECT_EQ(parseVideoFormat("mjpeg").value(), VideoFormat::MjpegAvi);
    EXPECT_EQ(parseVideoFormat("mkv").value(), VideoFormat::Ffv1Mkv);
    EXPECT_EQ(parseVideoFormat("h264").value(), VideoFormat::H264Mp4);
    const auto bad = parseVideoFormat("webm");
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().message.find("webm"), std::string::npos);
}

}  // namespace
}  // namespace microsteer::record

namespace microsteer::record {
namespace {

TEST(Snapshot, SavesThePngAndNamesAnUnwritablePath) {
    test::TempFolder dir("snapshot");
    cv::Mat bgr;
    cv::cvtColor(test::syntheticImage(3), bgr, cv::COLOR_GRAY2BGR);
    const auto png = dir.path() / "snap.png";
    ASSERT_TRUE(saveSnapshotPng(bgr, png));
    const cv::Mat back = cv::imread(png.string(), cv::IMREAD_COLOR);
    ASSERT_EQ(back.size(), bgr.size());
    EXPECT_EQ(cv::norm(back, bgr, cv::NORM_INF), 0.0) << "PNG is lossless";

    const auto file = dir.path() / "a-file";
    std::ofstream(file) << "x";
    const auto bad = saveSnapshotPng(bgr, file / "snap.png");
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().message.find((file / "snap.png").string()), std::string::npos);
}

}  // namespace
}  // namespace microsteer::record
