#include "microsteer/record/Recorder.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iterator>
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

// Every frame is written whatever the machine's speed: submit() waits for the encoders.
RecordingSettings lossless(const std::filesystem::path& folder) {
    RecordingSettings s;
    s.folder = folder;
    s.session_name = "run";
    s.backpressure = Backpressure::WaitForRecorder;
    return s;
}

void submitAll(Recorder& r, int n, cv::Size size = {320, 240}) {
    for (int i = 0; i < n; ++i)
        ASSERT_TRUE(r.submit(itemFor(i, size))) << "frame " << i << " dropped";
}

nlohmann::json readJson(const std::filesystem::path& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

TEST(Recorder, RawVideoFrameCountAndContentMatchWhatWasSent) {
    TempFolder dir("content");
    RecordingSettings s = lossless(dir.path());
    s.raw_video = true;
    s.annotated_video = true;
    auto rec = Recorder::start(s, R"({"source":{"spec":"sim"}})");
    ASSERT_TRUE(rec) << rec.error().message;
    constexpr int kFrames = 40;
    submitAll(**rec, kFrames);
    ASSERT_TRUE((*rec)->stop());
    EXPECT_EQ((*rec)->status().frames_written, static_cast<std::uint64_t>(kFrames));
    EXPECT_EQ((*rec)->status().frames_dropped, 0u);

    auto reader = VideoFileReader::open(dir.path() / "run-raw.mkv", ReadPixels::Grey8);
    ASSERT_TRUE(reader) << reader.error().message;
    cv::Mat diff;
    int n = 0;
    while (auto f = reader.value()->read()) {
        const cv::Mat sent = test::syntheticImage(n);
        cv::absdiff(f->image, sent, diff);
        // MJPEG is lossy: the mean error at quality 90 on this texture is about 1-2 grey
        // levels; 6 still catches a wrong or shifted frame (the bar moves 6 px).
        EXPECT_LT(cv::mean(diff)[0], 6.0) << "frame " << n;
        EXPECT_NEAR(test::barColumn(f->image), test::barColumn(sent), 1.0) << "frame " << n;
        ++n;
    }
    EXPECT_EQ(n, kFrames);
    EXPECT_EQ(test::decodeAll(dir.path() / "run-annotated.mkv").frames, kFrames);
}

class RecorderFormat : public ::testing::TestWithParam<VideoFormat> {};

TEST_P(RecorderFormat, WritesADecodableVideoWithTheIndexAndTheDuration) {
    TempFolder dir("format");
    RecordingSettings s = lossless(dir.path());
    s.format = GetParam();
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    submitAll(**rec, 15);
    ASSERT_TRUE((*rec)->stop());
    const auto video = dir.path() / ("run-annotated" + std::string(fileExtension(GetParam())));
    const test::Decoded d = test::decodeAll(video);
    ASSERT_TRUE(d.opened) << d.error;
    EXPECT_EQ(d.frames, 15);
    // 15 frames 1/30 s apart: the last shown at 14/30 s, for one frame interval.
    ASSERT_TRUE(d.duration_s);
    EXPECT_NEAR(*d.duration_s, 15.0 / 30.0, 0.002);
}

// The presentation times are the frames' own times: gaps stay gaps, whatever the nominal rate.
TEST_P(RecorderFormat, EachFrameIsShownAtItsCaptureTime) {
    TempFolder dir("timebase");
    RecordingSettings s = lossless(dir.path());
    s.format = GetParam();
    s.raw_video = true;
    s.annotated_video = false;
    s.container_fps = 30.0;
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    std::vector<double> times;
    double t = 12.5;  // a camera's clock does not start at 0
    for (int i = 0; i < 30; ++i) {
        // 25 fps with jitter, and a 0.6 s gap (frames lost by a live camera) after frame 14.
        t += 0.04 + (i % 3) * 0.003 + (i == 15 ? 0.6 : 0.0);
        times.push_back(t);
        RecordItem item = itemFor(i);
        auto frame = std::make_shared<camera::Frame>(*item.frame);
        frame->source_time_s = t;
        item.frame = frame;
        item.telemetry.t_s = t;
        ASSERT_TRUE((*rec)->submit(std::move(item)));
    }
    ASSERT_TRUE((*rec)->stop());
    const test::Decoded d =
        test::decodeAll(dir.path() / ("run-raw" + std::string(fileExtension(GetParam()))));
    ASSERT_EQ(d.frames, 30) << d.error;
    for (int i = 0; i < 30; ++i) {
        // Matroska stores milliseconds.
        EXPECT_NEAR(d.pts_s[i], times[i] - times[0], 0.0006) << "frame " << i;
    }
    ASSERT_TRUE(d.duration_s);
    // Plays for as long as it was recorded: the last frame at its time, for one interval.
    EXPECT_NEAR(*d.duration_s, times.back() - times.front() + 1.0 / 30.0, 0.002);
}

TEST_P(RecorderFormat, GreyFramesAreStoredAsGrey) {
    TempFolder dir("grey");
    RecordingSettings s = lossless(dir.path());
    s.format = GetParam();
    s.raw_video = true;
    s.annotated_video = false;
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    submitAll(**rec, 5);
    ASSERT_TRUE((*rec)->stop());
    const auto video = dir.path() / ("run-raw" + std::string(fileExtension(GetParam())));
    const auto sidecar = readJson(dir.path() / "run.json");
    EXPECT_EQ(sidecar.at("video").at("raw_channels"), 1);
    const std::string stored = sidecar.at("video").at("files").at(0).at("pixel_format");
    auto reader = VideoFileReader::open(video);
    ASSERT_TRUE(reader) << reader.error().message;
    switch (GetParam()) {
        case VideoFormat::Mjpeg:
            // FFmpeg's Motion-JPEG encoder has no grey mode: grey goes into the luma plane
            // with neutral chroma, and replay reads the luma.
            EXPECT_EQ(stored, "yuvj420p");
            break;
        case VideoFormat::Ffv1: {
            EXPECT_EQ(stored, "gray");
            EXPECT_TRUE(reader.value()->storesGrey());
            auto f = reader.value()->read();
            ASSERT_TRUE(f);
            ASSERT_EQ(f->image.type(), CV_8UC1);
            EXPECT_EQ(cv::norm(f->image, test::syntheticImage(0), cv::NORM_INF), 0.0)
                << "FFV1 is lossless";
            break;
        }
        case VideoFormat::H264:
            // Encoded 4:0:0 (x264's grey); FFmpeg's decoder hands it back as 4:2:0 with
            // neutral chroma.
            EXPECT_EQ(stored, "gray");
            break;
    }
}

TEST_P(RecorderFormat, ColourFramesKeepTheirColours) {
    TempFolder dir("colour");
    RecordingSettings s = lossless(dir.path());
    s.format = GetParam();
    s.raw_video = true;
    s.annotated_video = false;
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    // A colour camera's frame: grey, red, green and blue quarters.
    cv::Mat bgr(240, 320, CV_8UC3, cv::Scalar(128, 128, 128));
    bgr(cv::Rect(160, 0, 160, 120)).setTo(cv::Scalar(30, 30, 220));
    bgr(cv::Rect(0, 120, 160, 120)).setTo(cv::Scalar(40, 200, 40));
    bgr(cv::Rect(160, 120, 160, 120)).setTo(cv::Scalar(210, 50, 20));
    RecordItem item = itemFor(0);
    auto frame = std::make_shared<camera::Frame>(*item.frame);
    frame->image = bgr;
    item.frame = frame;
    ASSERT_TRUE((*rec)->submit(std::move(item)));
    ASSERT_TRUE((*rec)->stop());
    auto reader = VideoFileReader::open(
        dir.path() / ("run-raw" + std::string(fileExtension(GetParam()))), ReadPixels::Bgr8);
    ASSERT_TRUE(reader) << reader.error().message;
    auto f = reader.value()->read();
    ASSERT_TRUE(f) << f.error().message;
    ASSERT_EQ(f->image.type(), CV_8UC3);
    if (GetParam() == VideoFormat::Ffv1) {
        EXPECT_EQ(cv::norm(f->image, bgr, cv::NORM_INF), 0.0) << "FFV1 keeps BGR exactly";
    }
    for (const cv::Rect quarter : {cv::Rect(170, 10, 140, 100), cv::Rect(10, 130, 140, 100),
                                   cv::Rect(170, 130, 140, 100), cv::Rect(10, 10, 140, 100)}) {
        const cv::Scalar got = cv::mean(f->image(quarter));
        const cv::Scalar sent = cv::mean(bgr(quarter));
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(got[c], sent[c], 4.0) << "channel " << c << " of " << quarter;
    }
}

INSTANTIATE_TEST_SUITE_P(AllFormats, RecorderFormat,
                         ::testing::Values(VideoFormat::Mjpeg, VideoFormat::Ffv1,
                                           VideoFormat::H264),
                         [](const auto& info) { return std::string(toString(info.param)); });

TEST(Recorder, SixteenBitFramesStayExactInFfv1) {
    TempFolder dir("grey16");
    RecordingSettings s = lossless(dir.path());
    s.format = VideoFormat::Ffv1;
    s.raw_video = true;
    s.annotated_video = true;  // the annotated video scales them to 8 bits for watching
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    cv::Mat sent;
    test::syntheticImage(2).convertTo(sent, CV_16U, 257.0);
    sent.at<std::uint16_t>(5, 5) = 4095;  // a 12-bit camera's brightest pixel
    RecordItem item = itemFor(2);
    auto frame = std::make_shared<camera::Frame>(*item.frame);
    frame->image = sent;
    item.frame = frame;
    ASSERT_TRUE((*rec)->submit(std::move(item)));
    ASSERT_TRUE((*rec)->stop());
    auto reader = VideoFileReader::open(dir.path() / "run-raw.mkv");
    ASSERT_TRUE(reader) << reader.error().message;
    EXPECT_EQ(reader.value()->pixelFormat(), "gray16le");
    auto f = reader.value()->read();
    ASSERT_TRUE(f);
    ASSERT_EQ(f->image.type(), CV_16UC1);
    EXPECT_EQ(cv::norm(f->image, sent, cv::NORM_INF), 0.0);
    EXPECT_EQ(readJson(dir.path() / "run.json").at("video").at("raw_bits"), 16);
    EXPECT_EQ(test::decodeAll(dir.path() / "run-annotated.mkv").frames, 1);
}

TEST(Recorder, TelemetryRowsMatchFramesOneToOne) {
    TempFolder dir("telemetry");
    auto rec = Recorder::start(lossless(dir.path()), "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    constexpr int kFrames = 25;
    submitAll(**rec, kFrames);
    ASSERT_TRUE((*rec)->stop());

    auto csv = CsvTable::read(dir.path() / "run-telemetry.csv");
    ASSERT_TRUE(csv) << csv.error().message;
    ASSERT_EQ(csv->rows(), static_cast<std::size_t>(kFrames));
    const auto frame = csv->column("frame");
    const auto video_frame = csv->column("video_frame");
    const auto video_written = csv->column("video_written");
    const auto x_um = csv->column("x_um");
    const auto truth = csv->column("truth_x_um");
    ASSERT_TRUE(frame && video_frame && video_written && x_um && truth);
    for (int i = 0; i < kFrames; ++i) {
        const auto row = static_cast<std::size_t>(i);
        EXPECT_EQ(csv->number(row, *frame), i);
        EXPECT_EQ(csv->number(row, *video_frame), i);
        EXPECT_EQ(csv->number(row, *video_written), 1);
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
    RecordingSettings s = lossless(dir.path());
    s.annotated_video = false;
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    submitAll(**rec, 10);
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

TEST(Recorder, SidecarHoldsSettingsVersionAndWhatTheFilesHold) {
    TempFolder dir("sidecar");
    RecordingSettings s = lossless(dir.path());
    s.raw_video = true;
    s.source_description = "simulated microscope";
    s.calibration_json = R"({"matrix":[[1,0],[0,1]]})";
    auto rec = Recorder::start(s, R"({"control":{"mode":"adaptive"}})");
    ASSERT_TRUE(rec) << rec.error().message;
    // While recording the sidecar already exists and says it is incomplete.
    EXPECT_FALSE(readJson(dir.path() / "run.json").at("complete").get<bool>());
    submitAll(**rec, 12);
    ASSERT_TRUE((*rec)->stop());
    const auto j = readJson(dir.path() / "run.json");
    EXPECT_TRUE(j.at("complete").get<bool>());
    EXPECT_TRUE(j.at("error").is_null());
    EXPECT_EQ(j.at("software").at("version"), kVersion);
    EXPECT_EQ(j.at("settings").at("control").at("mode"), "adaptive");
    EXPECT_EQ(j.at("calibration").at("matrix").size(), 2u);
    EXPECT_EQ(j.at("source"), "simulated microscope");
    EXPECT_EQ(j.at("recording").at("backpressure"), "wait_for_recorder");
    EXPECT_EQ(j.at("statistics").at("frames_written"), 12);
    EXPECT_EQ(j.at("statistics").at("frames_dropped"), 0);
    EXPECT_EQ(j.at("statistics").at("telemetry_rows"), 12);
    // Frames 1/30 s apart in source time.
    EXPECT_NEAR(j.at("statistics").at("source_fps_mean").get<double>(), 30.0, 0.01);
    EXPECT_TRUE(j.at("simulation").get<bool>());
    const auto& videos = j.at("video").at("files");
    ASSERT_EQ(videos.size(), 2u);
    for (const auto& v : videos) {
        EXPECT_EQ(v.at("frames"), 12);
        EXPECT_EQ(v.at("codec"), "mjpeg");
        EXPECT_EQ(test::decodeAll(dir.path() / v.at("file").get<std::string>()).frames, 12);
    }
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "run.json.tmp"));
}

// Rows whose video was written, and the decoded frames of each video: they must be the same.
void expectFilesAgree(const std::filesystem::path& folder, const RecorderStatus& st) {
    auto csv = CsvTable::read(folder / "run-telemetry.csv");
    ASSERT_TRUE(csv) << csv.error().message;
    EXPECT_EQ(csv->rows(), st.telemetry_rows);
    const auto written = csv->column("video_written");
    ASSERT_TRUE(written);
    std::uint64_t rows_with_video = 0;
    for (std::size_t r = 0; r < csv->rows(); ++r)
        rows_with_video += csv->number(r, *written) == 1.0 ? 1 : 0;
    EXPECT_EQ(rows_with_video, st.frames_written);
    EXPECT_EQ(test::decodeAll(folder / "run-annotated.mkv").frames,
              static_cast<int>(st.frames_written));
    const auto sidecar = readJson(folder / "run.json");
    EXPECT_EQ(sidecar.at("statistics").at("frames_written"), st.frames_written);
    EXPECT_EQ(sidecar.at("statistics").at("frames_dropped"), st.frames_dropped);
    EXPECT_EQ(sidecar.at("statistics").at("telemetry_rows"), st.telemetry_rows);
}

TEST(Recorder, BehindALiveSourceVideoFramesAreDroppedButEveryRowIsKept) {
    TempFolder dir("drops");
    RecordingSettings s = lossless(dir.path());
    s.backpressure = Backpressure::DropVideoFrames;
    s.queue_capacity = 2;
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    // 100 large frames back to back: encoding one takes milliseconds, a submit microseconds,
    // so a queue of two must overflow; submit() must not wait.
    int refused = 0;
    for (int i = 0; i < 100; ++i)
        refused += (*rec)->submit(itemFor(i, {1280, 1024})) ? 0 : 1;
    ASSERT_TRUE((*rec)->stop());
    const auto st = (*rec)->status();
    EXPECT_GT(st.frames_dropped, 0u);
    EXPECT_EQ(st.frames_dropped, static_cast<std::uint64_t>(refused));
    EXPECT_EQ(st.frames_written + st.frames_dropped, 100u);
    EXPECT_EQ(st.telemetry_rows, 100u) << "a dropped video frame keeps its telemetry row";
    expectFilesAgree(dir.path(), st);
}

TEST(Recorder, AFreeRunningSourceWaitsForTheEncodersAndLosesNothing) {
    TempFolder dir("lossless");
    RecordingSettings s = lossless(dir.path());
    s.lossless_queue_capacity = 2;
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    submitAll(**rec, 100, {1280, 1024});
    ASSERT_TRUE((*rec)->stop());
    const auto st = (*rec)->status();
    EXPECT_EQ(st.frames_written, 100u);
    EXPECT_EQ(st.frames_dropped, 0u);
    EXPECT_EQ(st.telemetry_rows, 100u);
    std::printf("[ measured ] submit() waited %llu times, %.3f s in all\n",
                static_cast<unsigned long long>(st.waits), st.wait_s_total);
    expectFilesAgree(dir.path(), st);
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

TEST(Recorder, DiskFullOnTheTelemetryStopsTheRecordingAndTheSidecarSaysSo) {
    TempFolder dir("diskfull");
    // The telemetry file is /dev/full: every write that reaches the kernel fails with ENOSPC,
    // exactly as on a full disk.
    std::filesystem::create_symlink("/dev/full", dir.path() / "run-telemetry.csv");
    RecordingSettings s;
    s.folder = dir.path();
    s.session_name = "run";
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    const auto deadline = SteadyClock::now() + std::chrono::seconds(30);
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
    const auto j = readJson(dir.path() / "run.json");
    EXPECT_TRUE(j.at("complete").get<bool>());
    EXPECT_NE(j.at("error").get<std::string>().find("disk is full"), std::string::npos);
    EXPECT_EQ(j.at("statistics").at("telemetry_rows"), 0);
}

DeviceEvent eventWith(std::string_view operation, std::string_view text) {
    DeviceEvent e;
    e.wall_time = WallClock::now();
    e.steady_time = SteadyClock::now();
    e.device.assign("coils: tty:/dev/ttyACM0");
    e.operation.assign(operation);
    e.severity = EventSeverity::Fault;
    e.text.assign(text);
    return e;
}

std::string readText(const std::filesystem::path& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// Issue 14.6: the device events go to <stem>-events.csv beside the telemetry, as CSV (texts
// with commas and quotes quoted), and the status and the sidecar count them.
TEST(Recorder, DeviceEventsGoToTheEventsCsvBesideTheTelemetry) {
    TempFolder dir("events");
    RecordingSettings s;
    s.folder = dir.path();
    s.session_name = "run";
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    std::vector<DeviceEvent> events{
        eventWith("connect", "amplifier (v1) on /dev/ttyACM0"),
        eventWith("fault", "flags 0x1 (overcurrent): \"coil 3\", 2.1 A")};
    events[0].sequence = 1;
    events[1].sequence = 2;
    (*rec)->addEvents(events);
    for (int i = 0; i < 3; ++i)
        ASSERT_TRUE((*rec)->submit(itemFor(i)));
    ASSERT_TRUE((*rec)->stop());
    const RecorderStatus st = (*rec)->status();
    EXPECT_EQ(st.events_written, 2u);
    EXPECT_EQ(st.events_dropped, 0u);
    const std::filesystem::path file = dir.path() / "run-events.csv";
    EXPECT_NE(std::find(st.files.begin(), st.files.end(), file), st.files.end());
    const std::string text = readText(file);
    EXPECT_EQ(text.rfind("sequence,utc,steady_s,since_start_s,device,operation,severity,text,"
                         "truncated\n1,",
                         0),
              0u)
        << text;
    EXPECT_NE(
        text.find(",coils: tty:/dev/ttyACM0,connect,fault,amplifier (v1) on /dev/ttyACM0,0\n"),
        std::string::npos)
        << text;
    EXPECT_NE(text.find("\n2,"), std::string::npos) << text;
    EXPECT_NE(text.find(",\"flags 0x1 (overcurrent): \"\"coil 3\"\", 2.1 A\",0\n"),
              std::string::npos)
        << text;
    EXPECT_EQ(readJson(dir.path() / "run.json").at("statistics").at("events_written"), 2);
    // After the stop nothing more is taken, and that is counted.
    (*rec)->addEvents(events);
    EXPECT_EQ((*rec)->status().events_dropped, 2u);
}

// A full disk under the events file stops the recording as a full disk under the telemetry
// does: the error names the file, the sidecar keeps it, and the events are counted as lost.
TEST(Recorder, DiskFullOnTheEventsFileStopsTheRecordingAndSaysWhich) {
    TempFolder dir("eventsfull");
    std::filesystem::create_symlink("/dev/full", dir.path() / "run-events.csv");
    RecordingSettings s;
    s.folder = dir.path();
    s.session_name = "run";
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    const std::vector<DeviceEvent> events{eventWith("arm", "armed")};
    (*rec)->addEvents(events);
    const auto deadline = SteadyClock::now() + std::chrono::seconds(30);
    int i = 0;
    while ((*rec)->status().recording && SteadyClock::now() < deadline) {
        (void)(*rec)->submit(itemFor(i++));
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    const RecorderStatus st = (*rec)->status();
    EXPECT_FALSE(st.recording);
    ASSERT_TRUE(st.last_error);
    EXPECT_NE(st.last_error->message.find("run-events.csv"), std::string::npos)
        << st.last_error->message;
    EXPECT_NE(st.last_error->message.find("disk is full"), std::string::npos)
        << st.last_error->message;
    EXPECT_EQ(st.events_written, 0u);
    EXPECT_EQ(st.events_dropped, 1u);
    EXPECT_FALSE((*rec)->stop());
    const auto j = readJson(dir.path() / "run.json");
    EXPECT_TRUE(j.at("complete").get<bool>());
    EXPECT_NE(j.at("error").get<std::string>().find("run-events.csv"), std::string::npos);
}

TEST(Recorder, AVideoTheDiskRefusesStopsTheRecordingAndEveryFileAgrees) {
    TempFolder dir("videofull");
    std::filesystem::create_symlink("/dev/full", dir.path() / "run-annotated.mkv");
    RecordingSettings s = lossless(dir.path());
    s.raw_video = true;
    auto rec = Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    for (int i = 0; i < 20; ++i)
        (void)(*rec)->submit(itemFor(i));
    EXPECT_FALSE((*rec)->stop());
    const auto st = (*rec)->status();
    ASSERT_TRUE(st.last_error);
    EXPECT_NE(st.last_error->message.find("run-annotated.mkv"), std::string::npos)
        << st.last_error->message;
    EXPECT_NE(st.last_error->message.find("disk is full"), std::string::npos)
        << st.last_error->message;
    // The raw video could be written, but it holds what the annotated one holds: nothing.
    EXPECT_EQ(st.frames_written, 0u);
    EXPECT_EQ(test::decodeAll(dir.path() / "run-raw.mkv").frames, 0);
    // Each camera frame still has its row, saying its video was not written.
    auto csv = CsvTable::read(dir.path() / "run-telemetry.csv");
    ASSERT_TRUE(csv) << csv.error().message;
    EXPECT_EQ(csv->rows(), st.telemetry_rows);
    EXPECT_EQ(st.frames_submitted, st.telemetry_rows);
    const auto written = csv->column("video_written");
    ASSERT_TRUE(written);
    for (std::size_t r = 0; r < csv->rows(); ++r)
        EXPECT_EQ(csv->number(r, *written), 0.0) << "row " << r;
    const auto j = readJson(dir.path() / "run.json");
    EXPECT_TRUE(j.at("complete").get<bool>());
    EXPECT_NE(j.at("error").get<std::string>().find("run-annotated.mkv"), std::string::npos);
    EXPECT_EQ(j.at("statistics").at("frames_written"), 0);
}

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
    EXPECT_EQ(parseVideoFormat("mjpeg").value(), VideoFormat::Mjpeg);
    EXPECT_EQ(parseVideoFormat("mkv").value(), VideoFormat::Ffv1);
    EXPECT_EQ(parseVideoFormat("h264").value(), VideoFormat::H264);
    EXPECT_EQ(fileExtension(VideoFormat::Mjpeg), ".mkv");
    EXPECT_EQ(fileExtension(VideoFormat::H264), ".mp4");
    const auto bad = parseVideoFormat("webm");
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().message.find("webm"), std::string::npos);
    const auto avi = parseVideoFormat("avi");
    ASSERT_FALSE(avi);
    EXPECT_NE(avi.error().message.find("Matroska"), std::string::npos) << avi.error().message;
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
