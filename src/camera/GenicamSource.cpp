#include "microsteer/camera/GenicamSource.h"

#include <arv.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>

#include "AravisObject.h"
#include "GenicamPixelFormat.h"
#include "PushFrameTarget.h"
#include "microsteer/camera/FrameIdUnwrapper.h"
#include "microsteer/camera/HardwareClockMapper.h"

namespace microsteer::camera {

namespace {

// How long the capture thread waits for a buffer before it looks at the stop flag again.
constexpr guint64 kPopTimeout_us = 50'000;
// With no buffer for this long the capture thread asks the camera whether it is still there.
constexpr auto kSilenceBeforeProbe = std::chrono::milliseconds(1500);

std::string formatNumber(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
}

std::string rangeText(double min, double max, const char* unit) {
    std::ostringstream out;
    out << "[" << min << ", " << max << "]" << (unit[0] ? " " : "") << unit;
    return out.str();
}

// Rounds `value` down onto the grid min + k·increment.
gint alignDown(gint value, gint min, gint increment) {
    if (increment <= 1)
        return value;
    return min + ((value - min) / increment) * increment;
}

std::string findFirstRealDeviceId() {
    arv_update_device_list();
    const unsigned n = arv_get_n_devices();
    for (unsigned i = 0; i < n; ++i) {
        const char* protocol = arv_get_device_protocol(i);
        if (protocol && std::string_view(protocol) != "Fake")
            return arv_get_device_id(i);
    }
    return {};
}

}  // namespace

class GenicamSource::Impl {
  public:
    Impl(std::string device_id, AravisObject<ArvCamera> camera, int buffer_count)
        : device_id_(std::move(device_id))
        , camera_(std::move(camera))
        , buffer_count_(std::max(2, buffer_count)) {
        GErrorHolder error;
        const char* vendor = arv_camera_get_vendor_name(camera_.get(), error.out());
        const char* model = arv_camera_get_model_name(camera_.get(), error.out());
        name_ = "GenICam camera '" + device_id_ + "'";
        model_ = std::string(vendor ? vendor : "?") + " " + (model ? model : "?");
        control_lost_handler_ =
            g_signal_connect(arv_camera_get_device(camera_.get()), "control-lost",
                             G_CALLBACK(&Impl::onControlLost), this);
    }

    ~Impl() {
        stopStreaming();
        g_signal_handler_disconnect(arv_camera_get_device(camera_.get()), control_lost_handler_);
    }

    Impl(const Impl&) = delete;
    Impl& operator=(const Impl&) = delete;

    const std::string& name() const { return name_; }
    const std::string& deviceId() const { return device_id_; }

    // ---- streaming -------------------------------------------------------------------------

    Result<void> startStreaming() {
        GErrorHolder error;
        ArvCamera* cam = camera_.get();
        arv_camera_set_acquisition_mode(cam, ARV_ACQUISITION_MODE_CONTINUOUS, error.out());
        if (error)
            return failure("cannot set continuous acquisition", error);
        const guint payload = arv_camera_get_payload(cam, error.out());
        if (error || payload == 0)
            return failure("cannot read PayloadSize", error);
        AravisObject<ArvStream> stream(
            arv_camera_create_stream(cam, nullptr, nullptr, error.out()));
        if (!stream || error)
            return failure("cannot create a stream", error);
        for (int i = 0; i < buffer_count_; ++i) {
            arv_stream_push_buffer(stream.get(), arv_buffer_new_allocate(payload));
        }
        stream_ = std::move(stream);
        arv_camera_start_acquisition(cam, error.out());
        if (error) {
            stream_.reset();
            return failure("cannot start acquisition", error);
        }
        if (arv_camera_is_frame_rate_available(cam, error.out())) {
            frame_rate_fps_ = arv_camera_get_frame_rate(cam, error.out());
        }
        error.out();  // a camera without a readable rate simply has no nominal one
        frames_.restart();
        stop_ = false;
        thread_ = std::thread([this] { captureLoop(); });
        return {};
    }

    void stopStreaming() {
        stop_ = true;
        if (thread_.joinable())
            thread_.join();
        if (stream_) {
            GErrorHolder error;
            // A lost camera would only make this wait for its register-write timeout.
            if (!lost_)
                arv_camera_stop_acquisition(camera_.get(), error.out());
            stream_.reset();  // the stream owns and frees its buffers
        }
    }

