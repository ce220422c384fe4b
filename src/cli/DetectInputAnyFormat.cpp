// detect's input in the full microsteer-cli: a microsteer recording (its raw video, or the
// annotated one with the recorder's HUD masked), or anything FrameReader reads (every format
// OpenCV's imgcodecs and videoio read).

#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "Commands.h"
#include "DetectCommand.h"
#include "FrameReader.h"
#include "RecordingInput.h"
#include "microsteer/record/ReplaySource.h"

namespace microsteer::cli {

namespace {

using vision::Detection;

class RecordingOrAnyFormat : public DetectFrames {
  public:
    RecordingOrAnyFormat(const std::vector<std::string>& inputs, std::ostream& out) {
        if (inputs.size() == 1) {
            if (auto recording = findRecording(inputs[0])) {
                if (!*recording)
                    throw std::runtime_error(recording->error().message);
                recording_ = recording->value();
                out << recording_->description << "\n";
                if (recording_->raw) {
                    auto replay = record::ReplaySource::open(recording_->sidecar);
                    if (!replay)
                        throw std::runtime_error(replay.error().message);
                    replay_ = std::move(replay.value());
                } else {
                    reader_.emplace(std::vector<std::string>{recording_->video.string()});
                }
                return;
            }
        }
        reader_.emplace(inputs);
    }

    bool next(cv::Mat& image, double& time_s) override {
        if (replay_) {
            Result<camera::FramePtr> f = replay_->grab(std::chrono::milliseconds(1000));
            if (!f) {
                if (f.error().category == ErrorCategory::EndOfStream)
                    return false;
                throw std::runtime_error(f.error().message);
            }
            image = f.value()->image;
            time_s = f.value()->source_time_s;
            return true;
        }
        if (!reader_->next(image, time_s))
            return false;
        if (recording_ && !recording_->masked_px.empty()) {
            image = image.clone();
            maskRegions(image, recording_->masked_px);
        }
        return true;
    }

    // Detections of the masked regions' edges are not objects.
    void dropMasked(std::vector<Detection>& dets, double radius_px) const override {
        if (!recording_ || recording_->masked_px.empty())
            return;
        std::erase_if(dets, [&](const Detection& d) {
            for (const cv::Rect& r : recording_->masked_px) {
                if (d.position_px.x > r.x - radius_px &&
                    d.position_px.x < r.x + r.width + radius_px &&
                    d.position_px.y > r.y - radius_px &&
                    d.position_px.y < r.y + r.height + radius_px)
                    return true;
            }
            return false;
        });
    }

  private:
    std::optional<RecordingVideo> recording_;
    std::unique_ptr<record::ReplaySource> replay_;
    std::optional<FrameReader> reader_;
};

}  // namespace

int detectCommand(const CommandArgs& args, std::ostream& out, std::ostream& err) {
    return detectWith(args, out, err, [](const std::vector<std::string>& inputs, std::ostream& o) {
        return std::make_unique<RecordingOrAnyFormat>(inputs, o);
    });
}

}  // namespace microsteer::cli
