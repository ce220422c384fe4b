#include "RecordingInput.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <fstream>

#include "RecordingSidecar.h"
#include "microsteer/camera/Frame.h"
#include "microsteer/pipeline/LoopSnapshot.h"
#include "microsteer/pipeline/OverlayBuilder.h"
#include "microsteer/pipeline/SettingsJson.h"
#include "microsteer/record/OverlayPainterCv.h"

namespace microsteer::cli {

namespace {

namespace fs = std::filesystem;

// The video file the sidecar lists with this tail ("-raw" or "-annotated"), if it exists.
std::optional<fs::path> listedVideo(const nlohmann::json& sidecar, const fs::path& folder,
                                    const std::string& tail) {
    if (!sidecar.contains("files") || !sidecar["files"].is_array())
        return std::nullopt;
    for (const auto& f : sidecar["files"]) {
        if (!f.is_string())
            continue;
        const fs::path name = f.get<std::string>();
        const std::string stem = name.stem().string();
        if (stem.size() >= tail.size() &&
            stem.compare(stem.size() - tail.size(), tail.size(), tail) == 0 &&
            fs::exists(folder / name)) {
            return folder / name;
        }
    }
    return std::nullopt;
}

// The recording's micrometres per pixel, from the session settings in the sidecar.
double umPerPxOf(const nlohmann::json& sidecar) {
    if (!sidecar.contains("settings") || !sidecar["settings"].is_object())
        return 0.0;
    const Result<pipeline::PipelineSettings> s =
        pipeline::settingsFromJson(sidecar["settings"].dump());
    if (!s)
        return 0.0;
    const bool sim = s.value().source.spec.empty() || s.value().source.spec == "sim";
    return sim ? s.value().simulation.um_per_px : s.value().source.um_per_px;
}

// What the recorder drew in place on every frame: the HUD at the corners and the scale bar,
// laid out by the same builder and painter, with the widest values the HUD can show.
std::vector<cv::Rect> fixedOverlay(cv::Size size, double um_per_px) {
    pipeline::LoopSnapshot snap;
    auto frame = std::make_shared<camera::Frame>();
    frame->image = cv::Mat(size, CV_8UC1, cv::Scalar(0));
    snap.frame = frame;
    snap.image_to_lab = ImageToLab(um_per_px > 0.0 ? um_per_px : 1.0, size.height);
    snap.statistics.fps = 999.9;
    snap.telemetry.loop_latency_ms = 999.9;
    snap.telemetry.mode = "adaptive";
    snap.telemetry.offset_estimate_rad = -3.14;
    snap.telemetry.offset_confidence = 1.0;
    snap.simulation = true;
    OverlayScene scene;
    pipeline::buildOverlayScene(snap, pipeline::OverlayStyle{}, scene);
    if (um_per_px <= 0.0)
        scene.scale_bar = {};  // unknown scale: its length cannot be known
    std::vector<cv::Rect> regions = record::OverlayPainterCv{}.fixedRegions(scene, size);
    if (um_per_px <= 0.0) {
        // The bar starts 20 px from the left, 20 px from the bottom: mask the widest it draws
        // (a fifth of the width, rounded down to 1, 2 or 5).
        regions.push_back(cv::Rect(0, size.height - 60, size.width / 5 + 40, 60) &
                          cv::Rect(0, 0, size.width, size.height));
    }
    return regions;
}

}  // namespace

std::optional<Result<RecordingVideo>> findRecording(const fs::path& input) {
    const std::optional<fs::path> sidecar_path = recordingSidecarOf(input);
    if (!sidecar_path)
        return std::nullopt;
    std::ifstream in(*sidecar_path);
    const nlohmann::json sidecar = nlohmann::json::parse(in, nullptr, false);
    if (sidecar.is_discarded() || !sidecar.is_object()) {
        return Result<RecordingVideo>(makeError(
            ErrorCategory::InvalidArgument,
            sidecar_path->string() + ": not a microsteer recording sidecar (not a JSON object)"));
    }
    RecordingVideo r;
    r.sidecar = *sidecar_path;
    const fs::path folder = sidecar_path->parent_path();
    if (std::optional<fs::path> raw = listedVideo(sidecar, folder, "-raw")) {
        r.video = *raw;
        r.raw = true;
        r.description = "recording " + sidecar_path->string() +
                        ": the sidecar names its raw video " + r.video.filename().string() +
                        ", which is tracked";
        return Result<RecordingVideo>(std::move(r));
    }
    std::optional<fs::path> annotated = listedVideo(sidecar, folder, "-annotated");
    if (!annotated) {
        return Result<RecordingVideo>(
            makeError(ErrorCategory::InvalidArgument,
                      sidecar_path->string() +
                          ": the sidecar names no raw or annotated video that exists beside it "
                          "(a log-only recording has none)"));
    }
    r.video = *annotated;
    cv::VideoCapture probe(r.video.string());
    const cv::Size size(static_cast<int>(probe.get(cv::CAP_PROP_FRAME_WIDTH)),
                        static_cast<int>(probe.get(cv::CAP_PROP_FRAME_HEIGHT)));
    if (!probe.isOpened() || size.area() <= 0) {
        return Result<RecordingVideo>(
            makeError(ErrorCategory::InvalidArgument,
                      r.video.string() + ": cannot open the annotated video"));
    }
    r.masked_px = fixedOverlay(size, umPerPxOf(sidecar));
    r.description = "recording " + sidecar_path->string() +
                    ": no raw video, tracking the annotated video " + r.video.filename().string() +
                    " with the HUD and the scale bar masked (" +
                    std::to_string(r.masked_px.size()) +
                    " regions); the detection circles drawn on it can still bias positions: "
                    "record with --raw to re-track";
    return Result<RecordingVideo>(std::move(r));
}

void maskRegions(cv::Mat& image, const std::vector<cv::Rect>& regions) {
    const cv::Rect all(0, 0, image.cols, image.rows);
    for (const cv::Rect& r : regions) {
        const cv::Rect inner = r & all;
        if (inner.area() == 0)
            continue;
        // The band: 4 px round the rectangle, within the image.
        const cv::Rect outer =
            cv::Rect(inner.x - 4, inner.y - 4, inner.width + 8, inner.height + 8) & all;
        cv::Mat band_mask(image.size(), CV_8U, cv::Scalar(0));
        band_mask(outer).setTo(255);
        band_mask(inner).setTo(0);
        std::vector<cv::Mat> planes;
        cv::split(image, planes);
        for (cv::Mat& p : planes) {
            std::vector<double> values;
            for (int y = outer.y; y < outer.y + outer.height; ++y)
                for (int x = outer.x; x < outer.x + outer.width; ++x)
                    if (band_mask.at<unsigned char>(y, x))
                        values.push_back(p.depth() == CV_8U ? p.at<unsigned char>(y, x)
                                                            : p.at<unsigned short>(y, x));
            double fill = 0.0;
            if (!values.empty()) {
                auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
                std::nth_element(values.begin(), mid, values.end());
                fill = *mid;
            }
            p(inner).setTo(cv::Scalar(fill));
        }
        cv::merge(planes, image);
    }
}

}  // namespace microsteer::cli