    Result<FramePtr> grab(std::chrono::milliseconds timeout) {
        return frames_.grab(timeout, name_);
    }
    void attach(const std::shared_ptr<LatestFrameSlot>& slot) { frames_.attach(slot); }

    std::uint64_t droppedFrames() const { return frames_.droppedBeforeAttach() + missed_.load(); }
    std::uint64_t missedFrames() const { return missed_.load(); }

    // ---- settings --------------------------------------------------------------------------

    Result<double> setExposure_us(double value) {
        std::lock_guard lock(control_mutex_);
        ArvCamera* cam = camera_.get();
        GErrorHolder error;
        if (!arv_camera_is_exposure_time_available(cam, error.out())) {
            return notOffered("ExposureTime");
        }
        double min = 0, max = 0;
        arv_camera_get_exposure_time_bounds(cam, &min, &max, error.out());
        if (error)
            return failure("cannot read the ExposureTime range", error);
        if (!(value >= min && value <= max))
            return outOfRange("ExposureTime", value, min, max, "µs");
        arv_camera_set_exposure_time(cam, value, error.out());
        if (error)
            return failure("cannot set ExposureTime", error);
        const double taken = arv_camera_get_exposure_time(cam, error.out());
        if (error)
            return failure("cannot read back ExposureTime", error);
        return taken;
    }

    Result<double> setGain_dB(double value) {
        std::lock_guard lock(control_mutex_);
        ArvCamera* cam = camera_.get();
        GErrorHolder error;
        if (!arv_camera_is_gain_available(cam, error.out()))
            return notOffered("Gain");
        double min = 0, max = 0;
        arv_camera_get_gain_bounds(cam, &min, &max, error.out());
        if (error)
            return failure("cannot read the Gain range", error);
        if (!(value >= min && value <= max))
            return outOfRange("Gain", value, min, max, "dB");
        arv_camera_set_gain(cam, value, error.out());
        if (error)
            return failure("cannot set Gain", error);
        const double taken = arv_camera_get_gain(cam, error.out());
        if (error)
            return failure("cannot read back Gain", error);
        return taken;
    }

    Result<double> setFrameRate_fps(double value) {
        std::lock_guard lock(control_mutex_);
        ArvCamera* cam = camera_.get();
        GErrorHolder error;
        if (!arv_camera_is_frame_rate_available(cam, error.out())) {
            return notOffered("AcquisitionFrameRate");
        }
        double min = 0, max = 0;
        arv_camera_get_frame_rate_bounds(cam, &min, &max, error.out());
        if (error)
            return failure("cannot read the AcquisitionFrameRate range", error);
        if (!(value >= min && value <= max)) {
            return outOfRange("AcquisitionFrameRate", value, min, max, "fps");
        }
        arv_camera_set_frame_rate(cam, value, error.out());
        if (error)
            return failure("cannot set AcquisitionFrameRate", error);
        const double taken = arv_camera_get_frame_rate(cam, error.out());
        if (error)
            return failure("cannot read back AcquisitionFrameRate", error);
        frame_rate_fps_ = taken;
        return taken;
    }

