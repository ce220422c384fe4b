#pragma once
// Replays a raw recording as a frame source, so a session can be re-tracked offline with
// other settings: the frames from <stem>-raw.<mkv|mp4|avi>, their sequence numbers and source
// times from <stem>-telemetry.csv (the rows whose video was written), grey or colour as
// recorded. Reads today's Matroska and MP4 recordings and the AVI files of older ones. Frames
// come as fast as they are grabbed; the pipeline plays a replay at its recorded pace when asked
// to (its PacedFrameSource, which paces every recorded source, once).

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "microsteer/camera/FrameSource.h"

namespace microsteer::record {

class VideoFileReader;

class ReplaySource : public camera::FrameSource {
  public:
    // `path`: the raw video, the sidecar (.json) or the common stem of a recording.
    static Result<std::unique_ptr<ReplaySource>> open(const std::filesystem::path& path);
    ~ReplaySource() override;

    Result<camera::FramePtr> grab(std::chrono::milliseconds timeout) override;
    std::string describe() const override;
    std::optional<double> nominalFps() const override;

    std::size_t frameCount() const { return frame_count_; }

    // A video frame's place in the recording: its camera sequence number and source time.
    struct Timing {
        std::uint64_t sequence{0};
        double t_s{0.0};
    };
    ReplaySource(std::unique_ptr<VideoFileReader> reader, std::filesystem::path video,
                 std::vector<Timing> timing, double fps, std::size_t frame_count);

  private:
    Timing timingOf(std::size_t index, double pts_s);

    std::unique_ptr<VideoFileReader> reader_;
    std::filesystem::path video_;
    std::vector<Timing> timing_;
    double fps_;
    std::size_t frame_count_;
    std::size_t next_{0};
    std::optional<double> last_row_pts_s_;
};

// The "replay:PATH" camera spec.
Result<std::unique_ptr<camera::FrameSource>> openReplaySource(const std::filesystem::path& path);

}  // namespace microsteer::record
