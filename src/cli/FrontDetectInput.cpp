#include "FrontDetectInput.h"

#include <algorithm>
#include <optional>
#include <utility>

#include "ImageInputs.h"
#include "ImageSequenceReader.h"
#include "PngTiffReader.h"
#include "RecordingSidecar.h"

namespace microsteer::cli {

namespace {

class PngTiffFrames : public DetectFrames {
  public:
    explicit PngTiffFrames(std::vector<std::string> files)
        : reader_(std::move(files), &readPngOrTiffPages) {}
    bool next(cv::Mat& image, double& time_s) override { return reader_.next(image, time_s); }

  private:
    ImageSequenceReader reader_;
};

}  // namespace

std::unique_ptr<DetectFrames> openPngTiffFrames(const std::vector<std::string>& inputs,
                                                std::ostream&) {
    if (inputs.size() == 1 && recordingSidecarOf(inputs[0]))
        return nullptr;
    // A folder without images or a pattern matching nothing throws here, with the same message
    // the full executable gives.
    std::optional<std::vector<std::string>> files = imageFilesNamedBy(inputs, &readableAsPngOrTiff);
    // Every file is checked before the first frame: the run must not change readers half way.
    if (!files || !std::all_of(files->begin(), files->end(), &readableAsPngOrTiff))
        return nullptr;
    return std::make_unique<PngTiffFrames>(std::move(*files));
}

}  // namespace microsteer::cli