    Result<double> setFeature(const std::string& feature, double value) {
        std::lock_guard lock(control_mutex_);
        ArvDevice* device = arv_camera_get_device(camera_.get());
        ArvGcNode* node = arv_device_get_feature(device, feature.c_str());
        if (!node)
            return unknownFeature(feature);
        GErrorHolder error;
        if (ARV_IS_GC_FLOAT(node)) {
            double min = 0, max = 0;
            arv_device_get_float_feature_bounds(device, feature.c_str(), &min, &max, error.out());
            if (error)
                return failure("cannot read the range of " + feature, error);
            if (!(value >= min && value <= max))
                return outOfRange(feature, value, min, max, "");
            arv_device_set_float_feature_value(device, feature.c_str(), value, error.out());
            if (error)
                return failure("cannot set " + feature, error);
            const double taken =
                arv_device_get_float_feature_value(device, feature.c_str(), error.out());
            if (error)
                return failure("cannot read back " + feature, error);
            return taken;
        }
        if (ARV_IS_GC_INTEGER(node)) {
            gint64 min = 0, max = 0;
            arv_device_get_integer_feature_bounds(device, feature.c_str(), &min, &max, error.out());
            if (error)
                return failure("cannot read the range of " + feature, error);
            const double rounded = std::round(value);
            if (!(rounded >= static_cast<double>(min) && rounded <= static_cast<double>(max))) {
                return outOfRange(feature, value, static_cast<double>(min),
                                  static_cast<double>(max), "");
            }
            arv_device_set_integer_feature_value(device, feature.c_str(),
                                                 static_cast<gint64>(rounded), error.out());
            if (error)
                return failure("cannot set " + feature, error);
            const gint64 taken =
                arv_device_get_integer_feature_value(device, feature.c_str(), error.out());
            if (error)
                return failure("cannot read back " + feature, error);
            return static_cast<double>(taken);
        }
        return makeError(ErrorCategory::InvalidArgument,
                         name_ + ": feature '" + feature +
                             "' is not a number (an enumeration, string or command); numeric "
                             "features only");
    }

    // ROI, binning and pixel format change the payload, so streaming restarts around them.
    Result<GenicamRoi> setRoi(const GenicamRoi& roi) {
        std::lock_guard lock(control_mutex_);
        const bool was_streaming = pauseStreaming();
        auto result = setRoiLocked(roi);
        if (auto resumed = resumeStreaming(was_streaming); !resumed)
            return resumed.error();
        return result;
    }

    Result<int> setBinning(int factor) {
        std::lock_guard lock(control_mutex_);
        const bool was_streaming = pauseStreaming();
        auto result = setBinningLocked(factor);
        if (auto resumed = resumeStreaming(was_streaming); !resumed)
            return resumed.error();
        return result;
    }

    Result<std::string> setPixelFormat(const std::string& format) {
        std::lock_guard lock(control_mutex_);
        const bool was_streaming = pauseStreaming();
        auto result = setPixelFormatLocked(format);
        if (auto resumed = resumeStreaming(was_streaming); !resumed)
            return resumed.error();
        return result;
    }

    std::vector<std::string> availablePixelFormats() {
        std::lock_guard lock(control_mutex_);
        return availablePixelFormatsLocked();
    }

    GenicamAppliedSettings settings() {
        std::lock_guard lock(control_mutex_);
        ArvCamera* cam = camera_.get();
        GenicamAppliedSettings s;
        GErrorHolder error;
        if (arv_camera_is_exposure_time_available(cam, error.out())) {
            s.exposure_us = arv_camera_get_exposure_time(cam, error.out());
        }
        if (arv_camera_is_gain_available(cam, error.out())) {
            s.gain_dB = arv_camera_get_gain(cam, error.out());
        }
        if (arv_camera_is_frame_rate_available(cam, error.out())) {
            s.frame_rate_fps = arv_camera_get_frame_rate(cam, error.out());
        }
        arv_camera_get_region(cam, &s.roi.x_px, &s.roi.y_px, &s.roi.width_px, &s.roi.height_px,
                              error.out());
        if (arv_camera_is_binning_available(cam, error.out())) {
            arv_camera_get_binning(cam, &s.binning_x, &s.binning_y, error.out());
        }
        const char* format = arv_camera_get_pixel_format_as_string(cam, error.out());
        s.pixel_format = format ? format : "";
        return s;
    }

    std::string describe() {
        const GenicamAppliedSettings s = settings();
        std::ostringstream out;
        out << name_ << " (" << model_ << ", " << s.roi.width_px << "x" << s.roi.height_px << " "
            << s.pixel_format;
        if (s.frame_rate_fps > 0.0)
            out << ", " << s.frame_rate_fps << " fps";
        // The values the camera took (read back), which may differ from those requested.
        out << ", exposure " << s.exposure_us << " us, gain " << s.gain_dB << " dB";
        out << ")";
        return out.str();
    }

    // Cached: the loop may ask often, and every register read is a network round trip.
    std::optional<double> nominalFps() const {
        const double fps = frame_rate_fps_.load();
        if (fps > 0.0)
            return fps;
        return std::nullopt;
    }

