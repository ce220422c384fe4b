#include "CsvFile.h"

#include <cerrno>
#include <cstring>
#include <string>

namespace microsteer::record {

Result<CsvFile> CsvFile::create(const std::filesystem::path& path) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) {
        const int err = errno;
        return makeError(ErrorCategory::Fatal, "cannot create " + path.string() + ": " +
                                                   std::strerror(err) +
                                                   " (choose a writable recording folder)");
    }
    // 256 KiB: a second of telemetry and tracks fits, so writes reach the OS at the flushes.
    std::setvbuf(f, nullptr, _IOFBF, 256 * 1024);
    return CsvFile(path, f);
}

Error CsvFile::failure(const char* what, int err) const {
    std::string reason = std::strerror(err);
    if (err == ENOSPC)
        reason = "the disk is full";
    return makeError(ErrorCategory::Fatal, std::string(what) + " " + path_.string() +
                                               " failed: " + reason + "; recording stopped");
}

Result<void> CsvFile::write(std::string_view text) {
    if (!file_)
        return makeError(ErrorCategory::Fatal, path_.string() + " is closed");
    errno = 0;
    if (std::fwrite(text.data(), 1, text.size(), file_.get()) != text.size()) {
        return failure("writing", errno ? errno : EIO);
    }
    return {};
}

Result<void> CsvFile::flush() {
    if (!file_)
        return {};
    errno = 0;
    if (std::fflush(file_.get()) != 0 || std::ferror(file_.get())) {
        return failure("writing", errno ? errno : EIO);
    }
    return {};
}

Result<void> CsvFile::close() {
    if (!file_)
        return {};
    auto flushed = flush();
    std::FILE* f = file_.release();
    errno = 0;
    if (std::fclose(f) != 0 && flushed.ok())
        return failure("closing", errno ? errno : EIO);
    return flushed;
}

}  // namespace microsteer::record
