// The device event log: order, truncation, and its thread safety (producers and a reader at
// once: no lost or torn event, sequence numbers contiguous; a reader a whole ring behind is
// told exactly how many it lost).

#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "microsteer/core/DeviceEventLog.h"

namespace microsteer {
namespace {

// A text that says which producer wrote it and which of its events it is, repeated so that a
// torn copy (half of one event, half of another) cannot look whole.
std::string textFor(int producer, std::uint64_t index) {
    const std::string one = "p" + std::to_string(producer) + "#" + std::to_string(index) + ";";
    std::string text;
    while (text.size() + one.size() <= 200)
        text += one;
    return text;
}

bool parse(const DeviceEvent& e, int& producer, std::uint64_t& index) {
    const std::string text = e.text.str();
    const std::size_t hash = text.find('#');
    const std::size_t semi = text.find(';');
    if (text.empty() || text[0] != 'p' || hash == std::string::npos || semi == std::string::npos)
        return false;
    producer = std::stoi(text.substr(1, hash - 1));
    index = std::stoull(text.substr(hash + 1, semi - hash - 1));
    return text == textFor(producer, index) && e.device.view() == "dev" + std::to_string(producer);
}

TEST(DeviceEventLog, EventsComeBackInOrderWithContiguousSequences) {
    DeviceEventLog log(16);
    EXPECT_EQ(log.lastSequence(), 0u);
    EXPECT_EQ(log.append("coils: sim", "connect", EventSeverity::Info, "simulated coils"), 1u);
    EXPECT_EQ(log.append("coils: sim", "arm", EventSeverity::Info, "armed"), 2u);
    EXPECT_EQ(log.append("source: sim", "end of stream", EventSeverity::Warning, ""), 3u);
    std::uint64_t lost = 0;
    std::uint64_t next = 0;
    const std::vector<DeviceEvent> all = log.readAfter(0, 100, &lost, &next);
    ASSERT_EQ(all.size(), 3u);
    EXPECT_EQ(lost, 0u);
    EXPECT_EQ(next, 3u);
    EXPECT_EQ(all[0].sequence, 1u);
    EXPECT_EQ(all[1].operation.view(), "arm");
    EXPECT_EQ(all[2].device.view(), "source: sim");
    EXPECT_EQ(all[2].severity, EventSeverity::Warning);
    EXPECT_LE(all[0].steady_time, all[1].steady_time);
    // "Everything after N" copies only what is new.
    const std::vector<DeviceEvent> after2 = log.readAfter(2, 100);
    ASSERT_EQ(after2.size(), 1u);
    EXPECT_EQ(after2[0].sequence, 3u);
    EXPECT_TRUE(log.readAfter(3, 100).empty());
}

TEST(DeviceEventLog, LongTextIsTruncatedAtACharacterAndSaysSo) {
    DeviceEventLog log;
    std::string long_text(300, 'x');
    long_text.replace(FixedText<240>::kCapacity - 4, 2, "\xC2\xB5");  // a 2-byte "µ" at the cut
    log.append(std::string(100, 'd'), "fault", EventSeverity::Fault, long_text);
    const std::vector<DeviceEvent> e = log.readAfter(0, 1);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_TRUE(e[0].text.truncated());
    EXPECT_TRUE(e[0].device.truncated());
    EXPECT_FALSE(e[0].operation.truncated());
    const std::string_view text = e[0].text.view();
    EXPECT_LE(text.size(), FixedText<240>::kCapacity);
    EXPECT_TRUE(text.ends_with("\xE2\x80\xA6"));
    // The "µ" is kept whole or left out, never cut in half.
    const std::string_view before_mark = text.substr(0, text.size() - 3);
    EXPECT_NE(static_cast<unsigned char>(before_mark.back()), 0xC2);
    const std::vector<DeviceEvent> short_one = [&] {
        log.append("a", "b", EventSeverity::Info, "short");
        return log.readAfter(1, 1);
    }();
    EXPECT_FALSE(short_one[0].text.truncated());
    EXPECT_EQ(short_one[0].text.view(), "short");
}

TEST(DeviceEventLog, AReaderAWholeRingBehindIsToldWhatItLost) {
    DeviceEventLog log(8);
    for (int i = 1; i <= 20; ++i)
        log.append("dev", "op", EventSeverity::Info, std::to_string(i));
    DeviceEventCursor cursor(std::shared_ptr<const DeviceEventLog>(&log, [](auto*) {}));
    const std::vector<DeviceEvent> kept = cursor.poll();
    EXPECT_EQ(cursor.lost(), 12u);
    ASSERT_EQ(kept.size(), 8u);
    for (std::size_t i = 0; i < kept.size(); ++i) {
        EXPECT_EQ(kept[i].sequence, 13u + i);
        EXPECT_EQ(kept[i].text.view(), std::to_string(13 + i));
    }
    EXPECT_TRUE(cursor.poll().empty());
    log.append("dev", "op", EventSeverity::Info, "21");
    const std::vector<DeviceEvent> next = cursor.poll();
    ASSERT_EQ(next.size(), 1u);
    EXPECT_EQ(next[0].sequence, 21u);
}

// Two producers (the loop thread and, say, the GUI's e-stop) and one reader at once. The
// producers stay within half a ring of the reader (a test-side brake: the log itself never
// waits for readers), so nothing may be lost: every event arrives once, whole, in order.
TEST(DeviceEventLog, ProducersAndAReaderAtOnceLoseAndTearNothing) {
    constexpr std::size_t kCapacity = 64;
    constexpr std::uint64_t kPerProducer = 20000;
    DeviceEventLog log(kCapacity);
    std::atomic<std::uint64_t> read_up_to{0};
    auto produce = [&](int producer) {
        const std::string device = "dev" + std::to_string(producer);
        for (std::uint64_t i = 0; i < kPerProducer; ++i) {
            while (log.lastSequence() >= read_up_to.load() + kCapacity / 2)
                std::this_thread::yield();
            log.append(device, "op", EventSeverity::Info, textFor(producer, i));
        }
    };
    std::thread a(produce, 0);
    std::thread b(produce, 1);
    std::vector<std::uint64_t> next_index(2, 0);
    std::uint64_t after = 0;
    std::uint64_t lost = 0;
    std::uint64_t torn = 0;
    std::vector<DeviceEvent> buffer(16);
    while (after < 2 * kPerProducer) {
        const DeviceEventLog::ReadResult r = log.readAfter(after, buffer);
        lost += r.lost;
        for (std::size_t i = 0; i < r.count; ++i) {
            ASSERT_EQ(buffer[i].sequence, after + i + 1) << "sequence numbers are contiguous";
            int producer = -1;
            std::uint64_t index = 0;
            if (!parse(buffer[i], producer, index)) {
                ++torn;
                continue;
            }
            ASSERT_EQ(index, next_index[static_cast<std::size_t>(producer)]) << "in order";
            ++next_index[static_cast<std::size_t>(producer)];
        }
        after = r.next_after;
        read_up_to = after;
        if (r.count == 0)
            std::this_thread::yield();
    }
    a.join();
    b.join();
    EXPECT_EQ(lost, 0u);
    EXPECT_EQ(torn, 0u);
    EXPECT_EQ(next_index[0], kPerProducer);
    EXPECT_EQ(next_index[1], kPerProducer);
}

// No brake: the writer laps the reader again and again in a small ring. Whatever the reader
// gets is whole (a slot overwritten while it was copied is detected and counted as lost), and
// what it got plus what it lost is everything.
TEST(DeviceEventLog, AReaderLappedWhileReadingNeverSeesATornEvent) {
    constexpr std::uint64_t kEvents = 100000;
    DeviceEventLog log(8);
    std::thread writer([&] {
        for (std::uint64_t i = 0; i < kEvents; ++i)
            log.append("dev0", "op", EventSeverity::Info, textFor(0, i));
    });
    std::uint64_t after = 0;
    std::uint64_t lost = 0;
    std::uint64_t seen = 0;
    std::uint64_t last_index = 0;
    bool first = true;
    std::vector<DeviceEvent> buffer(4);
    while (after < kEvents) {
        const DeviceEventLog::ReadResult r = log.readAfter(after, buffer);
        lost += r.lost;
        for (std::size_t i = 0; i < r.count; ++i) {
            int producer = -1;
            std::uint64_t index = 0;
            ASSERT_TRUE(parse(buffer[i], producer, index)) << "torn: " << buffer[i].text.str();
            ASSERT_EQ(index + 1, buffer[i].sequence);
            ASSERT_TRUE(first || index > last_index);
            first = false;
            last_index = index;
            ++seen;
        }
        after = r.next_after;
    }
    writer.join();
    EXPECT_EQ(seen + lost, kEvents);
}

TEST(DeviceEvent, LinesAndTimesForPeople) {
    DeviceEvent e;
    e.wall_time = WallTime{std::chrono::milliseconds(1798070636123LL)};
    e.steady_time = SteadyTime{} + std::chrono::milliseconds(2500);
    e.device.assign("coils: tty:/dev/pts/3");
    e.operation.assign("fault");
    e.severity = EventSeverity::Fault;
    e.text.assign("flags 0x1 (overcurrent)");
    EXPECT_EQ(formatUtcMilliseconds(e.wall_time), "2026-12-24T00:03:56.123Z");
    EXPECT_EQ(formatEventLine(e, SteadyTime{} + std::chrono::milliseconds(500)),
              "2026-12-24T00:03:56.123Z    2.000000 s  fault   coils: tty:/dev/pts/3  fault: "
              "flags 0x1 (overcurrent)");
}

}  // namespace
}  // namespace microsteer