  private:
    static void onControlLost(ArvDevice* /*device*/, gpointer self) {
        // Runs on an Aravis thread: only raise the flag, the capture thread reports it.
        static_cast<Impl*>(self)->control_lost_ = true;
    }

    Error failure(const std::string& what, const GErrorHolder& error) const {
        return makeError(ErrorCategory::Fatal, name_ + ": " + what + " (" + error.message() + ")");
    }
    Error unknownFeature(const std::string& feature) const {
        return makeError(ErrorCategory::InvalidArgument,
                         name_ + ": unknown feature '" + feature +
                             "' (not in the camera's GenICam description; check its name and "
                             "spelling)");
    }
    Error notOffered(const std::string& feature) const {
        return makeError(ErrorCategory::InvalidArgument,
                         name_ + ": this camera does not offer the feature '" + feature + "'");
    }
    Error outOfRange(const std::string& feature, double value, double min, double max,
                     const char* unit) const {
        return makeError(ErrorCategory::InvalidArgument,
                         name_ + ": " + feature + " = " + formatNumber(value) +
                             (unit[0] ? std::string(" ") + unit : std::string()) +
                             " is out of range " + rangeText(min, max, unit));
    }

    bool pauseStreaming() {
        const bool streaming = stream_ != nullptr;
        if (streaming)
            stopStreaming();
        return streaming;
    }
    Result<void> resumeStreaming(bool was_streaming) {
        if (!was_streaming)
            return {};
        return startStreaming();
    }

    // A refused ROI leaves the camera's region as it was.
    Result<GenicamRoi> setRoiLocked(const GenicamRoi& roi) {
        GenicamRoi before;
        GErrorHolder error;
        arv_camera_get_region(camera_.get(), &before.x_px, &before.y_px, &before.width_px,
                              &before.height_px, error.out());
        Result<GenicamRoi> result = setRoiChecked(roi);
        if (!result && !error) {
            GErrorHolder restore;
            arv_camera_set_region(camera_.get(), before.x_px, before.y_px, before.width_px,
                                  before.height_px, restore.out());
        }
        return result;
    }

    Result<GenicamRoi> setRoiChecked(const GenicamRoi& roi) {
        ArvCamera* cam = camera_.get();
        GErrorHolder error;
        gint wmin = 0, wmax = 0, hmin = 0, hmax = 0;
        // Width/height maxima shrink with the current offsets: read them at offset 0.
        const bool offsets = arv_camera_is_region_offset_available(cam, error.out());
        if (offsets) {
            gint x = 0, y = 0, w = 0, h = 0;
            arv_camera_get_region(cam, &x, &y, &w, &h, error.out());
            arv_camera_set_region(cam, 0, 0, w, h, error.out());
        }
        arv_camera_get_width_bounds(cam, &wmin, &wmax, error.out());
        arv_camera_get_height_bounds(cam, &hmin, &hmax, error.out());
        if (error)
            return failure("cannot read the Width/Height range", error);
        const gint winc = std::max(1, arv_camera_get_width_increment(cam, error.out()));
        const gint hinc = std::max(1, arv_camera_get_height_increment(cam, error.out()));
        gint xinc = 1, yinc = 1;
        if (offsets) {
            xinc = std::max(1, arv_camera_get_x_offset_increment(cam, error.out()));
            yinc = std::max(1, arv_camera_get_y_offset_increment(cam, error.out()));
        }
        if (roi.width_px < wmin || roi.width_px > wmax) {
            return outOfRange("Width", roi.width_px, wmin, wmax, "px");
        }
        if (roi.height_px < hmin || roi.height_px > hmax) {
            return outOfRange("Height", roi.height_px, hmin, hmax, "px");
        }
        const gint w = alignDown(roi.width_px, wmin, winc);
        const gint h = alignDown(roi.height_px, hmin, hinc);
        if (!offsets && (roi.x_px != 0 || roi.y_px != 0))
            return notOffered("OffsetX/OffsetY");
        if (roi.x_px < 0 || roi.x_px > wmax - w) {
            return outOfRange("OffsetX", roi.x_px, 0, wmax - w, "px");
        }
        if (roi.y_px < 0 || roi.y_px > hmax - h) {
            return outOfRange("OffsetY", roi.y_px, 0, hmax - h, "px");
        }
        const gint x = alignDown(roi.x_px, 0, xinc);
        const gint y = alignDown(roi.y_px, 0, yinc);
        arv_camera_set_region(cam, x, y, w, h, error.out());
        if (error)
            return failure("cannot set the region of interest", error);
        GenicamRoi taken;
        arv_camera_get_region(cam, &taken.x_px, &taken.y_px, &taken.width_px, &taken.height_px,
                              error.out());
        if (error)
            return failure("cannot read back the region of interest", error);
        return taken;
    }

