#include "microsteer/camera/OpenCvCameraSource.h"

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <utility>

#include "PushFrameTarget.h"

namespace microsteer::camera {

namespace {

std::string deviceName(const OpenCvCameraSource::Device& device) {
    if (const int* index = std::get_if<int>(&device)) {
        return "OpenCV camera " + std::to_string(*index);
    }
    return "OpenCV camera '" + std::get<std::string>(device) + "'";
}

// After this many failed reads in a row the camera is taken as gone.
constexpr int kFailedReadsUntilDisconnected = 10;
// How long the destructor waits for a read to return before it leaves the thread behind.
constexpr std::chrono::milliseconds kJoinTimeout{1000};

}  // namespace

struct OpenCvCameraSource::Capture {
    Capture(std::string n, cv::VideoCapture v) : name(std::move(n)), video(std::move(v)) {}
    const std::string name;
    cv::VideoCapture video;
    PushFrameTarget frames;  // the source's own slot, or the attached consumer's
    std::atomic<bool> stop{false};
    std::mutex finished_mutex;
    std::condition_variable finished_cv;
    bool finished{false};
};

namespace {

void captureLoop(OpenCvCameraSource::Capture& c) {
    std::uint64_t sequence = 0;
    int failed_reads = 0;
    SteadyTime first{};
    while (!c.stop) {
        cv::Mat image;
        if (!c.video.read(image) || image.empty()) {
            if (++failed_reads >= kFailedReadsUntilDisconnected) {
                c.frames.publishEnd(makeError(ErrorCategory::Disconnected,
                                              c.name + ": stopped delivering frames (unplugged?)"));
                break;
            }
            continue;
        }
        failed_reads = 0;
        const SteadyTime now = SteadyClock::now();
        if (sequence == 0)
            first = now;
        auto frame = std::make_shared<Frame>();
        frame->image = std::move(image);
        frame->sequence = sequence++;
        // OpenCV gives no exposure time that is comparable across backends: use arrival.
        frame->arrival_time = now;
        frame->capture_time = now;
        frame->source_time_s = toSeconds(now - first);
        c.frames.publish(std::move(frame), now);
    }
    const std::lock_guard lock(c.finished_mutex);
    c.finished = true;
    c.finished_cv.notify_all();
}

}  // namespace

Result<std::unique_ptr<OpenCvCameraSource>> OpenCvCameraSource::open(const Device& device) {
    cv::VideoCapture capture;
    bool opened = false;
    // Indices and device paths go straight to V4L2: letting OpenCV try every backend in turn
    // is slower and drags in GStreamer's device probing for nothing.
    if (const int* index = std::get_if<int>(&device)) {
        opened = capture.open(*index, cv::CAP_V4L2);
    } else {
        const std::string& text = std::get<std::string>(device);
        // A GStreamer pipeline always links elements with '!'; anything else is a device path.
        opened = capture.open(
            text, text.find('!') != std::string::npos ? cv::CAP_GSTREAMER : cv::CAP_V4L2);
    }
    if (!opened || !capture.isOpened()) {
        return makeError(ErrorCategory::Disconnected,
                         deviceName(device) +
                             ": cannot open (is it connected? `v4l2-ctl --list-devices` lists "
                             "cameras; a GStreamer pipeline must end in appsink)");
    }
    auto capture_state = std::make_shared<Capture>(deviceName(device), std::move(capture));
    auto source = std::unique_ptr<OpenCvCameraSource>(new OpenCvCameraSource(capture_state));
    source->thread_ = std::thread([shared = std::move(capture_state)] { captureLoop(*shared); });
    return source;
}

OpenCvCameraSource::OpenCvCameraSource(std::shared_ptr<Capture> capture)
    : capture_(std::move(capture)) {
    // Read once, here: the capture thread owns the VideoCapture from now on.
    fps_ = capture_->video.get(cv::CAP_PROP_FPS);
    if (!std::isfinite(fps_) || fps_ <= 0.0)
        fps_ = 0.0;
    backend_ = capture_->video.getBackendName();
}

OpenCvCameraSource::~OpenCvCameraSource() {
    capture_->stop = true;
    if (!thread_.joinable())
        return;
    std::unique_lock lock(capture_->finished_mutex);
    const bool finished =
        capture_->finished_cv.wait_for(lock, kJoinTimeout, [&] { return capture_->finished; });
    lock.unlock();
    if (finished)
        thread_.join();
    else
        thread_.detach();  // stuck in a read: it closes the camera when (if) the read returns
}

std::uint64_t OpenCvCameraSource::droppedFrames() const {
    return capture_->frames.droppedBeforeAttach();
}

Result<FramePtr> OpenCvCameraSource::grab(std::chrono::milliseconds timeout) {
    return capture_->frames.grab(timeout, capture_->name);
}

bool OpenCvCameraSource::attach(const std::shared_ptr<LatestFrameSlot>& slot) {
    capture_->frames.attach(slot);
    return true;
}

std::string OpenCvCameraSource::describe() const {
    std::ostringstream out;
    out << capture_->name << " (" << backend_;
    if (fps_ > 0.0)
        out << ", " << fps_ << " fps";
    out << ")";
    return out.str();
}

std::optional<double> OpenCvCameraSource::nominalFps() const {
    if (fps_ > 0.0)
        return fps_;
    return std::nullopt;
}

}  // namespace microsteer::camera
