// Against Aravis's built-in simulated camera (the "Fake" interface): no hardware, no network.

#include "microsteer/camera/GenicamSource.h"

#include <gtest/gtest.h>

#include <arv.h>

#include <opencv2/core.hpp>
#include <thread>

#include "microsteer/camera/GenicamDeviceInfo.h"

namespace microsteer::camera {
namespace {

using std::chrono::milliseconds;

std::unique_ptr<GenicamSource> openFake(const GenicamSettings& settings = {}) {
    auto source = GenicamSource::open("fake", settings);
    if (!source.ok()) {
        ADD_FAILURE() << source.error().message;
        return nullptr;
    }
    return std::move(source).value();
}

TEST(GenicamSource, FakeCameraIsListed) {
    const auto devices = camera::listGenicamCameras(true);
    bool found = false;
    for (const auto& d : devices)
        found = found || d.protocol == "Fake";
    EXPECT_TRUE(found);
}

TEST(GenicamSource, SetsAndReadsBackExposureGainRoiAndPixelFormat) {
    auto cam = openFake();
    ASSERT_TRUE(cam);
    auto exposure = cam->setExposure_us(20'000.0);
    ASSERT_TRUE(exposure.ok()) << exposure.error().message;
    // The fake camera stores whole microseconds.
    EXPECT_NEAR(*exposure, 20'000.0, 1.0);

    auto gain = cam->setGain_dB(3.0);
    ASSERT_TRUE(gain.ok()) << gain.error().message;
    EXPECT_NEAR(*gain, 3.0, 1e-6);

    auto roi = cam->setRoi({16, 32, 256, 128});
    ASSERT_TRUE(roi.ok()) << roi.error().message;
    EXPECT_EQ(*roi, (GenicamRoi{16, 32, 256, 128}));

    auto format = cam->setPixelFormat("Mono16");
    ASSERT_TRUE(format.ok()) << format.error().message;
    EXPECT_EQ(*format, "Mono16");

    const GenicamAppliedSettings s = cam->settings();
    EXPECT_NEAR(s.exposure_us, 20'000.0, 1.0);
    EXPECT_NEAR(s.gain_dB, 3.0, 1e-6);
    EXPECT_EQ(s.roi, (GenicamRoi{16, 32, 256, 128}));
    EXPECT_EQ(s.pixel_format, "Mono16");

    // Streaming restarted with the new payload: 16-bit frames of the new size.
    auto frame = cam->grab(milliseconds(3000));
    ASSERT_TRUE(frame.ok()) << frame.error().message;
    EXPECT_EQ((*frame)->image.type(), CV_16UC1);
    EXPECT_EQ((*frame)->image.size(), cv::Size(256, 128));
}

TEST(GenicamSource, BayerIsConvertedToBgr) {
    GenicamSettings settings;
    settings.pixel_format = "BayerRG8";
    settings.roi = GenicamRoi{0, 0, 64, 64};
    auto cam = openFake(settings);
    ASSERT_TRUE(cam);
    auto frame = cam->grab(milliseconds(3000));
    ASSERT_TRUE(frame.ok()) << frame.error().message;
    EXPECT_EQ((*frame)->image.type(), CV_8UC3);
    EXPECT_EQ((*frame)->image.size(), cv::Size(64, 64));
}

TEST(GenicamSource, BinningWhereOffered) {
    auto cam = openFake();
    ASSERT_TRUE(cam);
    auto binning = cam->setBinning(2);
    ASSERT_TRUE(binning.ok()) << binning.error().message;
    EXPECT_EQ(*binning, 2);
    EXPECT_EQ(cam->settings().binning_x, 2);
}

TEST(GenicamSource, Streams200FramesWithIncreasingIdsAndTimestamps) {
    GenicamSettings settings;
    settings.roi = GenicamRoi{0, 0, 128, 128};
    settings.frame_rate_fps = 250.0;  // 200 frames in under a second
    auto cam = openFake(settings);
    ASSERT_TRUE(cam);
    ASSERT_TRUE(cam->nominalFps());
    EXPECT_NEAR(*cam->nominalFps(), 250.0, 1e-6);
    FramePtr previous;
    for (int i = 0; i < 200; ++i) {
        auto frame = cam->grab(milliseconds(3000));
        ASSERT_TRUE(frame.ok()) << "frame " << i << ": " << frame.error().message;
        const Frame& f = **frame;
        EXPECT_EQ(f.image.size(), cv::Size(128, 128));
        // The mapped exposure time can never be later than the arrival it is derived from.
        EXPECT_LE(f.capture_time, f.arrival_time);
        if (previous) {
            EXPECT_GT(f.sequence, previous->sequence);
            EXPECT_GT(f.capture_time, previous->capture_time);
            EXPECT_GT(f.arrival_time, previous->arrival_time);
            EXPECT_GT(f.source_time_s, previous->source_time_s);
        }
        previous = *frame;
    }
}

TEST(GenicamSource, SlowConsumerGetsTheNewestFrameAndDropsAreCounted) {
    GenicamSettings settings;
    settings.roi = GenicamRoi{0, 0, 64, 64};
    settings.frame_rate_fps = 200.0;
    auto cam = openFake(settings);
    ASSERT_TRUE(cam);
    auto first = cam->grab(milliseconds(3000));
    ASSERT_TRUE(first.ok()) << first.error().message;
    constexpr int kGrabs = 5;
    FramePtr last = *first;
    for (int i = 0; i < kGrabs; ++i) {
        // Be a slow consumer: wait until the camera has delivered (and the source has dropped)
        // at least three frames we did not take. Waiting on the count, not on a time, keeps
        // this exact on a loaded machine; the deadline only catches a camera that stopped.
        const std::uint64_t dropped_before = cam->droppedFrames();
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
        while (cam->droppedFrames() < dropped_before + 3 &&
               std::chrono::steady_clock::now() < deadline)
            std::this_thread::sleep_for(milliseconds(5));
        ASSERT_GE(cam->droppedFrames(), dropped_before + 3) << "the fake camera stopped";
        auto frame = cam->grab(milliseconds(3000));
        ASSERT_TRUE(frame.ok()) << frame.error().message;
        // A FIFO would hand us the very next frame; the newest is at least three later.
        EXPECT_GT((*frame)->sequence, last->sequence + 3);
        last = *frame;
    }
    const std::uint64_t skipped = last->sequence - (*first)->sequence - kGrabs;
    // Every frame we did not receive between the first and the last is counted as dropped.
    EXPECT_GE(cam->droppedFrames(), skipped);
}

// A push source: attached to a consumer's slot (the loop's), its capture thread publishes
// there directly; the source's own slot, and its grab(), are out of the way.
TEST(GenicamSource, AnAttachedCameraPublishesStraightIntoTheConsumersSlot) {
    GenicamSettings settings;
    settings.roi = GenicamRoi{0, 0, 64, 64};
    settings.frame_rate_fps = 200.0;
    auto cam = openFake(settings);
    ASSERT_TRUE(cam);
    auto slot = std::make_shared<LatestFrameSlot>();
    ASSERT_TRUE(cam->attach(slot));
    FramePtr previous;
    for (int i = 0; i < 20; ++i) {
        const LatestFrameSlot::Taken taken = slot->take(milliseconds(3000));
        ASSERT_TRUE(taken.frame) << "frame " << i;
        EXPECT_EQ(taken.frame->image.size(), cv::Size(64, 64));
        EXPECT_GE(taken.available_at, taken.frame->arrival_time);
        if (previous) {
            EXPECT_GT(taken.frame->sequence, previous->sequence);
        }
        previous = taken.frame;
    }
    EXPECT_GE(slot->published(), 20u);
    // A slow consumer: frames replaced untaken are counted by the consumer's slot, not again
    // by the source.
    const std::uint64_t source_drops = cam->droppedFrames() - cam->incompleteOrMissedFrames();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (slot->dropped() < 3 && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(milliseconds(5));
    ASSERT_GE(slot->dropped(), 3u) << "the fake camera stopped";
    EXPECT_EQ(cam->droppedFrames() - cam->incompleteOrMissedFrames(), source_drops);
    // grab() still answers, from the same slot.
    auto grabbed = cam->grab(milliseconds(3000));
    ASSERT_TRUE(grabbed.ok()) << grabbed.error().message;
}

TEST(GenicamSource, UnknownFeatureNamesIt) {
    auto cam = openFake();
    ASSERT_TRUE(cam);
    auto r = cam->setFeature("NoSuchFeatureXyz", 1.0);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().category, ErrorCategory::InvalidArgument);
    EXPECT_NE(r.error().message.find("NoSuchFeatureXyz"), std::string::npos);
}

TEST(GenicamSource, OutOfRangeValuesNameTheFeatureAndRange) {
    auto cam = openFake();
    ASSERT_TRUE(cam);
    const double before = cam->settings().exposure_us;
    auto exposure = cam->setExposure_us(1e12);
    ASSERT_FALSE(exposure.ok());
    EXPECT_EQ(exposure.error().category, ErrorCategory::InvalidArgument);
    EXPECT_NE(exposure.error().message.find("ExposureTime"), std::string::npos);
    EXPECT_NE(exposure.error().message.find("out of range ["), std::string::npos)
        << exposure.error().message;
    EXPECT_DOUBLE_EQ(cam->settings().exposure_us, before);  // nothing was written

    auto gain = cam->setGain_dB(-50.0);
    ASSERT_FALSE(gain.ok());
    EXPECT_NE(gain.error().message.find("Gain"), std::string::npos);

    ASSERT_TRUE(cam->setRoi({8, 8, 64, 64}).ok());
    auto roi = cam->setRoi({0, 0, 100'000, 64});
    ASSERT_FALSE(roi.ok());
    EXPECT_NE(roi.error().message.find("Width"), std::string::npos);
    EXPECT_EQ(cam->settings().roi, (GenicamRoi{8, 8, 64, 64}));  // left as it was

    auto generic = cam->setFeature("ExposureTime", -1.0);
    ASSERT_FALSE(generic.ok());
    EXPECT_NE(generic.error().message.find("ExposureTime"), std::string::npos);

    auto format = cam->setPixelFormat("YUV422_8");
    ASSERT_FALSE(format.ok());
    EXPECT_NE(format.error().message.find("Mono8"), std::string::npos);  // lists what it offers

    // The source still streams after refused settings.
    EXPECT_TRUE(cam->grab(milliseconds(3000)).ok());
}

TEST(GenicamSource, DeviceThatDoesNotExistIsAnErrorNamingIt) {
    auto source = GenicamSource::open("NoVendor-NoModel-000000");
    ASSERT_FALSE(source.ok());
    EXPECT_EQ(source.error().category, ErrorCategory::Disconnected);
    EXPECT_NE(source.error().message.find("NoVendor-NoModel-000000"), std::string::npos);
}

TEST(GenicamSource, CanBeReopenedAfterClosing) {
    for (int round = 0; round < 2; ++round) {
        auto cam = openFake();
        ASSERT_TRUE(cam);
        EXPECT_TRUE(cam->grab(milliseconds(3000)).ok()) << "round " << round;
    }
}

// Aravis's GigE Vision fake camera, served in this process on the loopback interface: a real
// network camera that the test can "unplug" by destroying it.
struct GvFakeCamera {
    struct Unref {
        void operator()(ArvGvFakeCamera* c) const { g_object_unref(c); }
    };
    std::unique_ptr<ArvGvFakeCamera, Unref> camera{arv_gv_fake_camera_new("127.0.0.1", "GV01")};
    bool running() const { return camera && arv_gv_fake_camera_is_running(camera.get()); }
};

TEST(GenicamSource, UnplugIsDisconnectedAndTheCameraCanBeReopened) {
    auto plugged = std::make_unique<GvFakeCamera>();
    if (!plugged->running()) {
        GTEST_SKIP() << "cannot serve a GigE fake camera on 127.0.0.1:3956 (port in use?)";
    }
    auto cam = GenicamSource::open("127.0.0.1");
    ASSERT_TRUE(cam.ok()) << cam.error().message;
    ASSERT_TRUE((*cam)->grab(milliseconds(3000)).ok());

    plugged.reset();  // unplug
    // Detection: 1.5 s without buffers, then a register read that times out (~2.5 s); the
    // GigE heartbeat's control-lost comes later still. 30 s only bounds a hang.
    const auto deadline = SteadyClock::now() + std::chrono::seconds(30);
    std::optional<Error> error;
    while (SteadyClock::now() < deadline) {
        auto frame = (*cam)->grab(milliseconds(500));
        if (frame.ok())
            continue;  // frames already in flight
        if (frame.error().category == ErrorCategory::Timeout)
            continue;
        error = frame.error();
        break;
    }
    ASSERT_TRUE(error) << "no Disconnected within 30 s";
    EXPECT_EQ(error->category, ErrorCategory::Disconnected) << error->message;
    EXPECT_NE(error->message.find("127.0.0.1"), std::string::npos) << error->message;
    // It stays disconnected.
    EXPECT_EQ((*cam)->grab(milliseconds(10)).error().category, ErrorCategory::Disconnected);
    // Release the old control channel (Aravis waits out its register timeouts: ~7 s).
    cam = makeError(ErrorCategory::Fatal, "closed");

    plugged = std::make_unique<GvFakeCamera>();  // plugged back in
    ASSERT_TRUE(plugged->running());
    auto again = GenicamSource::open("127.0.0.1");
    ASSERT_TRUE(again.ok()) << again.error().message;
    EXPECT_TRUE((*again)->grab(milliseconds(3000)).ok());
}

}  // namespace
}  // namespace microsteer::camera