    Result<int> setBinningLocked(int factor) {
        ArvCamera* cam = camera_.get();
        GErrorHolder error;
        if (!arv_camera_is_binning_available(cam, error.out()))
            return notOffered("BinningHorizontal");
        gint min = 1, max = 1;
        arv_camera_get_x_binning_bounds(cam, &min, &max, error.out());
        if (error)
            return failure("cannot read the BinningHorizontal range", error);
        if (factor < min || factor > max)
            return outOfRange("BinningHorizontal", factor, min, max, "");
        arv_camera_set_binning(cam, factor, factor, error.out());
        if (error)
            return failure("cannot set binning", error);
        gint dx = 0, dy = 0;
        arv_camera_get_binning(cam, &dx, &dy, error.out());
        if (error)
            return failure("cannot read back binning", error);
        return static_cast<int>(dx);
    }

    std::vector<std::string> availablePixelFormatsLocked() {
        std::vector<std::string> names;
        GErrorHolder error;
        guint n = 0;
        const char** formats =
            arv_camera_dup_available_pixel_formats_as_strings(camera_.get(), &n, error.out());
        for (guint i = 0; formats && i < n; ++i) {
            if (formats[i])
                names.emplace_back(formats[i]);
        }
        g_free(formats);
        return names;
    }

    Result<std::string> setPixelFormatLocked(const std::string& format) {
        const std::vector<std::string> offered = availablePixelFormatsLocked();
        auto list = [](const std::vector<std::string>& names) {
            std::string text;
            for (const std::string& n : names)
                text += (text.empty() ? "" : ", ") + n;
            return text;
        };
        if (std::find(offered.begin(), offered.end(), format) == offered.end()) {
            return makeError(ErrorCategory::InvalidArgument,
                             name_ + ": PixelFormat '" + format +
                                 "' is not offered; the camera offers " + list(offered));
        }
        if (!isConvertiblePixelFormat(format)) {
            std::vector<std::string> usable;
            for (const std::string& n : offered) {
                if (isConvertiblePixelFormat(n))
                    usable.push_back(n);
            }
            return makeError(ErrorCategory::InvalidArgument,
                             name_ + ": PixelFormat '" + format +
                                 "' cannot be converted by microsteer; use one of " + list(usable));
        }
        GErrorHolder error;
        arv_camera_set_pixel_format_from_string(camera_.get(), format.c_str(), error.out());
        if (error)
            return failure("cannot set PixelFormat " + format, error);
        const char* taken = arv_camera_get_pixel_format_as_string(camera_.get(), error.out());
        if (error || !taken)
            return failure("cannot read back PixelFormat", error);
        return std::string(taken);
    }

    // True while the camera still answers a register read.
    bool cameraAnswers() {
        std::unique_lock lock(control_mutex_, std::try_to_lock);
        if (!lock.owns_lock())
            return true;  // a setter is talking to it right now
        GErrorHolder error;
        arv_camera_get_payload(camera_.get(), error.out());
        return !error;
    }

    void captureLoop() {
        ArvStream* stream = stream_.get();
        SteadyTime last_buffer = SteadyClock::now();
        while (!stop_) {
            if (control_lost_) {
                lost_ = true;
                frames_.publishEnd(
                    makeError(ErrorCategory::Disconnected,
                              name_ + ": control channel lost (unplugged or powered off?); "
                                      "open the source again once it is back"));
                return;
            }
            ArvBuffer* buffer = arv_stream_timeout_pop_buffer(stream, kPopTimeout_us);
            const SteadyTime arrival = SteadyClock::now();
            if (!buffer) {
                if (arrival - last_buffer > kSilenceBeforeProbe) {
                    if (!cameraAnswers()) {
                        lost_ = true;
                        frames_.publishEnd(makeError(ErrorCategory::Disconnected,
                                                     name_ +
                                                         ": no frames and no answer (unplugged?); "
                                                         "open the source again once it is back"));
                        return;
                    }
                    last_buffer = arrival;
                }
                continue;
            }
            last_buffer = arrival;
            deliver(buffer, arrival);
            arv_stream_push_buffer(stream, buffer);
        }
    }

