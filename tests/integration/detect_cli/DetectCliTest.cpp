// microsteer-cli detect as a user runs it: images and TIFF stacks of any bit depth, --auto
// printing the flags it chose, --polarity auto saying what it decided, microsteer recordings
// (the raw video when the sidecar names one; the annotated video with its HUD and scale bar
// masked otherwise), and run on a real video: the first frame's particles are detected.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "microsteer/core/GroundTruth.h"
#include "microsteer/sim/BrightFieldRenderer.h"
#include "microsteer/sim/SimulationSettings.h"
#include "support/RealData.h"

namespace microsteer {
namespace {

namespace fs = std::filesystem;

struct Outcome {
    int status{-1};
    std::string output;  // stdout and stderr
};

// `command_line` through the shell, stdout and stderr together.
Outcome runShell(const std::string& command_line) {
    const std::string command = command_line + " 2>&1";
    Outcome o;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe)
        return o;
    std::array<char, 4096> buffer{};
    while (fgets(buffer.data(), buffer.size(), pipe))
        o.output += buffer.data();
    const int raw = pclose(pipe);
    o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    return o;
}

Outcome runCli(const std::string& arguments) {
    return runShell(std::string(MICROSTEER_CLI_PATH) + " " + arguments);
}

struct CsvRow {
    int frame;
    double x, y;
};

// frame,[particle,]x,y,… rows; `has_particle` when the second column is the particle.
std::vector<CsvRow> readDetections(const fs::path& csv, bool has_particle) {
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    std::vector<CsvRow> rows;
    while (std::getline(in, line)) {
        std::stringstream ss(line);
        std::vector<double> v;
        std::string cell;
        while (std::getline(ss, cell, ','))
            v.push_back(cell.empty() ? 0.0 : std::stod(cell));
        const std::size_t x = has_particle ? 2 : 1;
        rows.push_back({static_cast<int>(v[0]), v[x], v[x + 1]});
    }
    return rows;
}

fs::path freshFolder(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("microsteer_detect_cli_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// Simulated beads at `points` on a 320×240 frame.
cv::Mat beadsAt(const std::vector<PixelVec>& points) {
    sim::SimulationSettings s;
    s.width_px = 320;
    s.height_px = 240;
    sim::BrightFieldRenderer renderer(s);
    GroundTruth truth;
    for (const PixelVec& p : points) {
        ParticleTruth t;
        t.position_um = s.imageToLab().toLab(p);
        t.radius_um = 2.35;
        truth.particles.push_back(t);
    }
    cv::Mat image;
    renderer.render(truth, image);
    return image;
}

TEST(DetectCli, WritesLinkedCsvForWrittenImages) {
    const fs::path dir = freshFolder("images");
    const std::vector<PixelVec> truth{{100.2, 80.6}, {101.1, 81.0}};
    for (int i = 0; i < 2; ++i) {
        const cv::Mat img = beadsAt({truth[static_cast<std::size_t>(i)]});
        ASSERT_TRUE(cv::imwrite((dir / ("f_" + std::to_string(i) + ".png")).string(), img));
    }
    const fs::path csv = dir / "tracks.csv";
    const Outcome o = runCli((dir / "f_%d.png").string() + " --link --out " + csv.string());
    // detect is the first word of the command line.
    ASSERT_EQ(o.status, 2) << o.output;  // no command given: usage error
    const Outcome d =
        runCli("detect " + (dir / "f_%d.png").string() + " --link --out " + csv.string());
    ASSERT_EQ(d.status, 0) << d.output;
    EXPECT_NE(d.output.find("2 frames"), std::string::npos) << d.output;
    std::ifstream in(csv);
    std::string header, row0, row1, extra;
    std::getline(in, header);
    std::getline(in, row0);
    std::getline(in, row1);
    EXPECT_EQ(header, "frame,particle,x,y,mass,size,ecc");
    EXPECT_EQ(row0.rfind("0,0,", 0), 0u) << row0;
    EXPECT_EQ(row1.rfind("1,0,", 0), 0u) << row1;  // the same particle, linked
    EXPECT_FALSE(std::getline(in, extra));
}

TEST(DetectCli, PolarityAutoSaysWhatItChose) {
    const fs::path dir = freshFolder("polarity");
    for (int i = 0; i < 3; ++i) {
        cv::Mat img = beadsAt({{80.0 + i, 90.0}, {200.0, 150.0 - i}});
        cv::bitwise_not(img, img);  // bright beads
        ASSERT_TRUE(cv::imwrite((dir / ("b_" + std::to_string(i) + ".png")).string(), img));
    }
    const Outcome o = runCli("detect " + (dir / "b_%d.png").string() +
                             " --polarity auto --quiet --out " + (dir / "out.csv").string());
    ASSERT_EQ(o.status, 0) << o.output;
    EXPECT_NE(o.output.find("polarity auto: bright on frame 0"), std::string::npos) << o.output;
    EXPECT_NE(o.output.find("polarity auto: dark on 0 frames, bright on 3"), std::string::npos)
        << o.output;
    EXPECT_EQ(readDetections(dir / "out.csv", false).size(), 6u);
}

TEST(DetectCli, AutoPrintsTheFlagsItChoseAndGivenFlagsOverrideThem) {
    const fs::path dir = freshFolder("auto");
    std::vector<PixelVec> beads;
    for (int i = 0; i < 8; ++i)
        beads.push_back({40.0 + 35.0 * i + 0.3 * i, 60.0 + 15.0 * (i % 3)});
    ASSERT_TRUE(cv::imwrite((dir / "a_0.png").string(), beadsAt(beads)));
    const Outcome o = runCli("detect " + (dir / "a_0.png").string() + " --auto --out " +
                             (dir / "out.csv").string());
    ASSERT_EQ(o.status, 0) << o.output;
    EXPECT_NE(o.output.find("--auto from frame 0: --channel gray --polarity dark --diameter-px"),
              std::string::npos)
        << o.output;
    EXPECT_EQ(readDetections(dir / "out.csv", false).size(), beads.size());
    const Outcome c = runCli("detect " + (dir / "a_0.png").string() +
                             " --auto --refine centroid --out " + (dir / "out2.csv").string());
    ASSERT_EQ(c.status, 0) << c.output;
    EXPECT_NE(c.output.find("settings (with the flags given):"), std::string::npos) << c.output;
    EXPECT_NE(c.output.find("--refine centroid"), std::string::npos) << c.output;
}

TEST(DetectCli, SixteenBitTiffStackOfTwelveBitData) {
    // The frames: 12-bit data in 16 bits, background ≈ 500 counts, bright particles
    // ≈ 60 counts above it; a three-page TIFF.
    const fs::path dir = freshFolder("tiff");
    std::vector<cv::Mat> pages;
    const int spots = 12;
    for (int page = 0; page < 3; ++page) {
        cv::Mat f(240, 320, CV_32F, cv::Scalar(500.0));
        for (int i = 0; i < spots; ++i) {
            const cv::Point2d c(30.0 + (i % 6) * 50.0 + 0.2 * page, 50.0 + (i / 6) * 110.0);
            for (int y = static_cast<int>(c.y) - 8; y <= static_cast<int>(c.y) + 8; ++y)
                for (int x = static_cast<int>(c.x) - 8; x <= static_cast<int>(c.x) + 8; ++x)
                    f.at<float>(y, x) += static_cast<float>(
                        60.0 * std::exp(-((x - c.x) * (x - c.x) + (y - c.y) * (y - c.y)) / 3.0));
        }
        cv::Mat noise(f.size(), CV_32F);
        cv::RNG(page + 1).fill(noise, cv::RNG::NORMAL, 0.0, 4.0);
        f += noise;
        cv::Mat sixteen;
        f.convertTo(sixteen, CV_16U);
        pages.push_back(sixteen);
    }
    const fs::path tiff = dir / "stack.tif";
    ASSERT_TRUE(cv::imwritemulti(tiff.string(), pages));
    const Outcome o =
        runCli("detect " + tiff.string() + " --auto --out " + (dir / "out.csv").string());
    ASSERT_EQ(o.status, 0) << o.output;
    EXPECT_NE(o.output.find("--polarity bright"), std::string::npos) << o.output;
    EXPECT_NE(o.output.find("3 frames"), std::string::npos) << o.output;
    EXPECT_EQ(readDetections(dir / "out.csv", false).size(), 3u * spots) << o.output;
}

fs::path sidecarIn(const fs::path& folder) {
    for (const auto& e : fs::directory_iterator(folder)) {
        if (e.path().extension() == ".json")
            return e.path();
    }
    return {};
}

// Detections whose centre lies in the top 60 rows or the bottom-left scale-bar corner.
int inOverlayCorners(const std::vector<CsvRow>& rows, cv::Size size) {
    int n = 0;
    for (const CsvRow& r : rows) {
        if (r.y < 60.0 || (r.y > size.height - 60.0 && r.x < size.width / 5.0 + 40.0))
            ++n;
    }
    return n;
}

TEST(DetectCli, RecordingWithRawVideoIsTrackedFromIt) {
    const fs::path dir = freshFolder("raw_recording");
    ASSERT_EQ(runCli("run --frames 15 --seed 2 --record " + dir.string() + " --raw").status, 0);
    const fs::path sidecar = sidecarIn(dir);
    ASSERT_FALSE(sidecar.empty());
    const Outcome o =
        runCli("detect " + sidecar.string() + " --quiet --out " + (dir / "out.csv").string());
    ASSERT_EQ(o.status, 0) << o.output;
    EXPECT_NE(o.output.find("the sidecar names its raw video"), std::string::npos) << o.output;
    EXPECT_NE(o.output.find("-raw."), std::string::npos) << o.output;
    const auto rows = readDetections(dir / "out.csv", false);
    EXPECT_GE(rows.size(), 15u * 5u);  // the robot and its distractors, every frame
    EXPECT_EQ(inOverlayCorners(rows, {1280, 1024}), 0);
}

TEST(DetectCli, AnnotatedOnlyRecordingHasItsHudAndScaleBarMasked) {
    const fs::path dir = freshFolder("annotated_recording");
    ASSERT_EQ(runCli("run --frames 15 --seed 2 --record " + dir.string()).status, 0);
    const fs::path sidecar = sidecarIn(dir);
    ASSERT_FALSE(sidecar.empty());
    fs::path annotated;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (e.path().stem().string().ends_with("-annotated"))
            annotated = e.path();
    }
    ASSERT_FALSE(annotated.empty());
    // The same video without its sidecar: the burned-in text is taken for particles.
    const fs::path bare = dir / ("bare" + annotated.extension().string());
    fs::copy_file(annotated, bare);
    const Outcome plain =
        runCli("detect " + bare.string() + " --quiet --out " + (dir / "plain.csv").string());
    ASSERT_EQ(plain.status, 0) << plain.output;
    const int plain_in_corners =
        inOverlayCorners(readDetections(dir / "plain.csv", false), {1280, 1024});
    EXPECT_GT(plain_in_corners, 0) << "the HUD should produce false detections when not masked";
    const Outcome o =
        runCli("detect " + sidecar.string() + " --quiet --out " + (dir / "out.csv").string());
    ASSERT_EQ(o.status, 0) << o.output;
    EXPECT_NE(o.output.find("no raw video, tracking the annotated video"), std::string::npos)
        << o.output;
    EXPECT_NE(o.output.find("the HUD and the scale bar masked"), std::string::npos) << o.output;
    const auto rows = readDetections(dir / "out.csv", false);
    EXPECT_GE(rows.size(), 15u * 5u);
    // The top corners are HUD only in this scene; no robot was near the scale bar.
    EXPECT_EQ(inOverlayCorners(rows, {1280, 1024}), 0) << "plain: " << plain_in_corners;
}

// The complaint: a real video opened as a user would showed no detection at all.
TEST(DetectCli, RunOnRealDataDetectsTheFirstFramesParticles) {
    MICROSTEER_REQUIRE_REAL_DATA(data);
    struct Case {
        std::string source;
        double um_per_px;
        std::size_t at_least;  // particles in the first frame (trackpy finds ≈105, 5, ≈580)
        const char* polarity;
    };
    for (const Case& c : {
             Case{"file:" + (data / "fluorescent_colloids" / "fluorescent_colloids.avi").string(),
                  0.2, 90, "bright"},
             Case{"images:" + (data / "brightfield" / "bf_%04d.png").string(), 0.1519, 5, "bright"},
             Case{"images:" + (data / "bulk_water" / "bulk_water_%03d.png").string(), 1.0 / 2.85,
                  500, "dark"},
         }) {
        const fs::path dir = freshFolder("real_run");
        const Outcome o = runCli("run --source " + c.source + " --um-per-px " +
                                 std::to_string(c.um_per_px) + " --frames 2 --log " + dir.string() +
                                 " --snapshot " + (dir / "shot.png").string());
        ASSERT_EQ(o.status, 0) << o.output;
        EXPECT_NE(o.output.find("tracking: detector settings estimated from the first frame"),
                  std::string::npos)
            << o.output;
        EXPECT_NE(o.output.find(std::string("--polarity ") + c.polarity), std::string::npos)
            << o.output;
        fs::path tracks;
        for (const auto& e : fs::directory_iterator(dir)) {
            if (e.path().string().ends_with("-tracks.csv"))
                tracks = e.path();
        }
        ASSERT_FALSE(tracks.empty()) << o.output;
        std::size_t first_frame = 0;
        const auto rows = readDetections(tracks, true);
        const int first = rows.empty() ? -1 : rows.front().frame;
        for (const CsvRow& r : rows)
            first_frame += r.frame == first ? 1 : 0;
        EXPECT_GE(first_frame, c.at_least) << c.source;
        EXPECT_TRUE(fs::exists(dir / "shot.png"));
    }
}

// --- the front end (microsteer-cli) and the full executable (microsteer-cli-full) ---

// The shared libraries the dynamic loader maps for `executable` (ldd's own mechanism).
std::string librariesLoadedBy(const std::string& executable) {
    return runShell("LD_TRACE_LOADED_OBJECTS=1 " + executable).output;
}

TEST(DetectCli, FrontEndStartsWithoutCodecVideoOrDeviceLibraries) {
    const std::string front = librariesLoadedBy(MICROSTEER_CLI_PATH);
    const std::string full = librariesLoadedBy(MICROSTEER_CLI_FULL_PATH);
    for (const char* heavy : {"libopencv_imgcodecs", "libopencv_videoio", "libaravis", "libusb-1.0",
                              "libgdal", "libavcodec", "libgstreamer"}) {
        EXPECT_EQ(front.find(heavy), std::string::npos) << heavy << " in\n" << front;
    }
    // The method sees what is there: the full executable maps them, the front its own codecs.
    EXPECT_NE(full.find("libopencv_imgcodecs"), std::string::npos) << full;
    EXPECT_NE(full.find("libopencv_videoio"), std::string::npos) << full;
    EXPECT_NE(front.find("libpng16"), std::string::npos) << front;
    EXPECT_NE(front.find("libtiff"), std::string::npos) << front;
}

TEST(DetectCli, FrontEndAndFullExecutableWriteTheSameCsv) {
    const fs::path dir = freshFolder("same_csv");
    for (int i = 0; i < 3; ++i) {
        const cv::Mat img = beadsAt({{60.0 + 2.0 * i, 50.0}, {200.3, 150.7 - i}, {250.0, 60.0}});
        ASSERT_TRUE(cv::imwrite((dir / ("f_" + std::to_string(i) + ".png")).string(), img));
    }
    const std::string args = " detect " + (dir / "f_%d.png").string() + " --link --out ";
    const Outcome front =
        runShell(std::string(MICROSTEER_CLI_PATH) + args + (dir / "front.csv").string());
    const Outcome full =
        runShell(std::string(MICROSTEER_CLI_FULL_PATH) + args + (dir / "full.csv").string());
    ASSERT_EQ(front.status, 0) << front.output;
    ASSERT_EQ(full.status, 0) << full.output;
    std::ifstream a(dir / "front.csv"), b(dir / "full.csv");
    const std::string front_csv((std::istreambuf_iterator<char>(a)), {});
    const std::string full_csv((std::istreambuf_iterator<char>(b)), {});
    EXPECT_EQ(front_csv, full_csv);
    EXPECT_EQ(readDetections(dir / "front.csv", true).size(), 9u) << front_csv;
}

TEST(DetectCli, FormatsTheFrontEndDeclinesAreReadByTheFullExecutable) {
    // A JPEG and a 1-bit PNG: the front end does not decode them, the full executable does.
    const fs::path dir = freshFolder("declined");
    const cv::Mat img = beadsAt({{80.0, 60.0}, {240.0, 180.0}});
    ASSERT_TRUE(cv::imwrite((dir / "beads.jpg").string(), img, {cv::IMWRITE_JPEG_QUALITY, 98}));
    const Outcome jpeg =
        runCli("detect " + (dir / "beads.jpg").string() + " --out " + (dir / "j.csv").string());
    ASSERT_EQ(jpeg.status, 0) << jpeg.output;
    EXPECT_EQ(readDetections(dir / "j.csv", false).size(), 2u) << jpeg.output;
    ASSERT_TRUE(cv::imwrite((dir / "mask.png").string(), img, {cv::IMWRITE_PNG_BILEVEL, 1}));
    const Outcome bilevel =
        runCli("detect " + (dir / "mask.png").string() + " --out " + (dir / "b.csv").string());
    EXPECT_EQ(bilevel.status, 0) << bilevel.output;
    EXPECT_NE(bilevel.output.find("1 frames"), std::string::npos) << bilevel.output;
}

TEST(DetectCli, FrontEndWithoutTheFullExecutableSaysWhereItBelongs) {
    const fs::path dir = freshFolder("alone");
    fs::copy_file(MICROSTEER_CLI_PATH, dir / "microsteer-cli");
    const std::string alone = (dir / "microsteer-cli").string();
    const Outcome run = runShell(alone + " run --help");
    EXPECT_EQ(run.status, 1) << run.output;
    EXPECT_NE(run.output.find((dir / "microsteer-cli-full").string()), std::string::npos)
        << run.output;
    // What the front end does itself still works.
    const Outcome help = runShell(alone + " detect --help");
    EXPECT_EQ(help.status, 0) << help.output;
    EXPECT_NE(help.output.find("--polarity"), std::string::npos) << help.output;
}

}  // namespace
}  // namespace microsteer
