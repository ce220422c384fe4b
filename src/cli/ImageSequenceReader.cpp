#include "ImageSequenceReader.h"

#include <stdexcept>
#include <utility>

namespace microsteer::cli {

ImageSequenceReader::ImageSequenceReader(std::vector<std::string> files, PageReader read_pages)
    : files_(std::move(files)), read_pages_(std::move(read_pages)) {}

bool ImageSequenceReader::next(cv::Mat& image, double& time_s) {
    while (page_ >= pages_.size()) {
        if (file_ >= files_.size())
            return false;
        const std::string& name = files_[file_++];
        pages_ = read_pages_(name);
        page_ = 0;
        if (pages_.empty())
            throw std::runtime_error("cannot read image '" + name + "'");
    }
    image = pages_[page_++];
    time_s = static_cast<double>(index_);
    ++index_;
    return true;
}

}  // namespace microsteer::cli