    void deliver(ArvBuffer* buffer, SteadyTime arrival) {
        const FrameIdUnwrapper::Observation id =
            frame_ids_.observe(arv_buffer_get_frame_id(buffer));
        missed_ += id.missed;
        if (arv_buffer_get_status(buffer) != ARV_BUFFER_STATUS_SUCCESS) {
            ++missed_;
            return;
        }
        PixelBuffer pixels;
        pixels.pixel_format = arv_buffer_get_image_pixel_format(buffer);
        pixels.width_px = arv_buffer_get_image_width(buffer);
        pixels.height_px = arv_buffer_get_image_height(buffer);
        gint padding_x = 0, padding_y = 0;
        arv_buffer_get_image_padding(buffer, &padding_x, &padding_y);
        pixels.row_padding_bytes = padding_x;
        pixels.data = arv_buffer_get_image_data(buffer, &pixels.size_bytes);
        Result<cv::Mat> image = pixelBufferToMat(pixels);
        if (!image) {
            ++missed_;
            if (image.error().category == ErrorCategory::Protocol) {
                frames_.publishEnd(
                    makeError(ErrorCategory::Fatal, name_ + ": " + image.error().message));
                stop_ = true;
            }
            return;
        }
        const std::uint64_t hardware_ns = arv_buffer_get_timestamp(buffer);
        if (!first_frame_id_) {
            first_frame_id_ = id.unwrapped_id;
            first_hardware_ns_ = hardware_ns;
            first_arrival_ = arrival;
        }
        auto frame = std::make_shared<Frame>();
        frame->image = std::move(image.value());
        frame->sequence = id.unwrapped_id - *first_frame_id_;
        frame->arrival_time = arrival;
        frame->capture_time = clock_.map(hardware_ns, arrival);
        frame->source_time_s =
            hardware_ns != 0 && first_hardware_ns_ != 0
                ? static_cast<double>(static_cast<std::int64_t>(hardware_ns - first_hardware_ns_)) *
                      1e-9
                : toSeconds(arrival - first_arrival_);
        frames_.publish(std::move(frame), arrival);
    }

    std::string device_id_;
    std::string name_;
    std::string model_;
    AravisObject<ArvCamera> camera_;
    AravisObject<ArvStream> stream_;
    int buffer_count_;
    gulong control_lost_handler_{0};
    std::atomic<bool> control_lost_{false};
    // Set by the capture thread once it has reported Disconnected.
    std::atomic<bool> lost_{false};
    std::atomic<double> frame_rate_fps_{0.0};

    // Serialises feature access between the caller's thread and the capture thread's probe.
    std::mutex control_mutex_;
    std::atomic<bool> stop_{false};
    std::thread thread_;
    PushFrameTarget frames_;  // the source's own slot, or the attached consumer's
    std::atomic<std::uint64_t> missed_{0};

