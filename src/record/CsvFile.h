#pragma once
// A CSV file being written: buffered, flushed on demand, every failure reported with the path
// and the OS's reason (disk full, permission denied).

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string_view>

#include "microsteer/core/Result.h"

namespace microsteer::record {

class CsvFile {
  public:
    static Result<CsvFile> create(const std::filesystem::path& path);

    Result<void> write(std::string_view text);
    Result<void> flush();
    // Flushes and closes; further writes fail.
    Result<void> close();
    const std::filesystem::path& path() const { return path_; }
    bool isOpen() const { return file_ != nullptr; }

  private:
    struct Closer {
        void operator()(std::FILE* f) const { std::fclose(f); }
    };
    CsvFile(std::filesystem::path path, std::FILE* file) : path_(std::move(path)), file_(file) {}
    Error failure(const char* what, int err) const;

    std::filesystem::path path_;
    std::unique_ptr<std::FILE, Closer> file_;
};

}  // namespace microsteer::record
