// A child process for the kill -9 test: records synthetic frames at 30 fps until it is killed,
// printing after each frame how many frames the recorder has written so far.
// usage: microsteer_record_crash_child FOLDER SESSION

#include <chrono>
#include <cstdio>
#include <thread>

#include "RecordTestSupport.h"
#include "microsteer/record/Recorder.h"

int main(int argc, char** argv) {
    using namespace microsteer;
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s FOLDER SESSION\n", argv[0]);
        return 2;
    }
    record::RecordingSettings s;
    s.folder = argv[1];
    s.session_name = argv[2];
    s.raw_video = true;
    auto rec = record::Recorder::start(s, "{}");
    if (!rec) {
        std::fprintf(stderr, "%s\n", rec.error().message.c_str());
        return 1;
    }
    const auto start = SteadyClock::now();
    for (int i = 0;; ++i) {
        record::RecordItem item;
        item.frame = record::test::syntheticFrame(i, {640, 480});
        item.telemetry.frame_sequence = static_cast<std::uint64_t>(i);
        item.telemetry.t_s = i / 30.0;
        item.particles.push_back(
            {static_cast<std::uint64_t>(i), 1, 10.0 + i, 20.0, 100.0, 2.0, 0.0});
        (void)(*rec)->submit(std::move(item));
        std::this_thread::sleep_until(start + std::chrono::microseconds(33333) * (i + 1));
        std::printf("%llu\n", static_cast<unsigned long long>((*rec)->status().frames_written));
        std::fflush(stdout);
    }
}