    // Capture-thread state.
    FrameIdUnwrapper frame_ids_;
    HardwareClockMapper clock_;
    std::optional<std::uint64_t> first_frame_id_;
    std::uint64_t first_hardware_ns_{0};
    SteadyTime first_arrival_{};
};

// ---- GenicamSource -----------------------------------------------------------------------------

Result<std::unique_ptr<GenicamSource>> GenicamSource::open(const std::string& device_id,
                                                           const GenicamSettings& settings) {
    std::string id = device_id;
    GErrorHolder error;
    AravisObject<ArvCamera> camera;
    if (device_id == "fake") {
        // Aravis's simulated camera, created directly: no bus scan, no process-wide interface
        // switch, and each source gets its own independent instance.
        id = "Aravis-Fake-1";
        AravisObject<ArvDevice> device(arv_fake_device_new("1", error.out()));
        if (device && !error)
            camera.reset(arv_camera_new_with_device(device.get(), error.out()));
        if (!camera || error) {
            return makeError(ErrorCategory::Fatal,
                             std::string("GenICam fake camera: cannot create it (") +
                                 error.message() + "); is libaravis 0.8 complete?");
        }
    } else {
        if (device_id.empty()) {
            id = findFirstRealDeviceId();
            if (id.empty()) {
                return makeError(ErrorCategory::Disconnected,
                                 "GenICam: no camera found (is it connected and powered? for "
                                 "GigE, same subnet? `arv-tool-0.8` lists what Aravis sees; "
                                 "genicam:fake tries the simulated camera)");
            }
        }
        camera.reset(arv_camera_new(id.c_str(), error.out()));
        if (!camera || error) {
            return makeError(ErrorCategory::Disconnected,
                             "GenICam camera '" + id + "': cannot open (" + error.message() +
                                 "); `microsteer-cli list-devices` lists the cameras Aravis sees");
        }
    }
    auto impl = std::make_unique<Impl>(id, std::move(camera), settings.buffer_count);
    std::unique_ptr<GenicamSource> source(new GenicamSource(std::move(impl)));
    if (auto applied = source->apply(settings); !applied)
        return applied.error();
    if (auto started = source->impl_->startStreaming(); !started)
        return started.error();
    return source;
}

GenicamSource::GenicamSource(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GenicamSource::~GenicamSource() = default;

Result<FramePtr> GenicamSource::grab(std::chrono::milliseconds timeout) {
    return impl_->grab(timeout);
}
bool GenicamSource::attach(const std::shared_ptr<LatestFrameSlot>& slot) {
    impl_->attach(slot);
    return true;
}
std::string GenicamSource::describe() const {
    return impl_->describe();
}
std::optional<double> GenicamSource::nominalFps() const {
    return impl_->nominalFps();
}
std::uint64_t GenicamSource::droppedFrames() const {
    return impl_->droppedFrames();
}
std::uint64_t GenicamSource::incompleteOrMissedFrames() const {
    return impl_->missedFrames();
}

Result<double> GenicamSource::setExposure_us(double v) {
    return impl_->setExposure_us(v);
}
Result<double> GenicamSource::setGain_dB(double v) {
    return impl_->setGain_dB(v);
}
Result<double> GenicamSource::setFrameRate_fps(double v) {
    return impl_->setFrameRate_fps(v);
}
Result<GenicamRoi> GenicamSource::setRoi(const GenicamRoi& roi) {
    return impl_->setRoi(roi);
}
Result<int> GenicamSource::setBinning(int factor) {
    return impl_->setBinning(factor);
}
Result<std::string> GenicamSource::setPixelFormat(const std::string& f) {
    return impl_->setPixelFormat(f);
}
Result<double> GenicamSource::setFeature(const std::string& name, double value) {
    return impl_->setFeature(name, value);
}
GenicamAppliedSettings GenicamSource::settings() const {
    return impl_->settings();
}
std::vector<std::string> GenicamSource::availablePixelFormats() const {
    return impl_->availablePixelFormats();
}
const std::string& GenicamSource::deviceId() const {
    return impl_->deviceId();
}

Result<void> GenicamSource::apply(const GenicamSettings& s) {
    // Payload-changing settings first, then the ones whose ranges depend on them.
    if (s.pixel_format) {
        if (auto r = setPixelFormat(*s.pixel_format); !r)
            return r.error();
    }
    if (s.binning) {
        if (auto r = setBinning(*s.binning); !r)
            return r.error();
    }
    if (s.roi) {
        if (auto r = setRoi(*s.roi); !r)
            return r.error();
    }
    if (s.frame_rate_fps) {
        if (auto r = setFrameRate_fps(*s.frame_rate_fps); !r)
            return r.error();
    }
    if (s.exposure_us) {
        if (auto r = setExposure_us(*s.exposure_us); !r)
            return r.error();
    }
    if (s.gain_dB) {
        if (auto r = setGain_dB(*s.gain_dB); !r)
            return r.error();
    }
    return {};
}

}  // namespace microsteer::camera
